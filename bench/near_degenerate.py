"""Near-degenerate designs a user brings, each solved and checked against the solve without the eliminants.

    python bench/near_degenerate.py

Prints per design: CPU time, real equilibria, complete, isolated_complete, families; then for each two-body
system (not axisymmetric) the strata its eliminants rule out and whether the solve without them gives the same
solutions, degree and completeness (groebner.parametric must never change an answer).
"""

from __future__ import annotations

import sys
import time
from fractions import Fraction as F
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from groebner import solve  # noqa: E402
from groebner.certify import TooClose  # noqa: E402
from mechanics.core.geometry.parameters import (  # noqa: E402
    HingedBody,
    Inertia,
    dimensionless_coefficients,
    two_body_coefficients,
)
from mechanics.rigid_body import solve as solve_rigid  # noqa: E402
from mechanics.two_body import solve_two_body  # noqa: E402
from mechanics.two_body.family import family_point  # noqa: E402
from mechanics.two_body.system import COLUMN_PAIRS, SIGN_GENERATORS, two_body_system  # noqa: E402

BUS = Inertia(F(300), F(350), F(420))
PHYSICAL = {
    "bus, moments B = A (1 + 1e-3)": (
        HingedBody(F(1000), Inertia(F(300), F(300) * F(1001, 1000), F(420)), F(12, 10)),
        HingedBody(F(50), Inertia(F(3), F(4), F(6)), F(-2)),
    ),
    "slender boom, C - B = B 1e-6": (
        HingedBody(F(1000), BUS, F(12, 10)),
        HingedBody(F(20), Inertia(F(1, 5), F(60), F(60) + F(60, 10**6)), F(-3)),
    ),
    "flat plate, A + B = C": (
        HingedBody(F(1000), BUS, F(12, 10)),
        HingedBody(F(30), Inertia(F(7), F(11), F(18)), F(-1)),
    ),
    "5 kg part on a 2 t bus": (
        HingedBody(F(2000), BUS, F(1)),
        HingedBody(F(5), Inertia(F(1, 10), F(2, 10), F(25, 100)), F(-1, 2)),
    ),
    "twin bodies": (HingedBody(F(500), BUS, F(1)), HingedBody(F(500), BUS, F(-1))),
}
DIGITS = ("1234567890" * 6)[:59]
DIMENSIONLESS = {
    "m1 = 1 exactly": ("1", "-7/10", "1/2", "17/10"),
    "m1 m2 = 4 + 1e-20, n = (2/5, -7/3)": ("2", f"{2 * 10**20 + 1}/{10**20}", "2/5", "-7/3"),
    "m1 m2 = 4 + 1e-40 (refused)": ("2", f"{2 * 10**40 + 1}/{10**40}", "2/5", "-7/3"),
    "m1, m2, n1 within 1e-59 of 1": (
        f"{DIGITS}7/{DIGITS}1",
        f"{DIGITS}3/{DIGITS}9",
        f"{DIGITS}1/{DIGITS}3",
        "5/7",
    ),
    "m1 m2 = 4 exactly": ("8/3", "3/2", "2/5", "-7/3"),
    "n1 m2 = -1 exactly": ("1/2", "5/3", "-3/5", "7/4"),
    "m1 m2 = 1, n1 = -m1 (D3 = 0)": ("3/5", "5/3", "-3/5", "7/4"),
    "(2 m1 m2 - 4)^2 = (m1 + m2)^2": ("-1/4", "-5/2", "-5/4", "7/4"),
}
RIGID = [(F(30), F(40), F(40)), (F(30), F(30) * F(10001, 10000), F(40)), (F(1), F(2), F(3))]


def main() -> int:
    designs = {name: two_body_coefficients(*bodies) for name, bodies in PHYSICAL.items()}
    designs |= {name: dimensionless_coefficients(*(F(v) for v in m)) for name, m in DIMENSIONLESS.items()}
    for name, c in designs.items():
        start = time.process_time()
        try:
            r = solve_two_body(c)
        except TooClose as exc:
            print(
                f"{name:32s} {time.process_time() - start:6.2f} s CPU  refused: {str(exc)[:90]}...",
                flush=True,
            )
            continue
        seconds = time.process_time() - start
        line = (
            f"{name:32s} {seconds:6.2f} s CPU  real {len(r.equilibria):4d}  complete {r.complete}  "
            f"isolated_complete {r.isolated_complete}  families {len(r.families)}"
        )
        if 0 in c.D3:
            print(line + "  (axisymmetric: the gauge system, no eliminants)", flush=True)
            continue
        system, kw = two_body_system(c), dict(symmetries=list(SIGN_GENERATORS), pairs=COLUMN_PAIRS)
        point = family_point(c)
        a, b = solve(system, family=point, **kw), solve(system, **kw)
        key = lambda p: [(round(v.real, 12), round(v.imag, 12)) for v in p.midpoint]  # noqa: E731
        same = sorted(map(key, a.points)) == sorted(map(key, b.points)) and (a.complete, a.degree) == (
            b.complete,
            b.degree,
        )
        print(f"{line}  ruled out {len(point.empty_strata(system))}  same without them {same}", flush=True)
    for moments in RIGID:
        r = solve_rigid(Inertia(*moments))
        print(
            f"rigid body {[str(v) for v in moments]}: {len(r.equilibria)} equilibria, complete {r.complete}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

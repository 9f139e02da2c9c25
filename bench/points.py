"""CPU time of an exact two-body solve at random points of every degenerate class, against generic points.

    python bench/points.py [--points N] [--seed S] [--classes "NAME;NAME"] [--limit X]

Each class is a set of conditions on the dimensionless (m1, m2, n1, n2) (seed 001, section 2): free parameters are
drawn with numerators 1..40 and denominators 1..12 of random sign (never 0 or +-1), and each condition then fixes
one parameter from the others (m2 = 1/m1 for m1 m2 = 1, n2 = -m1 for the mirror m1 = -n2, ...). "Equal moments"
is D1_i = 0 or D2_i = 0 (A_i - C_i = M a_i^2 or B_i - A_i = -M a_i^2): an infinite m_i or n_i, so those points are
given by their coefficients D1, D2, D3, K = 1. Every line says the time, the real count, the families and whether the
answer is complete; the summary gives each class's median CPU time and its ratio to the generic median, and flags
the classes above --limit times it (issue 29: every class within 3x).
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from mechanics.core.geometry.parameters import TwoBodyCoefficients  # noqa: E402
from mechanics.two_body import TwoBodyEquilibria, solve_dimensionless, solve_two_body  # noqa: E402

INFINITE = None
"""An m_i or n_i that is infinite: its D is 0 (equal moments)."""

Point = dict[str, Fraction | None]
Condition = Callable[[Point], None]


def _v(p: Point, name: str) -> Fraction:
    """A parameter a condition reads: finite (conditions fix finite parameters from finite ones)."""
    value = p[name]
    assert value is not None, f"{name} is infinite"
    return value


def _set(name: str, value: Callable[[Point], Fraction | None]) -> Condition:
    def apply(p: Point) -> None:
        p[name] = value(p)

    return apply


CONDITIONS: dict[str, Condition] = {
    "m1m2=1": _set("m2", lambda p: 1 / _v(p, "m1")),
    "n1n2=1": _set("n2", lambda p: 1 / _v(p, "n1")),
    "n1=1/n2": _set("n1", lambda p: 1 / _v(p, "n2")),  # n1 n2 = 1 with n2 already fixed
    "mirror": _set("n2", lambda p: -_v(p, "m1")),  # m1 = -n2
    "mirror2": _set(
        "n1", lambda p: -_v(p, "m2")
    ),  # m2 = -n1: with m1 = -n2 the bodies' map (two_body.system.MIRROR)
    "m1m2=4": _set("m2", lambda p: 4 / _v(p, "m1")),
    "n1m2=-1": _set("m2", lambda p: -1 / _v(p, "n1")),
    "axi1": _set("n1", lambda p: -_v(p, "m1")),  # D3_1 = -(D1_1 + D2_1) = 0: B_1 = C_1
    "axi2": _set("n2", lambda p: -_v(p, "m2")),
    "m2=m1": _set("m2", lambda p: _v(p, "m1")),
    "equal1": _set("m1", lambda p: INFINITE),  # D1_1 = 0
    "equal2": _set("n2", lambda p: INFINITE),  # D2_2 = 0
}

CLASSES: dict[str, tuple[str, ...]] = {
    "generic": (),
    "m1m2=1": ("m1m2=1",),
    "n1n2=1": ("n1n2=1",),
    "both": ("m1m2=1", "n1n2=1"),
    "m1m2=1, m1=-n2": ("mirror", "m1m2=1"),
    "n1n2=1, m1=-n2": ("mirror", "n1=1/n2"),
    "both, m1=-n2 (mirror)": ("mirror", "m1m2=1", "n1=1/n2"),
    "mirror m1=-n2, m2=-n1": ("mirror", "mirror2"),
    "m1m2=4": ("m1m2=4",),
    "n1m2=-1": ("n1m2=-1",),
    "m1m2=4, n1n2=1": ("m1m2=4", "n1n2=1"),
    "n1m2=-1, n1n2=1 (so axisymmetric 2)": ("n1n2=1", "n1m2=-1"),
    "axisymmetric 1": ("axi1",),
    "axisymmetric both": ("axi1", "axi2"),
    "axisymmetric 1, m1m2=1": ("m1m2=1", "axi1"),
    "axisymmetric both, mirror": ("m2=m1", "axi1", "axi2", "mirror"),
    "equal moments 1": ("equal1",),
    "equal moments 1 and 2": ("equal1", "equal2"),
    "equal moments 1, n1n2=1": ("equal1", "n1n2=1"),
    "equal moments 1, axisymmetric 2": ("equal1", "axi2"),
}
"""Each class: the conditions applied in this order to a random point (each fixes a parameter no earlier one
fixed)."""


def _ratio(rng: random.Random) -> Fraction:
    while True:
        v = Fraction(rng.choice([-1, 1]) * rng.randint(1, 40), rng.randint(1, 12))
        if abs(v) != 1:
            return v


def draw(conditions: tuple[str, ...], rng: random.Random) -> Point:
    """A random point of the class: free parameters drawn, then each condition fixes one of them."""
    p: Point = {k: _ratio(rng) for k in ("m1", "m2", "n1", "n2")}
    for c in conditions:
        CONDITIONS[c](p)
    return p


def coefficients(p: Point) -> TwoBodyCoefficients:
    """D1_i = K/m_i, D2_i = K/n_i (0 where infinite), D3_i = -(D1_i + D2_i), K = 1 (seed 001, section 2)."""
    inv = {k: Fraction(0) if v is INFINITE else 1 / v for k, v in p.items()}
    D1, D2 = (inv["m1"], inv["m2"]), (inv["n1"], inv["n2"])
    return TwoBodyCoefficients(D1=D1, D2=D2, D3=(-(D1[0] + D2[0]), -(D1[1] + D2[1])), K=Fraction(1))


def solve_seconds(p: Point) -> tuple[float, TwoBodyEquilibria]:
    """CPU seconds of one solve at p, and its answer."""
    start = time.process_time()
    r = solve_two_body(coefficients(p))
    return time.process_time() - start, r


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=3, help="points per class")
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--classes", default="", help="class names separated by ; (default: all)")
    ap.add_argument("--limit", type=float, default=3.0, help="flag classes above this ratio to generic")
    args = ap.parse_args()
    names = [c for c in CLASSES if not args.classes or c in args.classes.split(";")]
    if "generic" not in names:
        names.insert(0, "generic")
    solve_dimensionless(Fraction(3, 10), Fraction(-7, 10), Fraction(1, 2), Fraction(17, 10))  # warm
    medians: dict[str, float] = {}
    for name in names:
        rng = random.Random(f"{args.seed}:{name}")
        times = []
        for _ in range(args.points):
            p = draw(CLASSES[name], rng)
            seconds, r = solve_seconds(p)
            times.append(seconds)
            shown = ["inf" if v is INFINITE else str(v) for v in p.values()]
            print(
                f"{seconds:7.3f} s  {name:32s} {shown}  real {len(r.equilibria)}  families {len(r.families)}"
                f"  complete {r.complete}",
                flush=True,
            )
        medians[name] = statistics.median(times)
    generic = medians["generic"]
    print(f"\nper-class median CPU (generic {generic:.3f} s over {args.points} points):")
    for name, m in medians.items():
        flag = f"  ABOVE {args.limit:g}x" if m > args.limit * generic else ""
        print(f"{m:7.3f} s  {m / generic:6.2f}x  {name}{flag}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

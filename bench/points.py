"""CPU time of an exact two-body solve at random dimensionless points, and its median (no msolve: see two_body.py).

    python bench/points.py [--points N] [--seed S]

Points are (m1, m2, n1, n2) with numerators 1..40 and denominators 1..12 of random sign, so some lie on the
bifurcation lines |m_i| = 1, |n_i| = 1 (multiple orbits): each line says its time, real count and completeness.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from mechanics.two_body import solve_dimensionless  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=12)
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    points = [
        tuple(Fraction(rng.choice([-1, 1]) * rng.randint(1, 40), rng.randint(1, 12)) for _ in range(4))
        for _ in range(args.points)
    ]
    solve_dimensionless(Fraction(3, 10), Fraction(-7, 10), Fraction(1, 2), Fraction(17, 10))  # warm
    times, special = [], []
    for p in points:
        start = time.process_time()
        r = solve_dimensionless(*p)
        seconds = time.process_time() - start
        on_line = any(abs(v) == 1 for v in p)
        (special if on_line else times).append(seconds)
        print(
            f"{seconds:7.3f} s  {[str(v) for v in p]}  real {len(r.equilibria)}  complete {r.complete}"
            + ("  (on |m_i| = 1 or |n_i| = 1)" if on_line else ""),
            flush=True,
        )
    generic = statistics.median(times)
    print(
        f"median CPU, off the lines: {generic:.3f} s over {len(times)} points"
        + (
            f"; on them: {statistics.median(special):.3f} s over {len(special)} "
            f"(ratio {statistics.median(special) / generic:.2f}, worst {max(special) / generic:.2f})"
            if special
            else ""
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Benchmark: our two-body solver against msolve on the same generic parameter points, in one run.

    python bench/two_body.py [--points N] [--runs R] [--msolve-runs M] [--seed S]

Prints, per point, our median wall time over R runs, msolve's median over M runs
(single-threaded, -t 1), both real-root counts, and the ratio msolve / ours.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

# the repository first: tests/groebner/ (no __init__) must not shadow the package groebner
sys.path[:0] = [str(Path(__file__).resolve().parents[1]), str(Path(__file__).resolve().parents[1] / "tests")]

from msolve_oracle import real_solutions  # noqa: E402

from groebner.strata import forget  # noqa: E402
from mechanics.core.geometry.parameters import dimensionless_coefficients  # noqa: E402
from mechanics.two_body.equilibria import solve_two_body, two_body_system  # noqa: E402

SPEC_POINT = (Fraction(3, 10), Fraction(-7, 10), Fraction(1, 2), Fraction(17, 10))


def points(n: int, seed: int) -> list[tuple[Fraction, ...]]:
    rng = random.Random(seed)
    out = [SPEC_POINT]
    while len(out) < n:
        p = tuple(Fraction(rng.choice([-1, 1]) * rng.randint(1, 40), rng.randint(1, 20)) for _ in range(4))
        if p[0] * p[1] not in (1, 4) and p[2] * p[3] not in (1, 4):
            out.append(p)
    return out[:n]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--points", type=int, default=2)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--msolve-runs", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    ratios = []
    print("point (m1, m2, n1, n2) | ours s (median) | real | complete | msolve s (median) | real | ratio")
    for p in points(args.points, args.seed):
        c = dimensionless_coefficients(*p)
        times, result = [], None
        for _ in range(args.runs):
            forget()  # each run a fresh solve: no stratum kept from the run before (groebner.strata)
            t = time.perf_counter()
            result = solve_two_body(c)
            times.append(time.perf_counter() - t)
        mtimes, boxes = [], []
        for _ in range(args.msolve_runs):
            boxes, s = real_solutions(two_body_system(c), threads=1)
            mtimes.append(s)
        ours, theirs = statistics.median(times), statistics.median(mtimes)
        ratios.append(theirs / ours)
        print(
            f"{tuple(str(v) for v in p)} | {ours:.2f} | {len(result.equilibria)} | {result.complete} | "
            f"{theirs:.1f} | {len(boxes)} | {theirs / ours:.0f}x",
            flush=True,
        )
        if len(result.equilibria) != len(boxes):
            print("  REAL COUNTS DIFFER", flush=True)
    print(f"median ratio msolve/ours: {statistics.median(ratios):.0f}x over {len(ratios)} points")
    return 0


if __name__ == "__main__":
    sys.exit(main())

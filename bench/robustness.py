"""Robustness of the two-body engine: random generic points and near-degenerate physical designs.

    python bench/robustness.py --points N [--workers W] [--seed S] [--old K]

Half the points are random rational (m1, m2, n1, n2) (numerators up to 40, denominators up to 12,
either sign of K); half are physical designs a user brings: a bus with a slender boom (C - B = B 10^-k,
k = 1..8), flat plates (A + B = C), twin bodies, very light and very heavy appendages. Each answer is
checked independently (equations contain 0 on every box, matrices orthonormal to 1e-13, no two equal)
and classified: complete, families (positive-dimensional point), or incomplete with its reason.
Prints the share complete, the reasons for the rest, and the median and 90th percentile time.
`--old K` also runs the whole-ideal method on the first K points, for comparison.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from fractions import Fraction as F
from pathlib import Path

# the repository first: tests/groebner/ (no __init__) must not shadow the package groebner
sys.path[:0] = [str(Path(__file__).resolve().parents[1]), str(Path(__file__).resolve().parents[1] / "tests")]


def generic(rng: random.Random):
    vals = tuple(F(rng.choice([-1, 1]) * rng.randint(1, 40), rng.randint(1, 12)) for _ in range(4))
    return ("generic", vals, rng.choice([1, -1]))


def design(rng: random.Random):
    from mechanics.core.geometry.parameters import HingedBody, Inertia

    kind = rng.choice(["boom", "boom", "plate", "twins", "light", "heavy"])
    A = F(rng.randint(50, 400))
    bus = Inertia(A, A + rng.randint(1, 200), A + rng.randint(201, 400))
    M1 = F(rng.randint(100, 2000))
    if kind == "boom":
        k = rng.randint(1, 8)
        B = F(rng.randint(5, 200))
        C = B + B / 10**k
        other = Inertia(C - B + F(rng.randint(1, 50), 10), B, C)
        M2 = F(rng.randint(1, 200), rng.choice([1, 10]))
    elif kind == "plate":
        a, b = F(rng.randint(1, 90)), F(rng.randint(1, 90))
        other, M2 = Inertia(a, a + b, a + a + b), F(rng.randint(5, 100))
    elif kind == "twins":
        other, M2 = bus, M1
    elif kind == "light":
        other, M2 = Inertia(F(1, 10**6), F(2, 10**6), F(3, 10**6)), F(1, 1000)
    else:
        M1, other, M2 = F(10**6), bus, F(rng.randint(1, 20))
    a1, a2 = F(rng.randint(1, 30), 10), -F(rng.randint(5, 60), 10)
    return (kind, (HingedBody(M1, bus, a1), HingedBody(M2, other, a2)), None)


def run(case, old: bool = False):
    """Solve one case; return (kind, outcome, seconds, real count, old method's outcome or None)."""
    import numpy as np
    from interval_check import residual_contains_zero

    from groebner import solve
    from mechanics.core.geometry.parameters import dimensionless_coefficients, two_body_coefficients
    from mechanics.two_body.equilibria import SIGN_GENERATORS, solve_two_body, two_body_system

    kind, vals, sign = case
    c = (
        dimensionless_coefficients(*vals, coupling_sign=sign)
        if kind == "generic"
        else two_body_coefficients(*vals)
    )
    t = time.perf_counter()
    try:
        r = solve_two_body(c)
    except Exception as exc:  # an invariant violated is a finding, not a crash of the bench
        return kind, f"error: {type(exc).__name__}: {exc}"[:120], time.perf_counter() - t, 0, None
    seconds = time.perf_counter() - t
    system = two_body_system(c)
    ok = all(residual_contains_zero(system, e.point.values, e.point.radius) for e in r.equilibria)
    mats = [np.concatenate([e.R1.ravel(), e.R2.ravel()]) for e in r.equilibria]
    ok = ok and len({tuple(np.round(m, 9) + 0.0) for m in mats}) == len(mats)
    ok = ok and all(np.abs(e.R1 @ e.R1.T - np.eye(3)).max() < 1e-13 for e in r.equilibria)
    if not ok:
        outcome = "error: independent check failed"
    elif r.families:
        outcome = "families"
    elif r.complete:
        outcome = "complete"
    else:
        outcome = "incomplete: " + "; ".join(r.notes)[:160]
    old_outcome = None
    if old and kind == "generic":
        t2 = time.perf_counter()
        o = solve(system, symmetries=list(SIGN_GENERATORS))
        old_outcome = (o.complete, len(o.real), time.perf_counter() - t2)
    return kind, outcome, seconds, len(r.equilibria), old_outcome


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--points", type=int, default=20)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument(
        "--old", type=int, default=0, help="also run the whole-ideal method on this many generic points"
    )
    args = ap.parse_args()
    rng = random.Random(args.seed)
    cases = [generic(rng) if k % 2 == 0 else design(rng) for k in range(args.points)]
    flags = [k < 2 * args.old for k in range(len(cases))]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(run, cases, flags))
    wall = time.perf_counter() - start
    outcomes = Counter(o.split(":")[0] for _, o, _, _, _ in results)
    by_kind: dict[str, Counter] = {}
    for kind, o, _, _, _ in results:
        by_kind.setdefault(kind, Counter())[o.split(":")[0]] += 1
    times = sorted(s for _, _, s, _, _ in results)
    finite = sum(1 for _, o, _, _, _ in results if o != "families")
    print(f"points: {len(results)} ({wall:.0f} s wall, {args.workers} workers)")
    print(
        f"complete: {outcomes['complete']} of {finite} finite points ({100 * outcomes['complete'] / max(1, finite):.1f} %); "
        f"families: {outcomes['families']}"
    )
    for kind, cnt in sorted(by_kind.items()):
        print(f"  {kind:8s} " + ", ".join(f"{k} {v}" for k, v in sorted(cnt.items())))
    for case, (kind, o, s, _n, _) in zip(cases, results):
        if o not in ("complete", "families"):
            what = [str(v) for v in case[1]] if kind == "generic" else case[1]
            print(f"  not complete ({kind} {what}, {s:.1f} s): {o}")
    print(
        f"time per point: median {statistics.median(times):.2f} s, 90th percentile {times[int(0.9 * (len(times) - 1))]:.2f} s, "
        f"max {times[-1]:.2f} s"
    )
    olds = [(r[4], r[2]) for r in results if r[4] is not None]
    if olds:
        done = sum(1 for (c, _, _), _ in olds if c)
        ratio = statistics.median(t_old / t for (_, _, t_old), t in olds)
        print(
            f"whole-ideal method on {len(olds)} generic points: {done} complete; median time ratio old/new {ratio:.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

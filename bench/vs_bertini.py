"""Bertini 2's Python bindings (the `bertini` wheel) against our engine on the same chain, in the same run (issue 27).

    pip install bertini                                          # into the project's .venv; not a dependency
    python bench/vs_bertini.py --case planar --bodies 3 --seeds 1,2
    python bench/vs_bertini.py --case spatial --bodies 2 --seeds 1 --algorithm cauchy

The chain is bench/chain.py's `random_chain` (hinge points and products of inertia in general position). Bertini
runs its zero-dimensional total-degree algorithm in double precision with its power-series (or Cauchy) endgame, on
the chain's own system (its rational coefficients as Bertini expressions), one thread; ours is `solve_chain` (the
engine the structure calls for, every end certified by Krawczyk's test), median of `--runs` warm solves on
`--threads` numba threads. Printed per chain: each one's seconds and the ratio, Bertini's finite endpoints
(homogenising coordinate above 1e-8 of the point's norm, distinct within 1e-6), its real ones (imaginary parts
below 1e-8), and how many of our certified solutions one of Bertini's endpoints lies within 1e-6 of.

Bertini certifies nothing: its count is what its paths reached. The figures decided issue 27's choice of tracker.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

sys.path[:0] = [str(Path(__file__).resolve().parents[1]), str(Path(__file__).resolve().parent)]

import numpy as np  # noqa: E402
from chain import random_chain, seeds_of  # noqa: E402

from groebner.system import System  # noqa: E402
from mechanics.chain.model import chain_system  # noqa: E402
from mechanics.chain.solve import solve_chain  # noqa: E402

ALGORITHMS = {
    "power-series": "ZeroDimPowerSeriesDoublePrecisionTotalDegree",
    "cauchy": "ZeroDimCauchyDoublePrecisionTotalDegree",
}


def bertini_input(system: System) -> str:
    """The system in Bertini's input language: one variable group, one function per polynomial."""
    names = system.variables
    lines = [
        f"variable_group {','.join(names)};",
        f"function {','.join(f'f{i}' for i in range(len(system.equations)))};",
    ]
    for i, p in enumerate(system.equations):
        terms = []
        for exponents, c in p.terms:
            factors = [f"({c.numerator}/{c.denominator})"] + [
                f"{x}^{e}" if e > 1 else x for x, e in zip(names, exponents) if e
            ]
            terms.append("*".join(factors))
        lines.append(f"f{i} = {' + '.join(terms) or '0'};")
    return "\n".join(lines)


def bertini_solve(system: System, algorithm: str) -> tuple[np.ndarray, float, int]:
    """Bertini's finite endpoints (affine, distinct), its wall seconds and how many paths left no endpoint."""
    import bertini
    import bertini.nag_algorithm as nag

    parsed = bertini.parse.system(bertini_input(system))
    solver = getattr(nag, ALGORITHMS[algorithm])(parsed)
    start = time.perf_counter()
    solver.solve()
    seconds = time.perf_counter() - start
    # homogeneous coordinates, the homogenising one first
    ends = [[complex(z) for z in v] for v in solver.solutions()]
    failed = sum(
        len(v) != system.nvars + 1 for v in ends
    )  # a path that did not reach t = 0 leaves no endpoint
    raw = np.array([v for v in ends if len(v) == system.nvars + 1], complex).reshape(-1, system.nvars + 1)
    finite = raw[np.abs(raw[:, 0]) > 1e-8 * np.linalg.norm(raw, axis=1)]
    points = finite[:, 1:] / finite[:, :1]
    distinct: list[np.ndarray] = []
    for x in points:
        if all(np.max(np.abs(x - y)) > 1e-6 * (1 + np.max(np.abs(x))) for y in distinct):
            distinct.append(x)
    return np.array(distinct, complex).reshape(-1, system.nvars), seconds, failed


def compare(case: str, n: int, seed: int, runs: int, threads: int, algorithm: str) -> dict:
    import numba

    numba.set_num_threads(threads)
    model = random_chain(case, n, seed)
    system = chain_system(model)
    solve_chain(model)  # warm-up: the compiled tracker, the derivations
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        ours = solve_chain(model)
        times.append(time.perf_counter() - start)
    theirs, seconds, failed = bertini_solve(system, algorithm)
    real = theirs[np.max(np.abs(theirs.imag), axis=1) < 1e-8] if len(theirs) else theirs
    mine = np.array([e.point.values for e in ours.equilibria], float).reshape(-1, system.nvars)
    found = sum(
        bool(len(theirs))
        and bool(np.min(np.max(np.abs(theirs - x), axis=1)) < 1e-6 * (1 + np.max(np.abs(x))))
        for x in mine
    )
    c = ours.completeness
    mine_s = statistics.median(times)
    return {
        "case": case,
        "bodies": n,
        "seed": seed,
        "paths": math.prod(p.degree() for p in system.equations),  # Bezout's
        "ours_seconds": round(mine_s, 3),
        "ours_real": len(ours.equilibria),
        "ours_certified": None if c is None else c.certified,
        "ours_complete": ours.complete,
        "bertini_algorithm": algorithm,
        "bertini_seconds": round(seconds, 2),
        "bertini_finite": len(theirs),
        "bertini_paths_without_end": failed,
        "bertini_real": len(real),
        "ours_real_found_by_bertini": found,
        "ratio": round(seconds / mine_s, 1),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default="planar", choices=["planar", "spatial"])
    ap.add_argument("--bodies", type=int, default=3)
    ap.add_argument("--seeds", default="1")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--algorithm", default="power-series", choices=sorted(ALGORITHMS))
    a = ap.parse_args()
    for seed in seeds_of(a.seeds):
        print(json.dumps(compare(a.case, a.bodies, seed, a.runs, a.threads, a.algorithm)), flush=True)


if __name__ == "__main__":
    main()

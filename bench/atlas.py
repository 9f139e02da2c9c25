"""Benchmark: a two-body atlas on a local Dask cluster, with 1 and then 2 worker processes, in one run.

    python bench/atlas.py [--steps 50] [--workers 1,2] [--runs 1] [--msolve-points 1] [--figure F] [--store DB]

The atlas sweeps (m1, n1) over [-49/20, 49/20]^2 (50 steps: values -2.45, -2.35, ..., 2.45, a step of 1/10, off 0
where the model is not defined, and small denominators: exact Groebner bases slow down as coefficients grow) with
m2 = -7/10, n2 = 17/10, coupling_sign 1, without refinement or probing (grid points only), through
the same `compute_atlas` / `PointCounter` the service runs in a job, on a cluster with the service's Dask settings
(`service.runner.QUIET_DASK`: no statistical profiler in the workers). Each worker warms up first (imports, sympy
derivation of the verdict's Hessian) on a point outside the grid. Prints, per worker count: the wall time (median
over runs), points per second, the median seconds per point, and the speed-up over the first worker count; then
msolve on the first grid point(s) (same system, single-threaded) against our median per point.

With `--store DB` the last run writes its points to that SQLite file, as a server with ORBEQ_DB=DB would, so the
service answers `/v1/atlas` (and draws `/v1/atlas/figure`) over the same grid with refine 0, probe false from the
file, counting nothing again. The file must not hold any of the grid's points yet: a point read from it would not
be a measurement.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from mechanics.atlas.grid import compute_atlas  # noqa: E402
from mechanics.atlas.spec import AtlasSpec, Sweep  # noqa: E402
from mechanics.models import MODELS, count_point  # noqa: E402
from service.atlas_runner import PointCounter  # noqa: E402

HALF_WIDTH = Fraction(49, 20)
FIXED = {"m2": Fraction(-7, 10), "n2": Fraction(17, 10), "coupling_sign": Fraction(1)}
WARM_UP = {"m1": "3/10", "m2": "-7/10", "n1": "1/2", "n2": "17/10", "coupling_sign": "1"}


def spec(steps: int) -> AtlasSpec:
    return AtlasSpec(
        "two-body",
        FIXED,
        (Sweep("m1", -HALF_WIDTH, HALF_WIDTH, steps), Sweep("n1", -HALF_WIDTH, HALF_WIDTH, steps)),
    )


def run_atlas(workers: int, steps: int, store=None):
    import dask
    from distributed import Client, LocalCluster

    from service.runner import QUIET_DASK

    with (
        dask.config.set(QUIET_DASK),
        LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, memory_limit=0
        ) as cluster,
        Client(cluster) as client,
    ):
        warm = [
            client.submit(count_point, "two-body", WARM_UP, pure=False, workers=[w])
            for w in client.scheduler_info()["workers"]
        ]
        client.gather(warm)
        counter = PointCounter("two-body", store=store, client=client)
        t = time.perf_counter()
        shown = [0.0]

        def progress(fraction: float) -> None:
            if fraction - shown[0] >= 0.05:
                shown[0] = fraction
                print(
                    f"  {workers} workers: {100 * fraction:.0f}% after {time.perf_counter() - t:.0f} s",
                    flush=True,
                )

        atlas = compute_atlas(
            MODELS["two-body"], spec(steps), counter, refine=0, probe=False, progress=progress
        )
        wall = time.perf_counter() - t
    return wall, [p.result.seconds for p in atlas.points], sum(p.result.count for p in atlas.points), atlas


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--msolve-points", type=int, default=1)
    ap.add_argument("--figure", help="write the last atlas's heat map (count) here, .png or .svg")
    ap.add_argument("--store", help="keep the last run's points in this SQLite file (the service's ORBEQ_DB)")
    args = ap.parse_args()
    s = spec(args.steps)
    store = None
    if args.store:
        from service.app import VERSION
        from service.atlas_store import PointStore

        store = PointStore(args.store, VERSION)
        held = sum(r is not None for r in store.get_many("two-body", [s.params(i) for i in s.indices()]))
        if held:
            print(f"{args.store} already holds {held} of the grid's points: use a new file", file=sys.stderr)
            return 2
    print(
        f"two-body atlas {args.steps} x {args.steps} = {s.size} points, (m1, n1) in [-49/20, 49/20]^2, m2 = -7/10, n2 = 17/10"
    )
    print("workers | wall s (median) | points/s | median s/point | speed-up")
    first = None
    per_point: list[float] = []
    total_real = None
    counts = [int(x) for x in args.workers.split(",")]
    for w in counts:
        walls = []
        for run in range(args.runs):
            last = w == counts[-1] and run == args.runs - 1
            wall, seconds, total, atlas = run_atlas(w, args.steps, store if last else None)
            walls.append(wall)
            per_point += seconds
            if total_real is not None and total != total_real:
                print("  COUNTS DIFFER BETWEEN RUNS", flush=True)
            total_real = total
        wall = statistics.median(walls)
        first = first or wall
        print(
            f"{w} | {wall:.1f} | {s.size / wall:.2f} | {statistics.median(seconds):.2f} | {first / wall:.2f}x",
            flush=True,
        )
    if args.figure:
        from mechanics.drawing.atlas import render

        Path(args.figure).write_bytes(render(atlas, "count", Path(args.figure).suffix.lstrip(".") or "png"))
        seen = sorted({p.result.count for p in atlas.points})
        print(
            f"figure: {args.figure}; counts seen: {seen}; boundaries (grid edges): {len(atlas.boundaries)}; "
            f"named: {sorted({c.name for b in atlas.boundaries for c in b.crossings})}"
        )
    if args.msolve_points:
        from msolve_oracle import real_solutions

        from mechanics.core.geometry.parameters import dimensionless_coefficients
        from mechanics.two_body.equilibria import two_body_system

        ours = statistics.median(per_point)
        for index in s.indices()[: args.msolve_points]:
            p = s.params(index)
            c = dimensionless_coefficients(p["m1"], p["m2"], p["n1"], p["n2"], 1)
            boxes, theirs = real_solutions(two_body_system(c), threads=1)
            print(
                f"msolve at m1 = {p['m1']}, n1 = {p['n1']}: {theirs:.1f} s, {len(boxes)} real; "
                f"ours (median per point in the atlas) {ours:.2f} s: ratio {theirs / ours:.0f}x",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())

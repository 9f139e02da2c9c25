"""Parameter atlases: a grid over one or two parameters, the equilibria counted at every point.

For each grid point: the number of real isolated equilibria, the number per stability verdict (SPEC.md) and per
alignment class (seed 001, cases 1-9), each from one certified solve at that point. `compute_atlas` takes the model
(`mechanics.atlas.spec.AtlasModel`, for its bifurcation conditions) and the function that counts many points at once
(`count_many`), so the same code runs inline, on a Dask cluster, or from a cache of points already counted;
`mechanics.atlas.bifurcation` refines where the count changes between neighbours.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from mechanics.atlas.bifurcation import Boundary, probe_conditions, refine_boundaries
from mechanics.atlas.spec import AtlasModel, AtlasPoint, AtlasSpec, CountMany, PointCount


@dataclass(frozen=True)
class Atlas:
    spec: AtlasSpec
    points: tuple[AtlasPoint, ...]
    boundaries: tuple[Boundary, ...]
    seconds: float

    def grid(self, key: Callable[[PointCount], float]) -> list:
        """The values key(point) as nested lists of the grid's shape (a list for one sweep)."""
        flat = [key(p.result) for p in self.points]
        if len(self.spec.sweeps) == 1:
            return flat
        n = self.spec.sweeps[1].steps
        return [flat[i : i + n] for i in range(0, len(flat), n)]


def compute_atlas(
    model: AtlasModel,
    spec: AtlasSpec,
    count_many: CountMany,
    refine: int = 3,
    progress: Callable[[float], None] = lambda f: None,
    probe: bool = True,
) -> Atlas:
    """Count every grid point; bisect `refine` times each edge between neighbours whose counts differ; with `probe`,
    solve at the rational roots of the model's known conditions between neighbours (`mechanics.atlas.bifurcation`)."""
    start = time.perf_counter()
    indices = spec.indices()
    grid_share = 0.8 if (refine or probe) else 1.0
    results = count_many(
        [spec.params(i) for i in indices], lambda done, total: progress(grid_share * done / total)
    )
    points = tuple(
        AtlasPoint(i, {s.name: s.value(k) for s, k in zip(spec.sweeps, i)}, r)
        for i, r in zip(indices, results)
    )
    rest = 1 - grid_share
    boundaries = refine_boundaries(
        spec, model.conditions, points, count_many, refine, lambda f: progress(grid_share + rest / 2 * f)
    )
    if probe:
        boundaries += probe_conditions(
            spec, model.conditions, points, count_many, lambda f: progress(grid_share + rest / 2 * (1 + f))
        )
    progress(1.0)
    return Atlas(spec, points, tuple(boundaries), time.perf_counter() - start)

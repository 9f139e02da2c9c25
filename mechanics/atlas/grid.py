"""Parameter atlases: a grid over one or two parameters, the equilibria counted at every point.

For each grid point: the number of real isolated equilibria, the number per stability verdict (SPEC.md) and per
alignment class (seed 001, cases 1-9), each from one certified solve at that point. `compute_atlas` takes the
function that counts many points at once (`count_many`), so the same code runs inline, on a Dask cluster, or from
a cache of points already counted; `mechanics.atlas.bifurcation` refines where the count changes between neighbours.
"""

from __future__ import annotations

import itertools
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction

Params = Mapping[str, Fraction]

VERDICTS = ("stable", "linearly_stable", "unstable", "undetermined")


@dataclass(frozen=True)
class Sweep:
    """One swept parameter: `steps` equally spaced exact values from `start` to `stop` (both included)."""

    name: str
    start: Fraction
    stop: Fraction
    steps: int

    def value(self, k: int) -> Fraction:
        if self.steps == 1:
            return self.start
        return self.start + (self.stop - self.start) * Fraction(k, self.steps - 1)

    def values(self) -> list[Fraction]:
        return [self.value(k) for k in range(self.steps)]


@dataclass(frozen=True)
class AtlasSpec:
    """A model, its fixed parameters and the swept ones (SPEC.md, POST /v1/atlas)."""

    model: str
    fixed: Mapping[str, Fraction]
    sweeps: tuple[Sweep, ...]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(s.steps for s in self.sweeps)

    @property
    def size(self) -> int:
        n = 1
        for s in self.sweeps:
            n *= s.steps
        return n

    def indices(self) -> list[tuple[int, ...]]:
        """Grid indices in row-major order (the last sweep varies fastest)."""
        return list(itertools.product(*(range(s.steps) for s in self.sweeps)))

    def params(self, index: Sequence[int]) -> dict[str, Fraction]:
        """All parameters of the model at a grid index."""
        p = dict(self.fixed)
        p.update({s.name: s.value(k) for s, k in zip(self.sweeps, index)})
        return p


@dataclass(frozen=True)
class PointCount:
    """What one solve says at one parameter point, reduced to counts."""

    count: int
    complete: bool
    complex_count: int = 0
    degree: int | None = None
    families: int = 0
    by_verdict: Mapping[str, int] = field(default_factory=dict)
    by_alignment: Mapping[str, int] = field(default_factory=dict)
    excluded: str | None = None
    """Why the model is not defined at this point (then every count is 0)."""
    seconds: float = 0.0

    @property
    def signature(self) -> tuple[int, int, int, bool]:
        """What must agree between neighbours for no bifurcation to lie between them (real and complex counts)."""
        return (self.count, self.complex_count, self.families, self.excluded is None)

    def to_dict(self) -> dict:
        return {
            "count": self.count,
            "complete": self.complete,
            "complex_count": self.complex_count,
            "degree": self.degree,
            "families": self.families,
            "by_verdict": {v: int(self.by_verdict.get(v, 0)) for v in VERDICTS},
            "by_alignment": dict(sorted(self.by_alignment.items())),
            "excluded": self.excluded,
            "seconds": round(self.seconds, 3),
        }

    @classmethod
    def from_dict(cls, d: Mapping) -> PointCount:
        return cls(
            count=int(d["count"]),
            complete=bool(d["complete"]),
            complex_count=int(d.get("complex_count", 0)),
            degree=d.get("degree"),
            families=int(d.get("families", 0)),
            by_verdict=dict(d.get("by_verdict", {})),
            by_alignment=dict(d.get("by_alignment", {})),
            excluded=d.get("excluded"),
            seconds=float(d.get("seconds", 0.0)),
        )


def excluded(reason: str) -> PointCount:
    return PointCount(count=0, complete=True, excluded=reason)


def _tally(equilibria: Sequence, judge: Callable[[object], str]) -> tuple[Counter, Counter]:
    """Verdicts (one judgement per orbit of the sign group: it preserves V) and alignment cases."""
    by_verdict: Counter = Counter()
    by_alignment: Counter = Counter()
    cache: dict[int, str] = {}
    for e in equilibria:
        orbit = e.point.orbit
        if orbit < 0 or orbit not in cache:
            verdict = judge(e)
            if orbit >= 0:
                cache[orbit] = verdict
        else:
            verdict = cache[orbit]
        by_verdict[verdict] += 1
        by_alignment[e.alignment.case] += 1
    return by_verdict, by_alignment


def _point_count(result, judge: Callable[[object], str], start: float) -> PointCount:
    """A solve's answer (rigid or two-body equilibria) reduced to counts."""
    by_verdict, by_alignment = _tally(result.equilibria, judge)
    return PointCount(
        count=len(result.equilibria),
        complete=result.complete,
        complex_count=result.complex_count,
        degree=result.degree,
        families=len(result.families),
        by_verdict=dict(by_verdict),
        by_alignment=dict(by_alignment),
        seconds=time.perf_counter() - start,
    )


# --- the models ---------------------------------------------------------------------------------------------------


def count_two_body(p: Params) -> PointCount:
    """Seed 001 in its own parameters m1, m2, n1, n2 (and the sign of K): count at one point."""
    from mechanics.core.orientation import ball_matrix
    from mechanics.core.parameters import dimensionless_coefficients
    from mechanics.core.stability import two_body_verdict
    from mechanics.two_body.equilibria import solve_two_body

    start = time.perf_counter()
    zero = [k for k in ("m1", "m2", "n1", "n2") if p[k] == 0]
    if zero:
        return excluded(f"{zero[0]} = 0 means an infinite D (K = 0 with finite D is the uncoupled limit)")
    c = dimensionless_coefficients(p["m1"], p["m2"], p["n1"], p["n2"], int(p.get("coupling_sign", 1)))
    result = solve_two_body(c)
    return _point_count(
        result,
        lambda e: two_body_verdict(c, ball_matrix(e.R1, e.radius1), ball_matrix(e.R2, e.radius2)).verdict,
        start,
    )


def count_rigid_body(p: Params) -> PointCount:
    """One rigid body with moments A, B, C (SPEC.md baseline): count at one point."""
    from mechanics.core.orientation import ball_matrix
    from mechanics.core.parameters import Inertia
    from mechanics.core.stability import rigid_body_verdict
    from mechanics.rigid_body.equilibria import solve_rigid_body

    start = time.perf_counter()
    A, B, C = p["A"], p["B"], p["C"]
    if min(A, B, C) < 0 or A + B < C or B + C < A or C + A < B:
        return excluded("the moments must be non-negative and satisfy the triangle inequalities")
    if A == B == C:
        return excluded("A = B = C: every orientation is an equilibrium")
    inertia = Inertia(A, B, C)
    result = solve_rigid_body(inertia)
    return _point_count(
        result, lambda e: rigid_body_verdict(inertia, ball_matrix(e.R, e.radius)).verdict, start
    )


@dataclass(frozen=True)
class AtlasModel:
    """A model the atlas can sweep: its parameter names, defaults, how to count one point, its cost."""

    name: str
    parameters: tuple[str, ...]
    defaults: Mapping[str, Fraction]
    count: Callable[[Params], PointCount]
    seconds_per_point: float
    """A typical solve on this machine (for the synchronous budget; degenerate points take longer)."""


MODELS: dict[str, AtlasModel] = {
    "two-body": AtlasModel(
        "two-body",
        ("m1", "m2", "n1", "n2", "coupling_sign"),
        {"coupling_sign": Fraction(1)},
        count_two_body,
        4.0,
    ),
    "rigid-body": AtlasModel("rigid-body", ("A", "B", "C"), {}, count_rigid_body, 0.15),
}


def count_point(model: str, params: Mapping[str, str]) -> dict:
    """Count one point given exact parameters as strings; the unit of work sent to a Dask worker."""
    return MODELS[model].count({k: Fraction(v) for k, v in params.items()}).to_dict()


# --- the atlas ----------------------------------------------------------------------------------------------------

CountMany = Callable[[Sequence[Params], Callable[[int, int], None]], list[PointCount]]
"""Count a batch of points (same model); the callback receives (done, total) as points finish."""


@dataclass(frozen=True)
class AtlasPoint:
    index: tuple[int, ...]
    values: Mapping[str, Fraction]
    result: PointCount


@dataclass(frozen=True)
class Atlas:
    spec: AtlasSpec
    points: tuple[AtlasPoint, ...]
    boundaries: tuple  # of mechanics.atlas.bifurcation.Boundary
    seconds: float

    def grid(self, key: Callable[[PointCount], float]) -> list:
        """The values key(point) as nested lists of the grid's shape (a list for one sweep)."""
        flat = [key(p.result) for p in self.points]
        if len(self.spec.sweeps) == 1:
            return flat
        n = self.spec.sweeps[1].steps
        return [flat[i : i + n] for i in range(0, len(flat), n)]


def compute_atlas(
    spec: AtlasSpec,
    count_many: CountMany,
    refine: int = 3,
    progress: Callable[[float], None] = lambda f: None,
    probe: bool = True,
) -> Atlas:
    """Count every grid point; bisect `refine` times each edge between neighbours whose counts differ; with `probe`,
    solve at the rational roots of the known conditions between neighbours (`mechanics.atlas.bifurcation`)."""
    from mechanics.atlas.bifurcation import probe_conditions, refine_boundaries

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
        spec, points, count_many, refine, lambda f: progress(grid_share + rest / 2 * f)
    )
    if probe:
        boundaries += probe_conditions(
            spec, points, count_many, lambda f: progress(grid_share + rest / 2 * (1 + f))
        )
    progress(1.0)
    return Atlas(spec, points, tuple(boundaries), time.perf_counter() - start)

"""What an atlas is made of, knowing no model: sweeps, the grid, one point's counts, the bifurcation conditions,
and the interface (`AtlasModel`) through which a model is swept.

>>> s = Sweep("m1", Fraction(1), Fraction(2), 3)
>>> s.values()
[Fraction(1, 1), Fraction(3, 2), Fraction(2, 1)]
>>> AtlasSpec("two-body", {"m2": Fraction(1, 2)}, (s,)).params((1,))
{'m2': Fraction(1, 2), 'm1': Fraction(3, 2)}
"""

from __future__ import annotations

import itertools
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    import sympy

Params = Mapping[str, Fraction]

VERDICTS = ("stable", "linearly_stable", "unstable", "undetermined")

MARGINS = ("smallest_stable_hessian_eigenvalue", "largest_growth_rate", "smallest_krein_gap")
"""What a margin atlas maps per point (certified intervals [lo, hi], or None where no equilibrium has the margin):
the smallest Hessian eigenvalue among the `stable` equilibria (the energy test's margin), the largest growth rate
among the `unstable` ones (None if one of them has no certified rate, e.g. without kinetic energy), the smallest gap
between frequencies of opposite Krein signature among the `linearly_stable` ones."""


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
    margins: Mapping[str, list[float] | None] | None = None
    """`point_margins` of the point's verdicts; None for a point counted without them (an older stored point)."""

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
            "margins": None if self.margins is None else dict(self.margins),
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
            margins=d.get("margins"),
        )


def excluded(reason: str) -> PointCount:
    return PointCount(count=0, complete=True, excluded=reason, margins=dict.fromkeys(MARGINS))


def _extreme(intervals: list[list[float]], pick) -> list[float] | None:
    """An enclosure of the min (pick=min) or max (pick=max) of the values enclosed by `intervals` [lo, hi]."""
    if not intervals:
        return None
    return [pick(i[0] for i in intervals), pick(i[1] for i in intervals)]


def point_margins(verdicts: Sequence) -> dict[str, list[float] | None]:
    """The margins of MARGINS over a point's verdicts (StabilityVerdict, each with its `margin`: mechanics.core.verdicts.margins)."""
    stable = [v.margin["smallest_hessian_eigenvalue"] for v in verdicts if v.verdict == "stable"]
    rates = [v.margin.get("growth_rate") if v.margin else None for v in verdicts if v.verdict == "unstable"]
    gaps = [
        v.margin["opposite_signature_gap"]
        for v in verdicts
        if v.verdict == "linearly_stable" and v.margin and v.margin.get("opposite_signature_gap") is not None
    ]
    return {
        "smallest_stable_hessian_eigenvalue": _extreme(stable, min),
        "largest_growth_rate": None
        if any(r is None for r in rates)
        else _extreme([r for r in rates if r], max),
        "smallest_krein_gap": _extreme(gaps, min),
    }


def point_count(answer, verdicts: Sequence, start: float) -> PointCount:
    """A model's answer (its `equilibria`, each with an `alignment`, and the counts of the solve) and one verdict per
    equilibrium (StabilityVerdict: then the margins too; or the verdict's name), reduced to counts."""
    names = [v if isinstance(v, str) else v.verdict for v in verdicts]
    margins = None if any(isinstance(v, str) for v in verdicts) else point_margins(verdicts)
    by_verdict = Counter(names)
    by_alignment = Counter(e.alignment.case for e in answer.equilibria)
    return PointCount(
        count=len(answer.equilibria),
        complete=answer.complete,
        complex_count=answer.complex_count,
        degree=answer.degree,
        families=len(answer.families),
        by_verdict=dict(by_verdict),
        by_alignment=dict(by_alignment),
        seconds=time.perf_counter() - start,
        margins=margins,
    )


@dataclass(frozen=True)
class Condition:
    """A bifurcation condition `polynomial = 0` in the model's parameters, and where it comes from."""

    name: str
    polynomial: sympy.Expr
    source: str


class AtlasModel(Protocol):
    """A model the atlas can sweep: its parameter names, defaults, known bifurcation conditions, how to count one
    point, and a typical time per point (for the synchronous budget; degenerate points take longer)."""

    @property
    def name(self) -> str: ...

    @property
    def parameters(self) -> tuple[str, ...]: ...

    @property
    def defaults(self) -> Mapping[str, Fraction]: ...

    @property
    def seconds_per_point(self) -> Callable[[Params], float]: ...  # the model's seconds of one point

    @property
    def conditions(self) -> tuple[Condition, ...]: ...

    def count(self, p: Params) -> PointCount: ...


CountMany = Callable[[Sequence[Params], Callable[[int, int], None]], list[PointCount]]
"""Count a batch of points (same model); the callback receives (done, total) as points finish."""


@dataclass(frozen=True)
class AtlasPoint:
    index: tuple[int, ...]
    values: Mapping[str, Fraction]
    result: PointCount

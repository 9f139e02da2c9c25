"""The answer of either engine: certified points, deg I, and how completeness was settled (groebner.certify).

The exact engine (groebner.solver) and the homotopy engine (homotopy.solve) both return Solutions.
"""

from __future__ import annotations

from dataclasses import dataclass

from groebner.certify import CertifiedPoint, Completeness


@dataclass(frozen=True)
class Component:
    """A positive-dimensional set of solutions, described by its equations."""

    dimension: int
    equations: tuple[str, ...]
    zero_variables: tuple[str, ...] = ()
    real_sample: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Solutions:
    """What solve returns: certified points, the degree bound, and whether completeness is proven."""

    variables: tuple[str, ...]
    points: tuple[CertifiedPoint, ...]
    degree: int | None
    complete: bool
    components: tuple[Component, ...] = ()
    notes: tuple[str, ...] = ()
    method: str = "basis"
    """'strata' (exact, by zero pattern and rational univariate representation), 'basis' (whole ideal, Krawczyk)
    or 'homotopy' (homotopy.solve)."""
    isolated_complete: bool | None = None
    """Every isolated solution is listed (proven); with families, `complete` is False (no deg I) but this may hold."""
    completeness: Completeness | None = None
    """How completeness was settled (the homotopy engine's record; None: by the degree of the ideal)."""

    @property
    def every_isolated_listed(self) -> bool:
        return self.complete if self.isolated_complete is None else self.isolated_complete

    @property
    def real(self) -> tuple[CertifiedPoint, ...]:
        return tuple(p for p in self.points if p.real)

    @property
    def complex_count(self) -> int:
        return len(self.points)


def ordered(points: list[CertifiedPoint]) -> list[CertifiedPoint]:
    """Real points first, then by the real parts of the coordinates rounded to 12 decimals (-0.0 as 0.0).

    Each distinct value is rounded once: an orbit's points share their coordinates up to sign (and zeros)."""
    rounded: dict[float, float] = {}

    def r12(x: float) -> float:
        v = rounded.get(x)
        if v is None:
            v = rounded[x] = round(x, 12) + 0.0
        return v

    return sorted(points, key=lambda p: (not p.real, tuple([r12(v.real) for v in p.midpoint])))

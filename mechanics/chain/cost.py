"""How long a chain solve takes, told from its structure (number of bodies, planar or not, seed geometry or not).

Our engine's Groebner basis is FLINT's Buchberger: fast on the sparse systems of the seed geometries (hinges on the
principal x axes), slow on dense ones (hinge points off the axes, products of inertia). Measured with bench/chain.py
and solve_chain on the 2-core build machine under the other engineers' load (load average 2-7):

| structure | unknowns | degree | measured |
|---|---|---|---|
| one body | 6 | 24 | 0.05 s |
| planar, N = 2 / 3, any geometry | 4 / 6 | 16 / 64 | 0.3 s / 0.4-1.3 s |
| planar, N = 4, seed 000 geometry | 8 | 256 | 2.9 s |
| planar, N = 4, general position | 8 | 256 (mod p) | Buchberger not done after 300 s |
| planar, N = 5, seed 000 geometry | 10 | 1024 (mod p) | not done after 600 s |
| two bodies, seed 001 geometry | 12 | 960 | 5-9 s (104 s with a body's axes relabelled) |
| two bodies, general position | 12 | 960 (mod p) | Buchberger not done after 10 min |
| three or more spatial bodies | 18+ | see README | out of reach |
"""

from __future__ import annotations

from dataclasses import dataclass

from mechanics.chain.model import ChainModel

PLANAR_AXES_SECONDS = {1: 0.1, 2: 0.5, 3: 1.5, 4: 6.0}
PLANAR_GENERAL_SECONDS = {1: 0.1, 2: 0.5, 3: 2.0}
SPATIAL_TWO_PRESET_SECONDS = 9.0
OUT_OF_REACH_SECONDS = float("inf")


@dataclass(frozen=True)
class ChainCost:
    """Expected seconds of one solve, and what decided it."""

    seconds: float
    case: str


def _on_x_axes(model: ChainModel) -> bool:
    """Seed 001's geometry: principal axes and every hinge point on the body's x axis."""
    for b in model.bodies:
        J = b.inertia
        if any(J[a][c] != 0 for a in range(3) for c in range(3) if a != c):
            return False
        for v in (b.prev, b.next):
            if v is not None and (v[1] != 0 or v[2] != 0):
                return False
    return True


def chain_cost(model: ChainModel) -> ChainCost:
    """The estimate the synchronous budget (413 rule) is checked against; inf where no measured solve finished."""
    n = model.n
    axes = _on_x_axes(model)
    if model.planar:
        table = PLANAR_AXES_SECONDS if axes else PLANAR_GENERAL_SECONDS
        where = "with seed 000's geometry" if axes else "in general position"
        return ChainCost(
            table.get(n, OUT_OF_REACH_SECONDS), f"a planar chain of {n} bodies {where} ({2 * n} unknowns)"
        )
    if n == 1:
        return ChainCost(0.1, "one rigid body (6 unknowns)")
    if n == 2 and axes:
        return ChainCost(
            SPATIAL_TWO_PRESET_SECONDS, "two bodies with hinges on their principal x axes (12 unknowns)"
        )
    where = "with hinges off the axes or turned axes" if n == 2 else "in space"
    return ChainCost(OUT_OF_REACH_SECONDS, f"a chain of {n} bodies {where} ({6 * n} unknowns)")

"""How long a chain solve takes, told from its structure (number of bodies, planar or not, which hinges lie on axes).

Measured on the 2-core build machine under the other engineers' load (bench/chain.py), wall time of solve_chain:

| structure | unknowns | measured |
|---|---|---|
| one body | 6 | 0.05 s |
| planar, N = 3 / 4 / 5 | 6 / 8 / 10 | 0.04-0.2 s / 0.3-1 s / 3-8 s |
| planar, N = 6 | 12 | about 60 s |
| two bodies, hinges on x axes, principal axes (seed 001) | 12 | 5-9 s |
| two bodies, hinges off the axes or turned axes | 12 | see SPATIAL_TWO_GENERAL_SECONDS |
| three or more spatial bodies | 18+ | out of reach of the exact pipeline (README) |
"""
from __future__ import annotations

from dataclasses import dataclass

from mechanics.chain import ChainModel

PLANAR_SECONDS = {1: 0.1, 2: 0.1, 3: 0.3, 4: 1.5, 5: 10.0, 6: 90.0}
SPATIAL_TWO_PRESET_SECONDS = 9.0
SPATIAL_TWO_GENERAL_SECONDS = 60.0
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
    """The estimate the synchronous budget (413 rule) is checked against."""
    n = model.n
    if model.planar:
        return ChainCost(PLANAR_SECONDS[n], f"a planar chain of {n} bodies ({2 * n} unknowns)")
    if n == 1:
        return ChainCost(0.1, "one rigid body (6 unknowns)")
    if n == 2:
        if _on_x_axes(model):
            return ChainCost(SPATIAL_TWO_PRESET_SECONDS, "two bodies with hinges on their principal x axes (12 unknowns)")
        return ChainCost(SPATIAL_TWO_GENERAL_SECONDS, "two bodies with hinges off the axes (12 unknowns)")
    return ChainCost(OUT_OF_REACH_SECONDS, f"a spatial chain of {n} bodies ({6 * n} unknowns)")

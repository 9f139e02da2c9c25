"""One rigid body swept by the atlas: one point is one solve in A, B, C with its verdicts, and the conditions where
the count changes (equal moments: circles of equilibria; the triangle inequalities' edges: flat bodies)."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import sympy

from mechanics.atlas.spec import Condition, Params, PointCount, excluded, point_count
from mechanics.core.geometry.parameters import Inertia
from mechanics.rigid_body.equilibria import solve_rigid_body
from mechanics.rigid_body.verdicts import rigid_body_verdicts

A, B, C = sympy.symbols("A B C")

RIGID_BODY_CONDITIONS: tuple[Condition, ...] = (
    Condition("A = B", A - B, "two equal moments: a circle of equilibria"),
    Condition("B = C", B - C, "two equal moments: a circle of equilibria"),
    Condition("C = A", C - A, "two equal moments: a circle of equilibria"),
    Condition("A + B = C", A + B - C, "edge of the triangle inequalities: a flat body"),
    Condition("B + C = A", B + C - A, "edge of the triangle inequalities: a flat body"),
    Condition("C + A = B", C + A - B, "edge of the triangle inequalities: a flat body"),
)


def count_rigid_body(p: Params) -> PointCount:
    """One rigid body with moments A, B, C (SPEC.md baseline): count at one point."""
    start = time.perf_counter()
    A, B, C = p["A"], p["B"], p["C"]
    if min(A, B, C) < 0 or A + B < C or B + C < A or C + A < B:
        return excluded("the moments must be non-negative and satisfy the triangle inequalities")
    if A == B == C:
        return excluded("A = B = C: every orientation is an equilibrium")
    inertia = Inertia(A, B, C)
    answer = solve_rigid_body(inertia)
    return point_count(answer, rigid_body_verdicts(inertia, answer, beyond_linear=False), start)


@dataclass(frozen=True)
class RigidBodyAtlas:
    """The rigid body as the atlas sweeps it (mechanics.atlas.spec.AtlasModel)."""

    name: str = "rigid-body"
    parameters: tuple[str, ...] = ("A", "B", "C")
    defaults: Mapping[str, Fraction] = field(default_factory=dict)
    seconds_per_point: Callable[[Params], float] = lambda p: 0.15  # one solve of (1.1)-(1.3), any A, B, C
    conditions: tuple[Condition, ...] = RIGID_BODY_CONDITIONS

    def count(self, p: Params) -> PointCount:
        return count_rigid_body(p)


RIGID_BODY_ATLAS = RigidBodyAtlas()

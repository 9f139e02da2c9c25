"""Seed 001 swept by the atlas: one point is one solve in m1, m2, n1, n2 (and the sign of K) with its verdicts, and
the closed-form conditions of the paper where the count of equilibria changes (section 3).

Physical atlases sweep the bodies' own fields instead (`PHYSICAL`: body1.mass, body1.inertia.A, ..., body2.hinge): a
point is then one physical solve (verdicts with the kinetic energy), and the conditions are the same ones composed
with m_i = K / D1_i, n_i = K / D2_i (rational in the physical fields, so their roots on a segment stay exact), plus
D1_i = 0, D2_i = 0 (families) and K = 0 (uncoupled)."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import sympy

from mechanics.atlas.spec import Condition, Params, PointCount, excluded, point_count
from mechanics.core.geometry.parameters import (
    HingedBody,
    Inertia,
    dimensionless_coefficients,
    two_body_coefficients,
)
from mechanics.two_body.cost import EXCLUDED_POINT_SECONDS, point_seconds, solve_cost
from mechanics.two_body.equilibria import solve_two_body
from mechanics.two_body.verdicts import two_body_verdicts

m1, m2, n1, n2 = sympy.symbols("m1 m2 n1 n2")


def _p(m_a, m_b):
    """p0 + p1 a^2 + p2 of (3.7) at a^2 = 1 (p1 with a23^2, the corrected reading), for body a's own parameter."""
    p0 = 64 * (m_a * m_b - 4) * (m_a * m_b - 1)
    p1 = -32 * (m_a**2 + 2) * (m_a * m_b - 4) * (m_a * m_b - 1)
    p2 = 9 * m_a**2 * ((2 * m_a * m_b - 4) ** 2 - (m_a + m_b) ** 2)
    return p0, p1, p2


def _case5(x, y, label: str, case: str) -> list[Condition]:
    """Conditions of case 5 (seed 001 (3.5)-(3.8)) in the pair (x, y) = (m1, m2), or case 6 with (n1, n2)."""
    p0, p1, p2 = _p(x, y)
    q0, q1, q2 = _p(y, x)
    return [
        Condition(
            f"{label}1 {label}2 = 1", x * y - 1, f"{case}: families; (3.8) has (m1 m2 - 1) under the root"
        ),
        Condition(f"{label}1 {label}2 = 4", x * y - 4, f"{case}: (3.8) real only for m1 m2 < 1 or m1 m2 > 4"),
        Condition(
            f"(2 {label}1 {label}2 - 4)^2 = ({label}1 + {label}2)^2",
            sympy.expand((2 * x * y - 4) ** 2 - (x + y) ** 2),
            f"{case}: p2 of (3.7) vanishes, a root of (3.8) reaches 0",
        ),
        Condition(
            f"P2(1) = 0 (body 1, {label})", sympy.factor(p0 + p1 + p2), f"{case}: a root of (3.8) reaches 1"
        ),
        Condition(f"P2(1) = 0 (body 2, {label})", sympy.factor(q0 + q1 + q2), f"{case}: the same for body 2"),
        Condition(
            f"2 {label}1^3 {label}2 - 5 {label}1 ({label}1 + {label}2) + 8 = 0",
            2 * x**3 * y - 5 * x * (x + y) + 8,
            f"{case}: the two roots of (3.8) coincide",
        ),
    ]


TWO_BODY_CONDITIONS: tuple[Condition, ...] = (
    *_case5(m1, m2, "m", "case 5 (axes y || Y)"),
    *_case5(n1, n2, "n", "case 6 (axes z || Y)"),
    Condition(
        "n1 m2 = -1",
        n1 * m2 + 1,
        "families found by the general solver (not in seed 001): body 1 z || Y, body 2 y || Y",
    ),
    Condition(
        "m1 n2 = -1",
        m1 * n2 + 1,
        "families found by the general solver (not in seed 001): body 1 y || Y, body 2 z || Y",
    ),
    Condition("m1 + n1 = 0", m1 + n1, "D3_1 = -K (m1 + n1) / (m1 n1) = 0: body 1 axisymmetric, on families"),
    Condition("m2 + n2 = 0", m2 + n2, "D3_2 = 0: body 2 axisymmetric, on families"),
    Condition("m1^2 = 1", m1**2 - 1, "(3.2): solutions 1.3 exist for |m1| < 1"),
    Condition("m2^2 = 1", m2**2 - 1, "(3.2): solutions 1.2 exist for |m2| < 1"),
    Condition("n1^2 = 1", n1**2 - 1, "(3.4): solutions 2.3 exist for |n1| < 1"),
    Condition("n2^2 = 1", n2**2 - 1, "(3.4): solutions 2.2 exist for |n2| < 1"),
)


PHYSICAL: tuple[str, ...] = tuple(
    f"body{i}.{leaf}" for i in (1, 2) for leaf in ("mass", "inertia.A", "inertia.B", "inertia.C", "hinge")
)
"""The fields of a physical two-body request an atlas may sweep, by path (kg, kg m^2, m)."""

UNITS = {"mass": "kg", "inertia.A": "kg m^2", "inertia.B": "kg m^2", "inertia.C": "kg m^2", "hinge": "m"}


def units(name: str) -> str:
    """The units of a swept parameter: a physical path's, else seed 001's dimensionless m_i, n_i."""
    leaf = name.split(".", 1)[1] if name in PHYSICAL else None
    return UNITS[leaf] if leaf else "dimensionless"


def _physical_maps():
    """m_i, n_i and D1_i, D2_i, K as rational functions of the physical fields (seed 001, section 2)."""
    s = {name: sympy.Symbol(name) for name in PHYSICAL}
    M1, M2 = s["body1.mass"], s["body2.mass"]
    M = M1 * M2 / (M1 + M2)
    a = [s[f"body{i}.hinge"] for i in (1, 2)]
    K = M * a[0] * a[1]
    D1 = [s[f"body{i}.inertia.A"] - s[f"body{i}.inertia.C"] - M * a[i - 1] ** 2 for i in (1, 2)]
    D2 = [s[f"body{i}.inertia.B"] - s[f"body{i}.inertia.A"] + M * a[i - 1] ** 2 for i in (1, 2)]
    return {m1: K / D1[0], m2: K / D1[1], n1: K / D2[0], n2: K / D2[1]}, D1, D2, K


def _physical_conditions() -> tuple[Condition, ...]:
    maps, D1, D2, K = _physical_maps()
    composed = tuple(
        Condition(c.name, c.polynomial.subs(maps), c.source + "; through m_i = K/D1_i, n_i = K/D2_i")
        for c in TWO_BODY_CONDITIONS
    )
    special = tuple(
        Condition(
            f"D{k}_{i} = 0", D[i - 1], f"m_{i} or n_{i} infinite: body {i} on families (seed 001, section 2)"
        )
        for k, D in ((1, D1), (2, D2))
        for i in (1, 2)
    )
    return (
        composed + special + (Condition("K = 0", K, "M a1 a2 = 0: a hinge at a centre of mass, uncoupled"),)
    )


def physical_bodies(p: Params) -> tuple[HingedBody, HingedBody] | str:
    """The two bodies of a physical point, or why there are none (a mass <= 0, a moment < 0, a triangle broken)."""
    bodies = []
    for i in (1, 2):
        mass = p[f"body{i}.mass"]
        A, B, C = (p[f"body{i}.inertia.{k}"] for k in "ABC")
        if mass <= 0:
            return f"body{i}.mass = {mass}: a mass must be positive"
        if min(A, B, C) < 0 or A > B + C or B > A + C or C > A + B:
            return f"body{i}'s moments {A}, {B}, {C} are not those of a body (negative, or a triangle inequality broken)"
        bodies.append(HingedBody(mass, Inertia(A, B, C), p[f"body{i}.hinge"]))
    return bodies[0], bodies[1]


def count_physical(p: Params) -> PointCount:
    """One physical two-body point (the fields of `PHYSICAL`): solve and physical verdicts."""
    start = time.perf_counter()
    bodies = physical_bodies(p)
    if isinstance(bodies, str):
        return excluded(bodies)
    answer = solve_two_body(two_body_coefficients(*bodies))
    return point_count(answer, two_body_verdicts(answer, bodies, beyond_linear=False), start)


def physical_point_seconds(p: Params) -> float:
    """The model's seconds of one physical atlas point: the cost of the same physical request (one cost model)."""
    bodies = physical_bodies(p)
    if isinstance(bodies, str):
        return EXCLUDED_POINT_SECONDS
    return solve_cost(two_body_coefficients(*bodies)).seconds


def count_two_body(p: Params) -> PointCount:
    """Seed 001 in its own parameters m1, m2, n1, n2 (and the sign of K), or physical fields: count at one point."""
    if PHYSICAL[0] in p:
        return count_physical(p)
    start = time.perf_counter()
    zero = [k for k in ("m1", "m2", "n1", "n2") if p[k] == 0]
    if zero:
        return excluded(f"{zero[0]} = 0 means an infinite D (K = 0 with finite D is the uncoupled limit)")
    c = dimensionless_coefficients(p["m1"], p["m2"], p["n1"], p["n2"], int(p.get("coupling_sign", 1)))
    answer = solve_two_body(c)
    return point_count(answer, two_body_verdicts(answer), start)


@dataclass(frozen=True)
class TwoBodyAtlas:
    """The two-body model as the atlas sweeps it (mechanics.atlas.spec.AtlasModel)."""

    name: str = "two-body"
    parameters: tuple[str, ...] = ("m1", "m2", "n1", "n2", "coupling_sign")
    defaults: Mapping[str, Fraction] = field(default_factory=lambda: {"coupling_sign": Fraction(1)})
    seconds_per_point: Callable[[Params], float] = point_seconds  # mechanics.two_body.cost: one cost model
    conditions: tuple[Condition, ...] = TWO_BODY_CONDITIONS

    def count(self, p: Params) -> PointCount:
        return count_two_body(p)


TWO_BODY_ATLAS = TwoBodyAtlas()

PHYSICAL_TWO_BODY_ATLAS = TwoBodyAtlas(
    parameters=PHYSICAL,
    defaults={},
    seconds_per_point=physical_point_seconds,
    conditions=_physical_conditions(),
)
"""The two-body model swept in its physical fields: the same count (`count_two_body` sees the physical keys), the
conditions composed with the physical map."""

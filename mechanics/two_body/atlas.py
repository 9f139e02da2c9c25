"""Seed 001 swept by the atlas: one point is one solve in m1, m2, n1, n2 (and the sign of K) with its verdicts, and
the closed-form conditions of the paper where the count of equilibria changes (section 3)."""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import sympy

from mechanics.atlas.spec import Condition, Params, PointCount, excluded, point_count
from mechanics.core.parameters import dimensionless_coefficients
from mechanics.two_body.cost import point_seconds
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


def count_two_body(p: Params) -> PointCount:
    """Seed 001 in its own parameters m1, m2, n1, n2 (and the sign of K): count at one point."""
    start = time.perf_counter()
    zero = [k for k in ("m1", "m2", "n1", "n2") if p[k] == 0]
    if zero:
        return excluded(f"{zero[0]} = 0 means an infinite D (K = 0 with finite D is the uncoupled limit)")
    c = dimensionless_coefficients(p["m1"], p["m2"], p["n1"], p["n2"], int(p.get("coupling_sign", 1)))
    answer = solve_two_body(c)
    return point_count(answer, [v.verdict for v in two_body_verdicts(answer)], start)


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

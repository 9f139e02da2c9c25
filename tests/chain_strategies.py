"""Hypothesis strategies and presets for chains of hinged bodies: masses, moments, hinged bodies, seed 001 as a chain."""

from __future__ import annotations

from fractions import Fraction as F

import sympy as sp
from hypothesis import assume
from hypothesis import strategies as st

from mechanics.chain.model import (
    ChainBody,
    ChainModel,
    principal,
)
from mechanics.core.geometry.parameters import HingedBody, Inertia

rationals = st.fractions(min_value=-5, max_value=5, max_denominator=9)

SPATIAL_THREE = {
    "bodies": [
        {
            "mass": 7,
            "inertia_tensor": [[5, "1/2", 0], ["1/2", 6, "1/3"], [0, "1/3", 7]],
            "next": ["1/2", "1/3", "-1/4"],
        },
        {
            "mass": 3,
            "inertia_tensor": [[4, 0, "1/5"], [0, 5, "-1/3"], ["1/5", "-1/3", 6]],
            "prev": ["-1/3", "1/5", "1/2"],
            "next": ["2/3", "-1/2", "1/7"],
        },
        {
            "mass": 2,
            "inertia_tensor": [[3, "1/4", 0], ["1/4", 4, 0], [0, 0, "9/2"]],
            "prev": ["-1/2", "1/4", "1/3"],
        },
    ]
}
"""A spatial chain of three in general position, as a request: a job at any speed (mechanics.chain.cost: 1500 s),
minutes of path tracking and certification."""


masses = st.fractions(min_value=F(1, 4), max_value=20, max_denominator=7)


nonzero = rationals.filter(lambda x: x != 0)


@st.composite
def moments(draw):
    """Principal moments satisfying the triangle inequalities, distinct."""
    a = draw(st.fractions(min_value=1, max_value=30, max_denominator=5))
    b = draw(st.fractions(min_value=1, max_value=30, max_denominator=5))
    t = draw(st.fractions(min_value=0, max_value=1, max_denominator=5))
    c = abs(a - b) + t * (a + b - abs(a - b))
    assume(len({a, b, c}) == 3)
    return Inertia(a, b, c)


def preset_two(body1: HingedBody, body2: HingedBody) -> ChainModel:
    """Seed 001 as a chain: next_1 = (a1, 0, 0), prev_2 = (a2, 0, 0), principal axes."""
    i1, i2 = body1.inertia, body2.inertia
    return ChainModel(
        (
            ChainBody(body1.mass, principal(i1.A, i1.B, i1.C), None, (body1.hinge, F(0), F(0))),
            ChainBody(body2.mass, principal(i2.A, i2.B, i2.C), (body2.hinge, F(0), F(0)), None),
        )
    )


hinged = st.builds(HingedBody, masses, moments(), nonzero)


def cayley(a, b, c) -> sp.Matrix:
    """A rational proper rotation (I - S)^-1 (I + S), S the skew matrix of (a, b, c)."""
    S = sp.Matrix([[0, -c, b], [c, 0, -a], [-b, a, 0]])
    return (sp.eye(3) - S).inv() * (sp.eye(3) + S)

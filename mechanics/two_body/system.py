"""The equilibrium system (2.1)-(2.2) of two bodies hinged on their x-axes (seed 001), its unknowns and symmetries."""

from __future__ import annotations

import flint

from groebner import System
from mechanics.core.geometry.parameters import TwoBodyCoefficients

VARIABLES = ("a21", "a22", "a23", "a31", "a32", "a33", "b21", "b22", "b23", "b31", "b32", "b33")
"""Rows 2 and 3 of both direction-cosine matrices: the unknowns of (2.1)-(2.2)."""


def _signs(negated: set[str]) -> tuple[int, ...]:
    return tuple(-1 if v in negated else 1 for v in VARIABLES)


SIGN_GENERATORS = (
    _signs({"a21", "a22", "a23", "b21", "b22", "b23"}),  # rows 2 of both bodies
    _signs({"a31", "a32", "a33", "b31", "b32", "b33"}),  # rows 3 of both bodies
    _signs({"a22", "a23", "a32", "a33"}),  # columns y, z of body 1
    _signs({"b22", "b23", "b32", "b33"}),  # columns y, z of body 2
    _signs({"a21", "a31", "a23", "a33", "b21", "b31", "b23", "b33"}),  # columns x, z of both bodies
)
"""Generators of the order-32 sign group that maps the solution set onto itself (SPEC.md); checked exactly by the solver."""


COLUMN_PAIRS = ((0, 3), (1, 4), (2, 5), (6, 9), (7, 10), (8, 11))
"""(x2n, x3n) for each body and axis: the symmetries negate a column's two entries together (groebner.quotient)."""


MIRROR = (6, 8, 7, 9, 11, 10, 0, 2, 1, 3, 5, 4)
"""The bodies exchanged, columns y and z swapped: a2n -> b2s(n), a3n -> b3s(n), b likewise, s = (x)(y z), as a
groebner.symmetry.Permutation of VARIABLES. With D1_1 = -D2_2 and D2_1 = -D1_2 (m1 = -n2, m2 = -n1) it maps (2.1):
body 1's second equation onto minus body 2's third, its third onto minus body 2's second, its first onto
-D3_1 / D3_2 = -1 times body 2's first (D3_1 = D1_2 + D2_2 = -D3_2), and the rows' orthonormality onto itself."""


def permutation_symmetries(c: TwoBodyCoefficients) -> tuple[tuple[int, ...], ...]:
    """The renamings of the unknowns that map (2.1)-(2.2) at c onto itself: MIRROR when the bodies mirror each other."""
    return (MIRROR,) if c.D1[0] == -c.D2[1] and c.D2[0] == -c.D1[1] else ()


def body_equations(x: list, y21, y31, D1, D2, D3, K) -> list:
    """(2.1) multiplied out for one body, x = (x21..x33), partner (y21, y31); then (2.2)."""
    x21, x22, x23, x31, x32, x33 = x
    return [
        D3 * (x22 * x23 - 3 * x32 * x33),
        D1 * (x21 * x23 - 3 * x31 * x33) + K * (y21 * x23 - 3 * y31 * x33),
        D2 * (x21 * x22 - 3 * x31 * x32) - K * (y21 * x22 - 3 * y31 * x32),
        x21**2 + x22**2 + x23**2 - 1,
        x31**2 + x32**2 + x33**2 - 1,
        x21 * x31 + x22 * x32 + x23 * x33,
    ]


def two_body_system(c: TwoBodyCoefficients, gauge: bool = False) -> System:
    """The 12 quadrics (2.1)-(2.2) in a21..a33, b21..b33, with D and K as exact rationals.

    With gauge=True, a body with D3 = 0 (B = C) has its vanishing first equation replaced by x23 = 0: V is then
    invariant under rotation of that body about its x-axis, each family of equilibria is such a circle, and every
    circle meets x23 = 0 (twice, related by the turn by pi, or lies in it when x22 = x23 = 0).
    """
    s = flint.fmpq_mpoly_ctx.get(VARIABLES, "degrevlex").gens()
    q = lambda v: flint.fmpq(v.numerator, v.denominator)
    a, b = list(s[:6]), list(s[6:])
    eqs1 = body_equations(a, b[0], b[3], q(c.D1[0]), q(c.D2[0]), q(c.D3[0]), q(c.K))
    eqs2 = body_equations(b, a[0], a[3], q(c.D1[1]), q(c.D2[1]), q(c.D3[1]), q(c.K))
    if gauge:
        if c.D3[0] == 0:
            eqs1[0] = a[2]
        if c.D3[1] == 0:
            eqs2[0] = b[2]
    return System.from_flint(eqs1 + eqs2, VARIABLES)

"""Two bodies joined by a spherical hinge on their x-axes (seed 001): the equilibrium system (2.1)-(2.2) and its solutions."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction

import flint
import numpy as np

from groebner import CertifiedPoint, Component, System, solve
from mechanics.core.alignment import Alignment, classify
from mechanics.core.orientation import Angles, angles, complete_rotation, cross_radius
from mechanics.core.parameters import (
    HingedBody,
    TwoBodyCoefficients,
    dimensionless_coefficients,
    two_body_coefficients,
)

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


@dataclass(frozen=True)
class TwoBodyEquilibrium:
    """One certified equilibrium: both direction-cosine matrices with radii, angles, alignment."""

    R1: np.ndarray
    R2: np.ndarray
    radius1: np.ndarray
    radius2: np.ndarray
    angles1: Angles
    angles2: Angles
    alignment: Alignment
    point: CertifiedPoint = field(repr=False)

    @property
    def max_radius(self) -> float:
        return float(max(self.radius1.max(), self.radius2.max()))


@dataclass(frozen=True)
class TwoBodyEquilibria:
    """All real isolated equilibria, the complex count, the proof flag, and the families."""

    coefficients: TwoBodyCoefficients
    equilibria: tuple[TwoBodyEquilibrium, ...]
    complete: bool
    complex_count: int
    degree: int | None
    families: tuple[Component, ...]
    notes: tuple[str, ...]
    method: str = "basis"
    """How the solutions were found and proven: see groebner.solver."""
    isolated_complete: bool | None = None
    """Every real isolated equilibrium is listed (proven), families or not; None: as `complete`."""


def _equilibrium(p: CertifiedPoint) -> TwoBodyEquilibrium:
    """Rows 2, 3 -> full matrices (row 1 = row 2 x row 3), their radii, angles (1.1), alignment."""
    v = np.array(p.values)
    r = np.array(p.radius)
    zero_entries: list[set[tuple[int, int]]] = [set(), set()]
    for i in p.zeros:
        body, k = divmod(i, 6)
        zero_entries[body].add((1 + k // 3, k % 3))
    mats, rads = [], []
    for body in (0, 1):
        row2, row3 = v[6 * body : 6 * body + 3], v[6 * body + 3 : 6 * body + 6]
        r2, r3 = r[6 * body : 6 * body + 3], r[6 * body + 3 : 6 * body + 6]
        mats.append(complete_rotation(row2, row3))
        rads.append(np.vstack([cross_radius(row2, row3, r2, r3), r2, r3]))
    return TwoBodyEquilibrium(
        R1=mats[0],
        R2=mats[1],
        radius1=rads[0],
        radius2=rads[1],
        angles1=angles(mats[0]),
        angles2=angles(mats[1]),
        alignment=classify(zero_entries),
        point=p,
    )


def solve_two_body(
    c: TwoBodyCoefficients, progress: Callable[[float], None] | None = None
) -> TwoBodyEquilibria:
    """Every real equilibrium of (2.1)-(2.2), certified, with completeness proven when it holds."""
    if 0 in c.D3:
        return _solve_axisymmetric(c, progress)
    system = two_body_system(c)
    result = solve(
        system, symmetries=list(SIGN_GENERATORS), progress=progress, split_seconds=30.0, pairs=COLUMN_PAIRS
    )
    notes = list(result.notes)
    return TwoBodyEquilibria(
        coefficients=c,
        equilibria=tuple(_equilibrium(p) for p in result.real),
        complete=result.complete,
        complex_count=result.complex_count,
        degree=result.degree,
        families=result.components,
        notes=tuple(notes),
        method=result.method,
        isolated_complete=result.every_isolated_listed,
    )


def _solve_axisymmetric(c: TwoBodyCoefficients, progress) -> TwoBodyEquilibria:
    """Bodies with D3 = 0 turn freely about x: solve the gauge slice x23 = 0; each solution is a member of a family."""
    free = [i for i in (0, 1) if c.D3[i] == 0]
    system = two_body_system(c, gauge=True)
    result = solve(
        system, symmetries=list(SIGN_GENERATORS), progress=progress, split_seconds=30.0, pairs=COLUMN_PAIRS
    )
    dim = len(free)
    names = " and ".join(f"body {i + 1}" for i in free)
    families = []
    for p in result.real:
        e = _equilibrium(p)
        families.append(
            Component(
                dimension=dim,
                equations=(f"rotations of {names} about their x-axes through the member given",),
                zero_variables=tuple(VARIABLES[i] for i in p.zeros),
                real_sample=tuple(float(v) for v in np.concatenate([e.R1.ravel(), e.R2.ravel()])),
            )
        )
    notes = [
        f"{names} has B = C (D3 = 0): it turns freely about its x-axis, so every equilibrium lies on a "
        f"{dim}-parameter family; each family is listed once per meeting with the slice x23 = 0 (twice, "
        "the members differing by a turn by pi)",
        *result.notes,
    ]
    return TwoBodyEquilibria(
        coefficients=c,
        equilibria=(),
        complete=False,
        complex_count=result.complex_count,
        degree=result.degree,
        families=tuple(families) + result.components,
        notes=tuple(notes),
        method=result.method,
        isolated_complete=True,  # the turn about x moves every solution: none is isolated
    )


def solve_physical(body1: HingedBody, body2: HingedBody, progress=None) -> TwoBodyEquilibria:
    """Equilibria for masses, moments and hinge offsets."""
    return solve_two_body(two_body_coefficients(body1, body2), progress)


def solve_dimensionless(m1, m2, n1, n2, coupling_sign: int = 1, progress=None) -> TwoBodyEquilibria:
    """Equilibria for the paper's four parameters m1, m2, n1, n2 (K = coupling_sign)."""
    f1, f2, f3, f4 = (Fraction(v) for v in (m1, m2, n1, n2))
    return solve_two_body(dimensionless_coefficients(f1, f2, f3, f4, coupling_sign=coupling_sign), progress)

"""Two bodies joined by a spherical hinge on their x-axes (seed 001): the equilibrium system (2.1)-(2.2) and its solutions."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cache

import numpy as np

from groebner import CertifiedPoint, Component, solve
from mechanics.core.geometry.alignment import Alignment, classify
from mechanics.core.geometry.orientation import Angles, angles, complete_rotation, cross_radius
from mechanics.core.geometry.parameters import (
    HingedBody,
    TwoBodyCoefficients,
    dimensionless_coefficients,
    two_body_coefficients,
)
from mechanics.two_body.family import family_point
from mechanics.two_body.system import (
    COLUMN_PAIRS,
    SIGN_GENERATORS,
    VARIABLES,
    permutation_symmetries,
    two_body_system,
)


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
    family_members: tuple[TwoBodyEquilibrium, ...] = ()
    """The certified member of each of the first len(family_members) families (axisymmetric bodies: the gauge slice)."""


@cache
def _alignment(zeros: tuple[int, ...]) -> Alignment:
    """The alignment of both bodies from the proven zeros among a21..b33 (rows 2, 3 of each matrix)."""
    zero_entries: list[set[tuple[int, int]]] = [set(), set()]
    for i in zeros:
        body, k = divmod(i, 6)
        zero_entries[body].add((1 + k // 3, k % 3))
    return classify(zero_entries)


def _equilibrium(p: CertifiedPoint) -> TwoBodyEquilibrium:
    """Rows 2, 3 -> full matrices (row 1 = row 2 x row 3), their radii, angles (1.1), alignment."""
    v, r = p.values, p.radius  # plain floats: sliced per body without numpy
    mats, rads = [], []
    for body in (0, 1):
        row2, row3 = v[6 * body : 6 * body + 3], v[6 * body + 3 : 6 * body + 6]
        r2, r3 = r[6 * body : 6 * body + 3], r[6 * body + 3 : 6 * body + 6]
        mats.append(complete_rotation(row2, row3))
        rads.append(np.array([cross_radius(row2, row3, r2, r3), r2, r3]))
    return TwoBodyEquilibrium(
        R1=mats[0],
        R2=mats[1],
        radius1=rads[0],
        radius2=rads[1],
        angles1=angles(mats[0]),
        angles2=angles(mats[1]),
        alignment=_alignment(p.zeros),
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
        system,
        symmetries=list(SIGN_GENERATORS),
        progress=progress,
        split_seconds=30.0,
        pairs=COLUMN_PAIRS,
        family=family_point(c),
        permutations=permutation_symmetries(c),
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
    families, members = [], []
    for p in result.real:
        e = _equilibrium(p)
        members.append(e)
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
        family_members=tuple(members),
    )


def solve_physical(body1: HingedBody, body2: HingedBody, progress=None) -> TwoBodyEquilibria:
    """Equilibria for masses, moments and hinge offsets."""
    return solve_two_body(two_body_coefficients(body1, body2), progress)


def solve_dimensionless(m1, m2, n1, n2, coupling_sign: int = 1, progress=None) -> TwoBodyEquilibria:
    """Equilibria for the paper's four parameters m1, m2, n1, n2 (K = coupling_sign)."""
    f1, f2, f3, f4 = (Fraction(v) for v in (m1, m2, n1, n2))
    return solve_two_body(dimensionless_coefficients(f1, f2, f3, f4, coupling_sign=coupling_sign), progress)

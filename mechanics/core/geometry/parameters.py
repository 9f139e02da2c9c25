"""Physical and dimensionless parameters of the models (exact rationals throughout)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from itertools import combinations


@dataclass(frozen=True)
class Inertia:
    """Principal central moments of inertia A, B, C about the body axes x, y, z."""

    A: Fraction
    B: Fraction
    C: Fraction


@dataclass(frozen=True)
class HingedBody:
    """A rigid body of the two-body model: mass M_i, moments A_i, B_i, C_i, hinge at (a_i, 0, 0)."""

    mass: Fraction
    inertia: Inertia
    hinge: Fraction


@dataclass(frozen=True)
class TwoBodyCoefficients:
    """The coefficients of the multiplied-out system (2.1): D1_i, D2_i, D3_i per body and K = M a1 a2."""

    D1: tuple[Fraction, Fraction]
    D2: tuple[Fraction, Fraction]
    D3: tuple[Fraction, Fraction]
    K: Fraction


def reduced_mass(M1: Fraction, M2: Fraction) -> Fraction:
    """M = M1 M2 / (M1 + M2), seed 001 after (1.5)."""
    return M1 * M2 / (M1 + M2)


def two_body_coefficients(body1: HingedBody, body2: HingedBody) -> TwoBodyCoefficients:
    """D1_i = A_i - C_i - M a_i^2, D2_i = B_i - A_i + M a_i^2, D3_i = C_i - B_i, K = M a1 a2 (seed 001, section 2)."""
    M = reduced_mass(body1.mass, body2.mass)
    D1 = (
        body1.inertia.A - body1.inertia.C - M * body1.hinge**2,
        body2.inertia.A - body2.inertia.C - M * body2.hinge**2,
    )
    D2 = (
        body1.inertia.B - body1.inertia.A + M * body1.hinge**2,
        body2.inertia.B - body2.inertia.A + M * body2.hinge**2,
    )
    D3 = (body1.inertia.C - body1.inertia.B, body2.inertia.C - body2.inertia.B)
    return TwoBodyCoefficients(D1=D1, D2=D2, D3=D3, K=M * body1.hinge * body2.hinge)


def dimensionless_coefficients(
    m1: Fraction, m2: Fraction, n1: Fraction, n2: Fraction, coupling_sign: int = 1
) -> TwoBodyCoefficients:
    """Coefficients with K = coupling_sign fixed: D1_i = K/m_i, D2_i = K/n_i, D3_i = -(D1_i + D2_i) (seed 001, section 2).

    A zero m_i or n_i means an infinite D (the body is infinitely stiff about that axis); it is refused by the caller.
    """
    K = Fraction(coupling_sign)
    D1 = (K / m1, K / m2)
    D2 = (K / n1, K / n2)
    D3 = (-(D1[0] + D2[0]), -(D1[1] + D2[1]))
    return TwoBodyCoefficients(D1=D1, D2=D2, D3=D3, K=K)


def second_moment(J: Sequence[Sequence[Fraction]]) -> list[list[Fraction]]:
    """tr(J)/2 I - J: the second moment of mass sum m x x^T of a body whose inertia tensor is J."""
    half = (J[0][0] + J[1][1] + J[2][2]) / 2
    return [[(half if a == b else Fraction(0)) - J[a][b] for b in range(3)] for a in range(3)]


def determinant(M: Sequence[Sequence[Fraction]]) -> Fraction:
    """Determinant by expansion along the first row (exact; matrices up to 3 x 3)."""
    if len(M) == 1:
        return M[0][0]
    return sum(
        (
            (-1) ** j * M[0][j] * determinant([list(row[:j]) + list(row[j + 1 :]) for row in M[1:]])
            for j in range(len(M))
        ),
        Fraction(0),
    )


def is_a_body(J: Sequence[Sequence[Fraction]]) -> bool:
    """J is some body's inertia tensor: its second moment is positive semidefinite, i.e. no principal minor is < 0
    (which gives J >= 0 and the triangle inequalities of the principal moments)."""
    S = second_moment(J)
    return all(
        determinant([[S[a][b] for b in idx] for a in idx]) >= 0
        for k in (1, 2, 3)
        for idx in combinations(range(3), k)
    )

"""Spatial potential of the chain (seed 000): -(T0 + U)/omega0^2 on SO(3)^3 with sympy, and its gradient.

T0 is T (the circular-orbit kinetic energy just before "Плоская задача") with the angular velocities replaced by
the orbital rate, p_i = omega0 a21^(i), q_i = omega0 a22^(i), r_i = omega0 a23^(i) (the bars of the energy
integral T2 - T0 - U = h0); U is the force function as printed there. Both are derived here symbolically.

Paper notes: the printed T0 has "A_i a21^(i)" where (a21^(i))^2 is meant (as for B_i, C_i); with the squares, the
derived -2 (T0 + U)/omega0^2 equals the paper's final expression up to a constant on SO(3)^3 (tested on exact
rational rotations). In the SPEC.md notation this is V with D1_i = A_i - C_i - L_i, D3_i = C_i - B_i and the
pair coefficients N_23 = N1, N_31 = N2, N_12 = N3.

Gradient: body i turned as A_i -> A_i exp(theta e_k^) (about its own axis k); dW/dtheta at 0 is
sum_mn dW/da_mn (A_i e_k^)_mn.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache

import sympy as sp

from mechanics.core.derivation.symbolic import hat
from mechanics.core.geometry import orientation
from mechanics.core.numbers.rationals import to_sympy
from mechanics.three_body.planar import ChainCoefficients


@cache
def matrices() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Symbolic direction-cosine matrices a^(nu)_mn (rows X, Y, Z orbital; columns x, y, z body), nu = 1, 2, 3."""
    return tuple(sp.Matrix(3, 3, lambda m, n, v=v: sp.Symbol(f"a{v}_{m + 1}{n + 1}")) for v in (1, 2, 3))


@dataclass(frozen=True)
class SpatialParameters:
    """A_i, B_i, C_i and L_i, N_i (5) as sympy numbers or symbols."""

    A: tuple
    B: tuple
    C: tuple
    L: tuple
    N: tuple


def parameter_symbols() -> SpatialParameters:
    """Symbolic A_i, B_i, C_i, L_i, N_i."""
    s = lambda name: tuple(sp.Symbol(f"{name}{i}") for i in (1, 2, 3))
    return SpatialParameters(s("A"), s("B"), s("C"), s("L"), s("N"))


def coupled_pairs(N) -> list[tuple[int, int, sp.Expr]]:
    """(nu, mu, coefficient): N1 couples bodies 2, 3; N2 bodies 3, 1; N3 bodies 1, 2 (seed 000, (5))."""
    return [(1, 2, N[0]), (2, 0, N[1]), (0, 1, N[2])]


def kinetic_T0(p: SpatialParameters, R=None) -> sp.Expr:
    """T0/omega0^2: T with p, q, r = a21, a22, a23 of each body (the transport part of the energy integral)."""
    R = R or matrices()
    omega = [(Ri[1, 0], Ri[1, 1], Ri[1, 2]) for Ri in R]
    T = sp.Integer(0)
    for i in range(3):
        pi, qi, ri = omega[i]
        T += sp.Rational(1, 2) * (p.A[i] * pi**2 + (p.B[i] + p.L[i]) * qi**2 + (p.C[i] + p.L[i]) * ri**2)

    def w(v: int, row: int) -> sp.Expr:  # row `row` of A_v (omega_v x e1)
        _, q, r = omega[v]
        return r * R[v][row, 1] - q * R[v][row, 2]

    for v, u, n in coupled_pairs(p.N):
        T += n * sum(w(v, row) * w(u, row) for row in range(3))
    return T


def force_U(p: SpatialParameters, R=None) -> sp.Expr:
    """U/omega0^2 for the circular orbit, as printed before "Плоская задача" (constants dropped)."""
    R = R or matrices()
    U = sp.Integer(0)
    for i in range(3):
        U += -sp.Rational(3, 2) * (
            (p.A[i] - p.L[i]) * R[i][2, 0] ** 2 + p.B[i] * R[i][2, 1] ** 2 + p.C[i] * R[i][2, 2] ** 2
        )
    for v, u, n in coupled_pairs(p.N):
        U += -n * sum(R[v][row, 0] * R[u][row, 0] for row in range(3))
        U += 3 * n * R[v][2, 0] * R[u][2, 0]
    return U


def potential(p: SpatialParameters, R=None) -> sp.Expr:
    """W = -(T0 + U)/omega0^2: the potential of the energy integral on SO(3)^3."""
    return sp.expand(-(kinetic_T0(p, R) + force_U(p, R)))


def paper_final(p: SpatialParameters, R=None) -> sp.Expr:
    """The paper's printed -2 (T0 + U)/omega0^2 ("и окончательно"), divided by 2."""
    R = R or matrices()
    W = sp.Integer(0)
    for i in range(3):
        a = R[i]
        W += (p.A[i] - p.L[i]) * (3 * a[2, 0] ** 2 - a[1, 0] ** 2)
        W += p.B[i] * (3 * a[2, 1] ** 2 - a[1, 1] ** 2) + p.C[i] * (3 * a[2, 2] ** 2 - a[1, 2] ** 2)
    for v, u, n in coupled_pairs(p.N):
        W += 2 * n * (R[v][1, 0] * R[u][1, 0] - 3 * R[v][2, 0] * R[u][2, 0])
    return sp.expand(W / 2)


def axis_hat(k: int) -> sp.Matrix:
    """e_k^ (so that e_k^ v = e_k x v): mechanics.core.derivation.symbolic.hat of the k-th unit vector."""
    return hat([int(i == k) for i in range(3)])


def gradient(W: sp.Expr, R=None) -> list[sp.Expr]:
    """dW/dtheta for body nu = 1..3 turned about its own axes x, y, z: 9 polynomials in the direction cosines."""
    R = R or matrices()
    out = []
    for Ri in R:
        for k in range(3):
            D = Ri * axis_hat(k)
            out.append(sp.expand(sum(sp.diff(W, Ri[m, n]) * D[m, n] for m in range(3) for n in range(3))))
    return out


def parameters_of(chain, c: ChainCoefficients) -> SpatialParameters:
    """Exact numeric parameters of a chain (sympy Rationals)."""
    q = to_sympy
    I = [b.inertia for b in chain.bodies]
    return SpatialParameters(
        tuple(q(i.A) for i in I),
        tuple(q(i.B) for i in I),
        tuple(q(i.C) for i in I),
        tuple(q(x) for x in c.L),
        tuple(q(x) for x in c.N),
    )


def pitch_matrix(s: sp.Expr, c: sp.Expr) -> sp.Matrix:
    """Seed 001 (1.1) with beta = gamma = 0 (mechanics.core.geometry.orientation.pitch_matrix), as an exact sympy matrix."""
    return sp.Matrix(orientation.pitch_matrix(s, c))


def substitution(Rs: Sequence[sp.Matrix]) -> dict:
    """Values of the symbols a^(nu)_mn for concrete matrices."""
    return {sym: val for S, M in zip(matrices(), Rs) for sym, val in zip(S, M)}


def planar_gradient(chain, c: ChainCoefficients, sines, cosines) -> list[sp.Expr]:
    """The 9 gradient components at a planar configuration with exact sines and cosines, simplified exactly."""
    grad = gradient(potential(parameters_of(chain, c)))
    sub = substitution([pitch_matrix(s, co) for s, co in zip(sines, cosines)])
    return [sp.radsimp(sp.expand(g.xreplace(sub))) for g in grad]

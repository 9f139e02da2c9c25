"""The Lagrangian T + U of a chain of hinged bodies in sympy, its quadratic part and its Hamel equations.

The symbolic side of mechanics.core.derivation.linearization (seed 000 T and U; seed 001 (1.2) for two bodies; omega0 = 1):
only derivations import it, their results are kept as code (mechanics.core.derivation.generated) or lambdified once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache

import sympy as sp

from mechanics.core.derivation.potential import body_pairs
from mechanics.core.derivation.symbolic import exp_second_order, hat, polynomial_code, rotation_symbols

E_Y = sp.Matrix([0, 1, 0])
E_1 = sp.Matrix([1, 0, 0])


@dataclass(frozen=True)
class _Symbols:
    A: list
    B: list
    C: list
    L: list
    N: list

    def flat(self) -> list:
        return self.A + self.B + self.C + self.L + self.N


def parameter_symbols(k: int) -> _Symbols:
    s = lambda name: [sp.Symbol(f"{name}_{i + 1}") for i in range(k)]  # noqa: E731
    return _Symbols(
        s("A"), s("B"), s("C"), s("L"), [sp.Symbol(f"N_{i + 1}{j + 1}") for i, j in body_pairs(k)]
    )


def kinetic_energy(Rs: Sequence[sp.Matrix], Omegas: Sequence[sp.Matrix], p: _Symbols) -> sp.Expr:
    """T of seed 000 / seed 001 (1.2) with w_i = Omega_i + R_i^T e_Y (omega0 = 1)."""
    T = sp.Integer(0)
    u = []
    for i, (R, Om) in enumerate(zip(Rs, Omegas)):
        w = Om + R.T * E_Y
        T += sp.Rational(1, 2) * (
            p.A[i] * w[0] ** 2 + (p.B[i] + p.L[i]) * w[1] ** 2 + (p.C[i] + p.L[i]) * w[2] ** 2
        )
        u.append(R * w.cross(E_1))
    for (i, j), n in zip(body_pairs(len(Rs)), p.N):
        T += n * u[i].dot(u[j])
    return T


def force_function(Rs: Sequence[sp.Matrix], p: _Symbols) -> sp.Expr:
    """U of seed 000 (circular orbit form; = seed 001 (1.2) for two bodies up to constants), omega0 = 1."""
    U = sp.Integer(0)
    for i, R in enumerate(Rs):
        U += -sp.Rational(3, 2) * (
            (p.A[i] - p.L[i]) * R[2, 0] ** 2 + p.B[i] * R[2, 1] ** 2 + p.C[i] * R[2, 2] ** 2
        )
    for (i, j), n in zip(body_pairs(len(Rs)), p.N):
        U += -n * Rs[i][:, 0].dot(Rs[j][:, 0]) + 3 * n * Rs[i][2, 0] * Rs[j][2, 0]
    return U


def _vee(W: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([W[2, 1], W[0, 2], W[1, 0]])


def _moved_frames(k: int):
    """R_i = R_i0 exp(theta_i^) to second order and Omega_i = vee(skew(E^T E')) (body-frame relative rate)."""
    R0 = rotation_symbols(k)
    th = [sp.Matrix(sp.symbols(f"th{i + 1}_1:4")) for i in range(k)]
    dth = [sp.Matrix(sp.symbols(f"dth{i + 1}_1:4")) for i in range(k)]
    Es = [exp_second_order(t) for t in th]
    Rs = [R * E for R, E in zip(R0, Es)]
    Oms = []
    for E, t, dt in zip(Es, th, dth):
        Edot = sum((E.diff(t[a]) * dt[a] for a in range(3)), sp.zeros(3, 3))
        W = E.T * Edot
        Oms.append(_vee((W - W.T) / 2))
    q = [x for t in th for x in t]
    dq = [x for t in dth for x in t]
    return R0, Rs, Oms, q, dq


def _quadratic_part(Lag: sp.Expr, ys: list, y_of_x: list, q: list, dq: list):
    """M = d2L/ddq2, F = d2L/ddq dq, K = -d2L/dq2 at q = dq = 0, by the chain rule through y = y(q, dq).

    L is a polynomial in the intermediate variables y (rotation entries and relative rates): with y0 = y(0),
    d2L/dx dz = sum L_yy'(y0) y_x y'_z + sum L_y(y0) y_xz (all derivatives of y at 0).
    """
    xs = q + dq
    zero = {x: 0 for x in xs}
    y0 = {y: e.subs(zero) for y, e in zip(ys, y_of_x)}
    Ly = [Lag.diff(y) for y in ys]
    Ly0 = [e.subs(y0) for e in Ly]
    Lyy0 = [[Ly[a].diff(ys[b]).subs(y0) for b in range(len(ys))] for a in range(len(ys))]
    J = [[e.diff(x).subs(zero) for x in xs] for e in y_of_x]
    Hy = [[[e.diff(x).diff(z).subs(zero) for z in xs] for x in xs] for e in y_of_x]
    n = len(xs)

    def second(i: int, j: int) -> sp.Expr:
        out = sum(Ly0[a] * Hy[a][i][j] for a in range(len(ys)) if Hy[a][i][j] != 0)
        for a in range(len(ys)):
            if J[a][i] == 0:
                continue
            for b in range(len(ys)):
                if J[b][j] != 0 and Lyy0[a][b] != 0:
                    out += Lyy0[a][b] * J[a][i] * J[b][j]
        return sp.expand(out)

    W = [[second(i, j) for j in range(n)] for i in range(n)]
    m = len(q)
    M = sp.Matrix(m, m, lambda a, b: W[m + a][m + b])
    F = sp.Matrix(m, m, lambda a, b: W[m + a][b])
    K = sp.Matrix(m, m, lambda a, b: -W[a][b])
    return M, F, K


def _intermediate(k: int):
    """Plain symbols for R_i entries and Omega_i (the Hamel variables) and their values in tangent coordinates."""
    Ry = rotation_symbols(k)
    Oy = [sp.Matrix(sp.symbols(f"W{i + 1}_1:4")) for i in range(k)]
    R0, Rs, Oms, q, dq = _moved_frames(k)
    ys = [x for R in Ry for x in R] + [x for O in Oy for x in O]
    y_of_x = [x for R in Rs for x in R] + [x for O in Oms for x in O]
    R0_syms = [sp.Symbol(f"R0_{s.name}") for R in R0 for s in R]
    rename = {s: r for s, r in zip([x for R in R0 for x in R], R0_syms)}
    y_of_x = [sp.expand(e.xreplace(rename)) for e in y_of_x]
    return Ry, Oy, ys, y_of_x, q, dq, R0_syms


@cache
def _body_symbolic() -> tuple[list, tuple]:
    """Arguments (R0 entries, A, B, C, L) and M, F, K of one body's own terms of T + U (L_i included)."""
    Ry, Oy, ys, y_of_x, q, dq, R0 = _intermediate(1)
    p = parameter_symbols(1)
    Lag = kinetic_energy(Ry, Oy, p) + force_function(Ry, p)
    return R0 + p.A + p.B + p.C + p.L, _quadratic_part(Lag, ys, y_of_x, q, dq)


@cache
def _pair_symbolic() -> tuple[list, tuple]:
    """Arguments (R_i0, R_j0 entries, N_ij) and M, F, K (6x6) of the coupling terms N_ij of T + U for one pair."""
    Ry, Oy, ys, y_of_x, q, dq, R0 = _intermediate(2)
    p = parameter_symbols(2)
    only_pair = _Symbols([0, 0], [0, 0], [0, 0], [0, 0], p.N)
    Lag = kinetic_energy(Ry, Oy, only_pair) + force_function(Ry, only_pair)
    return R0 + p.N, _quadratic_part(Lag, ys, y_of_x, q, dq)


@cache
def body_block() -> tuple[Callable, Callable, Callable]:
    """M, F, K of one body's own terms of T + U (L_i included), lambdified in (R0 entries, A, B, C, L)."""
    args, blocks = _body_symbolic()
    return tuple(sp.lambdify(args, X.tolist(), modules="numpy") for X in blocks)


@cache
def pair_block() -> tuple[Callable, Callable, Callable]:
    """M, F, K (6x6) of the coupling terms N_ij of T + U for one pair, lambdified in (R_i0, R_j0 entries, N_ij)."""
    args, blocks = _pair_symbolic()
    return tuple(sp.lambdify(args, X.tolist(), modules="numpy") for X in blocks)


def _integer_code(name: str, args: list, X: sp.Matrix) -> str:
    """X as integer-coefficient polynomials (asserted), printed for exact and ball arithmetic (mechanics.core.derivation.potential)."""
    for e in X:
        if e != 0:
            assert all(c.is_integer for c in sp.Poly(e, *e.free_symbols).coeffs()), e
    return polynomial_code(name, args, X.tolist())


def certified_blocks_code() -> str:
    """The code of M and G = F - F^T of the body terms and of the pair terms."""
    out = []
    for tag, (args, (M, F, _)) in (("body", _body_symbolic()), ("pair", _pair_symbolic())):
        out += [
            _integer_code(f"{tag}_M", args, sp.expand(M)),
            _integer_code(f"{tag}_G", args, sp.expand(F - F.T)),
        ]
    return "".join(out)


# ---------------------------------------------------------------------------------------------------------------
# Full nonlinear equations (Euler-Poincare / Hamel form of the same Lagrangian): R_i' = R_i Omega_i^,
#   d/dt dL/dOmega_i = dL/dOmega_i x Omega_i + tau_i,  tau_i,a = d/de L(R_i exp(e e_a^), Omega)|_{e=0}


@dataclass(frozen=True)
class HamelEquations:
    mass: Callable
    rhs: Callable


@cache
def hamel_equations(k: int) -> HamelEquations:
    """Hamel equations of T + U on SO(3)^k, derived and lambdified once per k."""
    Rs = rotation_symbols(k)
    p = parameter_symbols(k)
    Oms = [sp.Matrix(sp.symbols(f"W{i + 1}_1:4")) for i in range(k)]
    eps = [sp.Matrix(sp.symbols(f"e{i + 1}_1:4")) for i in range(k)]
    moved = [R * (sp.eye(3) + hat(e)) for R, e in zip(Rs, eps)]  # first order suffices for first derivatives
    Lag = kinetic_energy(moved, Oms, p) + force_function(moved, p)
    ez = {x: 0 for e in eps for x in e}
    W = [x for O in Oms for x in O]
    E = [x for e in eps for x in e]
    Pi = [Lag.diff(w) for w in W]
    mass = sp.Matrix(len(W), len(W), lambda a, b: sp.expand(Pi[a].diff(W[b]).subs(ez)))
    tau = [Lag.diff(e).subs(ez) for e in E]
    Pi0 = [x.subs(ez) for x in Pi]
    # time derivative of Pi through R: sum_b (d Pi / d e_b) Omega_b
    dPi_R = [sum(Pi[a].diff(E[b]).subs(ez) * W[b] for b in range(len(W))) for a in range(len(W))]
    rhs = []
    for i in range(k):
        P = sp.Matrix(Pi0[3 * i : 3 * i + 3])
        cross = P.cross(Oms[i])
        for a in range(3):
            rhs.append(sp.expand(tau[3 * i + a] + cross[a] - dPi_R[3 * i + a]))
    args = [x for R in Rs for x in R] + W + p.flat()
    return HamelEquations(
        mass=sp.lambdify(args, mass.tolist(), modules="numpy", cse=True),
        rhs=sp.lambdify(args, rhs, modules="numpy", cse=True),
    )

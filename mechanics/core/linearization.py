"""Lagrangian of a chain of hinged bodies on a circular orbit, its linearisation M q'' + G q' + K q = 0, and the
full nonlinear equations of motion, all derived from one sympy Lagrangian (omega0 = 1, time tau = omega0 t).

Kinetic energy and force function (seed 000, "Если орбита круговая ..."; seed 001 (1.2) for two bodies):

    T = 1/2 sum_i [A_i p_i^2 + (B_i + L_i) q_i^2 + (C_i + L_i) r_i^2]
        + sum_{i<j} N_ij sum_m (R_i (w_i x e1))_m (R_j (w_j x e1))_m
    U = -3/2 sum_i [(A_i - L_i) x31^2 + B_i x32^2 + C_i x33^2]
        - sum_{i<j} N_ij (x^(i)_{.1} . x^(j)_{.1}) + 3 sum_{i<j} N_ij x31^(i) x31^(j)

with w_i = (p_i, q_i, r_i) the absolute angular velocity in body axes, w_i = Omega_i + R_i^T e_Y (the orbital frame
turns at omega0 = 1 about Y; seed 001 (1.5): p = (alpha' + omega0) a21 + gamma', ...), and Omega_i^ = R_i^T R_i'.
Two bodies (seed 001): L_i = M a_i^2, N_12 = -M a1 a2.  One body: L = 0, no pairs.

Small rotations theta_i about body i's own axes, R_i = R_i0 exp(theta_i^), give L_2 = 1/2 q'^T M q' + q'^T F q
- 1/2 q^T K q; the Euler-Lagrange equations are M q'' + (F - F^T) q' + K q = 0, so G = F - F^T, and K is the
Hessian of -(T0 + U) = V of mechanics.core.potential (checked in the tests, not assumed).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from typing import Any

import numpy as np
import sympy as sp

from mechanics.core.intervals import is_exact, to_arb
from mechanics.core.pencil import Pencil
from mechanics.core.potential import (
    PotentialCoefficients,
    body_pairs,
    cached_code,
    exp_second_order,
    hat,
    hessian,
    polynomial_code,
    rotation_symbols,
)

E_Y = sp.Matrix([0, 1, 0])
E_1 = sp.Matrix([1, 0, 0])


@dataclass(frozen=True)
class HingedChain:
    """Inertial data of k hinged bodies: moments A_i, B_i, C_i, hinge terms L_i and couplings N_ij (seed 000 (5))."""

    A: tuple[Any, ...]
    B: tuple[Any, ...]
    C: tuple[Any, ...]
    L: tuple[Any, ...]
    N: tuple[tuple[tuple[int, int], Any], ...] = ()

    @property
    def k(self) -> int:
        """Number of bodies."""
        return len(self.A)

    def pair(self, i: int, j: int) -> Any:
        """N_ij for 0-based i < j (zero when uncoupled)."""
        return dict(self.N).get((i, j), 0)


def potential_coefficients(chain: HingedChain) -> PotentialCoefficients:
    """V = -(T0 + U): D1_i = A_i - C_i - L_i, D3_i = C_i - B_i, N_ij unchanged (seed 000, before "Плоская задача")."""
    return PotentialCoefficients(
        D1=tuple(a - c - l for a, c, l in zip(chain.A, chain.C, chain.L)),
        D3=tuple(c - b for b, c in zip(chain.B, chain.C)),
        N=chain.N,
    )


# ---------------------------------------------------------------------------------------------------------------
# The symbolic Lagrangian


@dataclass(frozen=True)
class _Symbols:
    A: list
    B: list
    C: list
    L: list
    N: list

    def flat(self) -> list:
        return self.A + self.B + self.C + self.L + self.N


def _parameter_symbols(k: int) -> _Symbols:
    s = lambda name: [sp.Symbol(f"{name}_{i + 1}") for i in range(k)]  # noqa: E731
    return _Symbols(
        s("A"), s("B"), s("C"), s("L"), [sp.Symbol(f"N_{i + 1}{j + 1}") for i, j in body_pairs(k)]
    )


def _parameter_values(chain: HingedChain) -> list[float]:
    vals = (
        list(chain.A)
        + list(chain.B)
        + list(chain.C)
        + list(chain.L)
        + [chain.pair(i, j) for i, j in body_pairs(chain.k)]
    )
    return [float(v) for v in vals]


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
    p = _parameter_symbols(1)
    Lag = kinetic_energy(Ry, Oy, p) + force_function(Ry, p)
    return R0 + p.A + p.B + p.C + p.L, _quadratic_part(Lag, ys, y_of_x, q, dq)


@cache
def _pair_symbolic() -> tuple[list, tuple]:
    """Arguments (R_i0, R_j0 entries, N_ij) and M, F, K (6x6) of the coupling terms N_ij of T + U for one pair."""
    Ry, Oy, ys, y_of_x, q, dq, R0 = _intermediate(2)
    p = _parameter_symbols(2)
    only_pair = _Symbols([0, 0], [0, 0], [0, 0], [0, 0], p.N)
    Lag = kinetic_energy(Ry, Oy, only_pair) + force_function(Ry, only_pair)
    return R0 + p.N, _quadratic_part(Lag, ys, y_of_x, q, dq)


@cache
def _body_block() -> tuple[Callable, Callable, Callable]:
    """M, F, K of one body's own terms of T + U (L_i included), lambdified in (R0 entries, A, B, C, L)."""
    args, blocks = _body_symbolic()
    return tuple(sp.lambdify(args, X.tolist(), modules="numpy") for X in blocks)


@cache
def _pair_block() -> tuple[Callable, Callable, Callable]:
    """M, F, K (6x6) of the coupling terms N_ij of T + U for one pair, lambdified in (R_i0, R_j0 entries, N_ij)."""
    args, blocks = _pair_symbolic()
    return tuple(sp.lambdify(args, X.tolist(), modules="numpy") for X in blocks)


def _integer_code(name: str, args: list, X: sp.Matrix) -> str:
    """X as integer-coefficient polynomials (asserted), printed for exact and ball arithmetic (mechanics.core.potential)."""
    for e in X:
        if e != 0:
            assert all(c.is_integer for c in sp.Poly(e, *e.free_symbols).coeffs()), e
    return polynomial_code(name, args, X.tolist())


def _derive_certified_blocks() -> str:
    """The code of M and G = F - F^T of the body terms and of the pair terms."""
    out = []
    for tag, (args, (M, F, _)) in (("body", _body_symbolic()), ("pair", _pair_symbolic())):
        out += [
            _integer_code(f"{tag}_M", args, sp.expand(M)),
            _integer_code(f"{tag}_G", args, sp.expand(F - F.T)),
        ]
    return "".join(out)


@cache
def _certified_blocks() -> tuple[Callable, Callable, Callable, Callable]:
    """M and G = F - F^T of the body terms and of the pair terms, for exact (Fraction) or ball (arb) arguments;
    derived once and kept on disk (mechanics.core.potential.cached_code)."""
    ns = cached_code("linearization_blocks", __file__, _derive_certified_blocks)
    return ns["body_M"], ns["body_G"], ns["pair_M"], ns["pair_G"]


def _lift(values: list) -> list:
    """All exact (int/Fraction) stay exact; otherwise every value becomes a ball (floats at their binary value)."""
    if all(is_exact(v) for v in values):
        return [Fraction(v) for v in values]
    return [to_arb(v) for v in values]


def linearize_certified(chain: HingedChain, Rs: Sequence) -> Pencil:
    """M q'' + G q' + K q = 0 at R_1..R_k in exact rationals (int/Fraction input) or balls (any arb or float input).

    Same Lagrangian as linearize(); K is the Hessian of V (mechanics.core.potential.hessian), equal to the pencil's
    stiffness (tests/models/core/test_linearization.py).  Entries are nested lists of Fractions or of arb balls."""
    k = chain.k
    n = 3 * k
    flat = [
        [R[m][n_] if isinstance(R, (list, tuple)) else R[m, n_] for m in range(3) for n_ in range(3)]
        for R in Rs
    ]
    params = [[chain.A[i], chain.B[i], chain.C[i], chain.L[i]] for i in range(k)]
    pairs = [(i, j, nij) for (i, j), nij in chain.N if nij != 0]
    values = _lift(
        [x for f in flat for x in f] + [x for p in params for x in p] + [nij for _, _, nij in pairs]
    )
    cut = 9 * k
    flat = [values[9 * i : 9 * i + 9] for i in range(k)]
    params = [values[cut + 4 * i : cut + 4 * i + 4] for i in range(k)]
    nvals = values[cut + 4 * k :]
    zero = values[0] * 0
    M = [[zero for _ in range(n)] for _ in range(n)]
    G = [[zero for _ in range(n)] for _ in range(n)]
    bM, bG, pM, pG = _certified_blocks()
    for i in range(k):
        for X, f in ((M, bM), (G, bG)):
            B = f(*(flat[i] + params[i]))
            for a in range(3):
                for b in range(3):
                    X[3 * i + a][3 * i + b] += B[a][b]
    for (i, j, _), nij in zip(pairs, nvals):
        idx = list(range(3 * i, 3 * i + 3)) + list(range(3 * j, 3 * j + 3))
        for X, f in ((M, pM), (G, pG)):
            B = f(*(flat[i] + flat[j] + [nij]))
            for a in range(6):
                for b in range(6):
                    X[idx[a]][idx[b]] += B[a][b]
    Rv = [[[flat[i][3 * m + c] for c in range(3)] for m in range(3)] for i in range(k)]
    K = hessian(potential_coefficients(chain), Rv)
    return Pencil(M=M, G=G, K=K)


def frozen_coordinates(chain: HingedChain) -> tuple[int, ...]:
    """Tangent coordinates that are not degrees of freedom: the spin of a rod (A_i = 0, hence B_i = C_i) about its axis.

    With A_i = 0 the triangle inequality forces B_i = C_i; then T and U do not depend on the rotation of body i about
    its x axis nor on its rate (the axis e1 is fixed by it, q^2 + r^2 and x32^2 + x33^2 are invariant): coordinate
    3i is cyclic with zero inertia and is removed before the stability tests."""
    out = []
    for i in range(chain.k):
        if chain.A[i] == 0:
            if chain.B[i] != chain.C[i]:
                raise ValueError(f"body {i + 1}: A = 0 needs B = C (triangle inequality)")
            out.append(3 * i)
    return tuple(out)


COORDINATE_AXES = ("x", "y", "z")


def coordinate_names(k: int) -> tuple[str, ...]:
    """Names of the tangent coordinates theta: 'body1 about x', ... (small rotations about the body's own axes)."""
    return tuple(f"body{i + 1} about {a}" for i in range(k) for a in COORDINATE_AXES)


def _rot_args(Rs: Sequence) -> list[float]:
    return [float(np.asarray(R, dtype=float)[m, n]) for R in Rs for m in range(3) for n in range(3)]


def linearize(chain: HingedChain, Rs: Sequence) -> Pencil:
    """M q'' + G q' + K q = 0 at the equilibrium R_1..R_k (float), q = small rotations about the body axes.

    The Lagrangian is a sum of one-body terms and pair terms; each kind is derived once by sympy and the blocks added.
    """
    k = chain.k
    M, F, K = (np.zeros((3 * k, 3 * k)) for _ in range(3))
    flat = [_rot_args([R]) for R in Rs]
    body = _body_block()
    for i in range(k):
        args = flat[i] + [float(chain.A[i]), float(chain.B[i]), float(chain.C[i]), float(chain.L[i])]
        for X, f in zip((M, F, K), body):
            X[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] += np.array(f(*args), dtype=float)
    for (i, j), n in chain.N:
        if n == 0:
            continue
        idx = list(range(3 * i, 3 * i + 3)) + list(range(3 * j, 3 * j + 3))
        for X, f in zip((M, F, K), _pair_block()):
            X[np.ix_(idx, idx)] += np.array(f(*(flat[i] + flat[j] + [float(n)])), dtype=float)
    return Pencil(M=(M + M.T) / 2, G=F - F.T, K=(K + K.T) / 2)


# ---------------------------------------------------------------------------------------------------------------
# Full nonlinear equations (Euler-Poincare / Hamel form of the same Lagrangian): R_i' = R_i Omega_i^,
#   d/dt dL/dOmega_i = dL/dOmega_i x Omega_i + tau_i,  tau_i,a = d/de L(R_i exp(e e_a^), Omega)|_{e=0}


@dataclass(frozen=True)
class _DynamicsCompiled:
    mass: Callable
    rhs: Callable


@cache
def _dynamics_compiled(k: int) -> _DynamicsCompiled:
    """Hamel equations of T + U on SO(3)^k, derived and lambdified once per k."""
    Rs = rotation_symbols(k)
    p = _parameter_symbols(k)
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
    return _DynamicsCompiled(
        mass=sp.lambdify(args, mass.tolist(), modules="numpy", cse=True),
        rhs=sp.lambdify(args, rhs, modules="numpy", cse=True),
    )


def equations_of_motion(chain: HingedChain) -> Callable[[float, np.ndarray], np.ndarray]:
    """f(t, y) for scipy's solve_ivp; y = (R_1 row-major, ..., R_k, Omega_1, ..., Omega_k), Omega relative, body axes."""
    c = _dynamics_compiled(chain.k)
    pv = _parameter_values(chain)
    k = chain.k

    def f(t: float, y: np.ndarray) -> np.ndarray:
        Rs = [y[9 * i : 9 * i + 9].reshape(3, 3) for i in range(k)]
        W = y[9 * k :]
        args = list(y[: 9 * k]) + list(W) + pv
        Wdot = np.linalg.solve(np.array(c.mass(*args), dtype=float), np.array(c.rhs(*args), dtype=float))
        Rdot = [
            R @ np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
            for R, w in zip(Rs, W.reshape(k, 3))
        ]
        return np.concatenate([r.ravel() for r in Rdot] + [Wdot])

    return f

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
Hessian of -(T0 + U) = V of mechanics.core.derivation.potential (checked in the tests, not assumed).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from flint import fmpq

from mechanics.core.derivation.generated import cached_code
from mechanics.core.derivation.potential import PotentialCoefficients, body_pairs, hessian
from mechanics.core.numbers.intervals import is_exact, to_arb, to_fmpq
from mechanics.core.numbers.rationals import to_fraction

LAGRANGIAN = str(Path(__file__).with_name("lagrangian.py"))
"""The module that derives the blocks: its text keys their cached code."""


@dataclass(frozen=True)
class Pencil:
    """The linearisation M q'' + G q' + K q = 0 in small body-frame rotations (G skew, M and K symmetric).

    Entries are floats (numpy arrays, each float its exact binary value), exact rationals or arb balls."""

    M: Any
    G: Any
    K: Any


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


def _parameter_values(chain: HingedChain) -> list[float]:
    vals = (
        list(chain.A)
        + list(chain.B)
        + list(chain.C)
        + list(chain.L)
        + [chain.pair(i, j) for i, j in body_pairs(chain.k)]
    )
    return [float(v) for v in vals]


def _derived_blocks() -> str:
    """The code of the blocks, derived from the sympy Lagrangian (imported only here, when the cache misses)."""
    from mechanics.core.derivation.lagrangian import certified_blocks_code

    return certified_blocks_code()


@cache
def certified_blocks() -> tuple[Callable, Callable, Callable, Callable]:
    """M and G = F - F^T of the body terms and of the pair terms, for exact (Fraction) or ball (arb) arguments;
    derived once and kept on disk (mechanics.core.derivation.generated.cached_code)."""
    ns = cached_code("linearization_blocks", LAGRANGIAN, _derived_blocks)
    return ns["body_M"], ns["body_G"], ns["pair_M"], ns["pair_G"]


def _lift(values: list) -> list:
    """All exact (int/Fraction) stay exact, as FLINT rationals (fast); otherwise every value becomes a ball (floats at
    their binary value)."""
    if all(is_exact(v) for v in values):
        return [to_fmpq(v) for v in values]
    return [to_arb(v) for v in values]


def _as_fraction(X: list[list]) -> list[list]:
    """Exact entries (FLINT rationals) as Fractions, the type of exact answers; balls as they are."""
    return [[to_fraction(x) if isinstance(x, fmpq) else x for x in row] for row in X]


def linearize_certified(chain: HingedChain, Rs: Sequence) -> Pencil:
    """M q'' + G q' + K q = 0 at R_1..R_k in exact rationals (int/Fraction input) or balls (any arb or float input).

    Same Lagrangian as linearize(); K is the Hessian of V (mechanics.core.derivation.potential.hessian), equal to the pencil's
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
    bM, bG, pM, pG = certified_blocks()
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
    return Pencil(M=_as_fraction(M), G=_as_fraction(G), K=K)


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
    from mechanics.core.derivation.lagrangian import body_block, pair_block

    body = body_block()
    for i in range(k):
        args = flat[i] + [float(chain.A[i]), float(chain.B[i]), float(chain.C[i]), float(chain.L[i])]
        for X, f in zip((M, F, K), body):
            X[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] += np.array(f(*args), dtype=float)
    for (i, j), n in chain.N:
        if n == 0:
            continue
        idx = list(range(3 * i, 3 * i + 3)) + list(range(3 * j, 3 * j + 3))
        for X, f in zip((M, F, K), pair_block()):
            X[np.ix_(idx, idx)] += np.array(f(*(flat[i] + flat[j] + [float(n)])), dtype=float)
    return Pencil(M=(M + M.T) / 2, G=F - F.T, K=(K + K.T) / 2)


def equations_of_motion(chain: HingedChain) -> Callable[[float, np.ndarray], np.ndarray]:
    """f(t, y) for scipy's solve_ivp; y = (R_1 row-major, ..., R_k, Omega_1, ..., Omega_k), Omega relative, body axes."""
    from mechanics.core.derivation.lagrangian import hamel_equations

    c = hamel_equations(chain.k)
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

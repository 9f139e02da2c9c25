"""The chain's equations as a family over parameters in which they are polynomial: the coefficient-parameter
homotopy's parameter space (Sommese-Wampler 2005, ch. 7) for chains in general position.

2V = Y^T Q Y - 3 Z^T Q Z (mechanics.chain.model). The torques are linear in Q, and Q's blocks are

    Q_jj = -J'_j                        (any symmetric 3 x 3: the body's tensor less its hinge-mass terms)
    Q_jk = V_j W_jk V_k^T   (j != k)    V_j = [prev_j, next_j] (those the body has), W_jk from the masses,

since r_i = sum_j R_j c_ij with c_ij = alpha_ij next_j + beta_ij prev_j, so that sum_i m_i c_ij c_ik^T lies in
the span of the outer products of body j's and body k's hinge points. The parameters are p = (J'_j, V_j, W_jk):
every chain of N bodies in space is a member (V_j of any rank), and Q is polynomial, of degree 3, in p. Along a
straight path p(t) = (1 - t) p0 + t p1 from a generic complex p0 the torques are polynomial in t, so the
homotopy is sum_k t^k P_k(x) with quadratic P_k (homotopy.homotopies.Homotopy). The family is at least as large
as the physical one (W is any matrix, not one made of masses): by Morgan-Sommese's theorem every isolated
solution at any member is still the end of a path from the generic member's solutions.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from groebner.system import System
from homotopy.homotopies import Homotopy
from homotopy.quadratic import Quadratic
from mechanics.chain.model import ChainModel, _unit, q_matrix, torque_template, variables

SYMMETRIC = [(a, c) for a in range(3) for c in range(a, 3)]


@dataclass(frozen=True)
class Layout:
    """Where each parameter sits in p: N bodies, body j's hinge columns k_j (1 at the ends, 2 between)."""

    n: int

    @property
    def columns(self) -> tuple[int, ...]:
        return tuple(1 if self.n == 1 else (1 if j in (0, self.n - 1) else 2) for j in range(self.n))

    @property
    def pairs(self) -> tuple[tuple[int, int], ...]:
        return tuple((j, k) for j in range(self.n) for k in range(j + 1, self.n))

    @property
    def size(self) -> int:
        k = self.columns
        return 6 * self.n + 3 * sum(k) * (self.n > 1) + sum(k[j] * k[l] for j, l in self.pairs)

    def split(
        self, p: np.ndarray
    ) -> tuple[list[np.ndarray], list[np.ndarray], dict[tuple[int, int], np.ndarray]]:
        """p -> (J'_j symmetric 3 x 3, V_j 3 x k_j, W_jk k_j x k_k)."""
        at = 0
        Js = []
        for _ in range(self.n):
            J = np.zeros((3, 3), p.dtype)
            for (a, c), v in zip(SYMMETRIC, p[at : at + 6]):
                J[a, c] = J[c, a] = v
            Js.append(J)
            at += 6
        Vs = []
        for k in self.columns if self.n > 1 else ():
            Vs.append(p[at : at + 3 * k].reshape(3, k))
            at += 3 * k
        Ws = {}
        for j, l in self.pairs:
            kj, kl = self.columns[j], self.columns[l]
            Ws[(j, l)] = p[at : at + kj * kl].reshape(kj, kl)
            at += kj * kl
        return Js, Vs, Ws

    def q(self, p: np.ndarray) -> np.ndarray:
        """Q(p), 3N x 3N."""
        Js, Vs, Ws = self.split(p)
        Q = np.zeros((3 * self.n, 3 * self.n), p.dtype)
        for j, J in enumerate(Js):
            Q[3 * j : 3 * j + 3, 3 * j : 3 * j + 3] = -J
        for (j, l), W in Ws.items():
            B = Vs[j] @ W @ Vs[l].T
            Q[3 * j : 3 * j + 3, 3 * l : 3 * l + 3] = B
            Q[3 * l : 3 * l + 3, 3 * j : 3 * j + 3] = B.T
        return Q


def hinge_columns(model: ChainModel) -> list[np.ndarray]:
    """V_j = [prev_j, next_j] (those body j has), as doubles."""
    out = []
    for b in model.bodies:
        cols = [v for v in (b.prev, b.next) if v is not None]
        out.append(np.array([[float(c) for c in v] for v in cols], float).T)
    return out


def parameters_of(model: ChainModel) -> np.ndarray:
    """The chain's point p1 of the family: J'_j = -Q_jj, V_j its hinge points, W_jk = V_j^+ Q_jk V_k^+T."""
    lay = Layout(model.n)
    Q = np.array([[float(v) for v in row] for row in q_matrix(model)])
    parts = [np.array([-Q[3 * j + a, 3 * j + c] for a, c in SYMMETRIC]) for j in range(model.n)]
    Vs = hinge_columns(model) if model.n > 1 else []
    parts += [V.ravel() for V in Vs]
    for j, l in lay.pairs:
        block = Q[3 * j : 3 * j + 3, 3 * l : 3 * l + 3]
        W = np.linalg.pinv(Vs[j]) @ block @ np.linalg.pinv(Vs[l]).T
        if not np.allclose(Vs[j] @ W @ Vs[l].T, block, rtol=1e-12, atol=1e-12 * (1 + np.abs(block).max())):
            raise ArithmeticError(f"Q's block ({j + 1}, {l + 1}) is not in the span of the hinge points")
        parts.append(W.ravel())
    return np.concatenate(parts).astype(complex)


@cache
def _torque_tensor(n: int) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """T with H_torque[e, j, k] = sum_q T[e, j, k, q] Q_q over the upper entries q of Q (spatial chains)."""
    template = torque_template(n, False)
    N = 3 * n
    flat = [(a, b) for a in range(N) for b in range(a, N)]
    index = {ab: i for i, ab in enumerate(flat)}
    nv = 6 * n
    T = np.zeros((len(template), nv, nv, len(flat)))
    for e, eq in enumerate(template):
        for mono, lin in eq:
            idx = [i for i, k in enumerate(mono) for _ in range(k)]
            j, k = idx
            for ab, c in lin:
                if j == k:
                    T[e, j, j, index[ab]] += 2 * c
                else:
                    T[e, j, k, index[ab]] += c
                    T[e, k, j, index[ab]] += c
    return T, flat


def torque_part(n: int, Q: np.ndarray) -> np.ndarray:
    """The torques' Hessians H[e] (they are homogeneous quadrics) for a numeric Q."""
    T, flat = _torque_tensor(n)
    q = np.array([Q[a, b] for a, b in flat])
    return T @ q


@cache
def _unit_quadratic(n: int) -> Quadratic:
    """|y_i| = |z_i| = 1, y_i . z_i = 0 as a Quadratic, in the rows the system gives them."""
    polys = [f for body in _unit(n, False) for f in body]
    return Quadratic.of(System(variables(n, False), tuple(polys)))


def _rows(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The rows of chain_system's order held by torques and by orthonormality: per body 3 torques, then 3 units."""
    torque = np.array([6 * i + k for i in range(n) for k in range(3)])
    unit = np.array([6 * i + 3 + k for i in range(n) for k in range(3)])
    return torque, unit


def system_at(n: int, Q: np.ndarray, with_unit: bool = True) -> Quadratic:
    """The spatial chain's 6N quadrics (chain_system's order) at a numeric Q; the torques alone if not with_unit."""
    nv = 6 * n
    c, L, H = np.zeros(nv, complex), np.zeros((nv, nv), complex), np.zeros((nv, nv, nv), complex)
    torque, unit = _rows(n)
    H[torque] = torque_part(n, Q)
    if with_unit:
        u = _unit_quadratic(n)
        c[unit], L[unit], H[unit] = u.c, u.L, u.H
    return Quadratic(c, L, H)


def segment(n: int, p0: np.ndarray, p1: np.ndarray) -> Homotopy:
    """H(x, t) = F(x; p((1 - t) p0 + t p1)) as sum_k t^k P_k: Q(t) is a cubic in t, interpolated at 4 nodes."""
    lay = Layout(n)
    nodes = np.array([0.0, 1 / 3, 2 / 3, 1.0])
    Qs = np.array([lay.q((1 - s) * p0 + s * p1) for s in nodes])
    coeffs = np.linalg.solve(np.vander(nodes, 4, increasing=True), Qs.reshape(4, -1)).reshape(Qs.shape)
    parts = [system_at(n, coeffs[k], with_unit=(k == 0)) for k in range(4)]
    return Homotopy(tuple(parts))


def exact_q_equal(model: ChainModel, p: np.ndarray) -> float:
    """max |Q(p) - Q(model)|: how well the family's point reproduces the chain (rounding only)."""
    Q = np.array([[float(v) for v in row] for row in q_matrix(model)])
    return float(np.abs(Layout(model.n).q(p) - Q).max())


def random_between(p0: np.ndarray, p1: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A random complex member near the segment p0 -> p1: a detour for paths that the straight segment lost."""
    mid = 0.5 * (p0 + p1)
    scale = np.abs(p1 - p0) + 1e-3
    return mid + scale * (rng.normal(size=len(p0)) + 1j * rng.normal(size=len(p0))) * 0.5

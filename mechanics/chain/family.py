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
from fractions import Fraction
from functools import cache, cached_property

import numpy as np

from groebner.certify import CertifiedPoint
from groebner.system import Polynomial, System
from homotopy.homotopies import Homotopy
from homotopy.quadratic import Quadratic
from homotopy.trace import Line
from mechanics.chain.model import (
    SLICE_COLUMN,
    ChainBody,
    ChainModel,
    _unit,
    q_matrix,
    slice_normals,
    torque_template,
    variables,
)

SYMMETRIC = [(a, c) for a in range(3) for c in range(a, 3)]


@dataclass(frozen=True)
class Layout:
    """Where each parameter sits in p: N bodies, body j's hinge columns k_j (1 at the ends, 2 between), and the
    bodies symmetric about a frame axis with their hinge points on it (`free`).

    A body symmetric about e_k with its hinge points on it (mechanics.chain.model.symmetry_axis) has J'_j =
    a e_k e_k^T + b (I - e_k e_k^T) and V_j = e_k c^T: two and k_j parameters instead of six and 3 k_j. Every member
    of that family is unchanged by turns of the body about e_k, its torque about e_k vanishes identically, and the
    gauge slice (`Slice`) makes its equilibria isolated."""

    n: int
    free: tuple[int | None, ...] = ()
    """Per body, the axis e_k it is symmetric about (None: any tensor, hinge points anywhere); (): none is."""

    def axis(self, j: int) -> int | None:
        return self.free[j] if self.free else None

    @property
    def columns(self) -> tuple[int, ...]:
        return tuple(1 if self.n == 1 else (1 if j in (0, self.n - 1) else 2) for j in range(self.n))

    @property
    def pairs(self) -> tuple[tuple[int, int], ...]:
        return tuple((j, k) for j in range(self.n) for k in range(j + 1, self.n))

    @property
    def size(self) -> int:
        k = self.columns
        free = [self.axis(j) is not None for j in range(self.n)]
        inertia = sum(2 if f else 6 for f in free)
        hinges = sum((1 if f else 3) * kj for f, kj in zip(free, k)) if self.n > 1 else 0
        return inertia + hinges + sum(k[j] * k[l] for j, l in self.pairs)

    def split(
        self, p: np.ndarray
    ) -> tuple[list[np.ndarray], list[np.ndarray], dict[tuple[int, int], np.ndarray]]:
        """p -> (J'_j symmetric 3 x 3, V_j 3 x k_j, W_jk k_j x k_k)."""
        at = 0
        Js = []
        for j in range(self.n):
            J = np.zeros((3, 3), p.dtype)
            k = self.axis(j)
            if k is None:
                for (a, c), v in zip(SYMMETRIC, p[at : at + 6]):
                    J[a, c] = J[c, a] = v
                at += 6
            else:
                J[np.diag_indices(3)] = p[at + 1]
                J[k, k] = p[at]
                at += 2
            Js.append(J)
        Vs = []
        for j, kj in enumerate(self.columns if self.n > 1 else ()):
            k = self.axis(j)
            if k is None:
                Vs.append(p[at : at + 3 * kj].reshape(3, kj))
                at += 3 * kj
            else:
                V = np.zeros((3, kj), p.dtype)
                V[k] = p[at : at + kj]
                Vs.append(V)
                at += kj
        Ws = {}
        for j, l in self.pairs:
            kj, kl = self.columns[j], self.columns[l]
            Ws[(j, l)] = p[at : at + kj * kl].reshape(kj, kl)
            at += kj * kl
        return Js, Vs, Ws

    def linear(self) -> np.ndarray:
        """The coordinates of p that Q(p) is linear in: J'_j and W_jk (not the hinge columns V_j, which W meets in
        V_j W_jk V_k^T)."""
        _, Vs, _ = self.split(np.arange(1, self.size + 1, dtype=float))  # index + 1: 0 is no parameter
        mask = np.ones(self.size, bool)
        for V in Vs:
            mask[V[V > 0].astype(int) - 1] = False
        return mask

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


def parameters_of(model: ChainModel, free: tuple[int | None, ...] = ()) -> np.ndarray:
    """The chain's point p1 of the family (`Layout(n, free)`): J'_j = -Q_jj, V_j its hinge points, W_jk = V_j^+ Q_jk
    V_k^+T; a body symmetric about e_k as its two moments and its hinge points' k-th coordinates."""
    Q = np.array([[float(v) for v in row] for row in q_matrix(model)])
    return _parameters(Layout(model.n, free), Q, hinge_columns(model) if model.n > 1 else [])


def _parameters(lay: Layout, Q: np.ndarray, Vs: list[np.ndarray], exact: bool = True) -> np.ndarray:
    """`parameters_of` from Q and the hinge columns V_j as doubles: a free body's block and hinge points checked to
    be symmetric about its axis exactly, or (`exact` False: a body turned onto it, `Turn`) to rounding."""

    def same(a: np.ndarray, b: np.ndarray) -> bool:
        return (
            np.array_equal(a, b)
            if exact
            else np.allclose(a, b, rtol=1e-12, atol=1e-12 * (1 + np.abs(Q).max()))
        )

    parts = []
    for j in range(lay.n):
        block = -Q[3 * j : 3 * j + 3, 3 * j : 3 * j + 3]
        k = lay.axis(j)
        if k is None:
            parts.append(np.array([block[a, c] for a, c in SYMMETRIC]))
            continue
        expected = np.full(3, block[(k + 1) % 3, (k + 1) % 3])
        expected[k] = block[k, k]
        off_axis = bool(Vs) and not same(np.delete(Vs[j], k, axis=0), np.zeros((2, Vs[j].shape[1])))
        if off_axis or not same(block, np.diag(expected)):
            raise ArithmeticError(
                f"body {j + 1} is not symmetric about its {'xyz'[k]} axis with its hinges on it"
            )
        parts.append(expected[[k, (k + 1) % 3]])
    for j, V in enumerate(Vs):
        k = lay.axis(j)
        parts.append(V.ravel() if k is None else V[k])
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


def segment(lay: Layout, p0: np.ndarray, p1: np.ndarray) -> Homotopy:
    """H(x, t) = F(x; p((1 - t) p0 + t p1)) as sum_k t^k P_k: Q(t) is a cubic in t, interpolated at 4 nodes."""
    n = lay.n
    nodes = np.array([0.0, 1 / 3, 2 / 3, 1.0])
    Qs = np.array([lay.q((1 - s) * p0 + s * p1) for s in nodes])
    coeffs = np.linalg.solve(np.vander(nodes, 4, increasing=True), Qs.reshape(4, -1)).reshape(Qs.shape)
    parts = [system_at(n, coeffs[k], with_unit=(k == 0)) for k in range(4)]
    return Homotopy(tuple(parts))


@dataclass(frozen=True)
class Slice:
    """The gauge slice of the free bodies with its unknowns eliminated: per body j symmetric about e_k (`Layout`), its
    torque about e_k (identically zero) dropped and its slice unknown (mechanics.chain.model.slice_variable) set to
    0. Every circle of the body's turns about e_k meets the slice twice, a turn by pi apart
    (mechanics.chain.model.chain_system with gauge=True): there its equilibria are isolated."""

    layout: Layout

    @property
    def dropped(self) -> tuple[tuple[int, int], ...]:
        """(torque row, slice unknown) of each free body, in chain_system's order (6 per body)."""
        lay = self.layout
        return tuple(
            (6 * j + k, 6 * j + SLICE_COLUMN[k]) for j in range(lay.n) if (k := lay.axis(j)) is not None
        )

    @property
    def rows(self) -> np.ndarray:
        gone = {r for r, _ in self.dropped}
        return np.array([e for e in range(6 * self.layout.n) if e not in gone])

    @property
    def columns(self) -> np.ndarray:
        gone = {v for _, v in self.dropped}
        return np.array([v for v in range(6 * self.layout.n) if v not in gone])

    def quadratic(self, q: Quadratic) -> Quadratic:
        """A member's 6N quadrics (system_at's order) on the slice."""
        r, c = self.rows, self.columns
        return Quadratic(q.c[r], q.L[np.ix_(r, c)], q.H[np.ix_(r, c, c)])

    def homotopy(self, h: Homotopy) -> Homotopy:
        return Homotopy(tuple(self.quadratic(P) for P in h.parts))

    def system(self, sliced: System) -> System:
        """chain_system(model, gauge=True) without the slice's equations x_v = 0 and unknowns x_v (set to 0)."""
        gone = {v for _, v in self.dropped}
        keep = self.columns.tolist()
        eqs = []
        for f in sliced.equations:
            (mono, _), *rest = f.terms
            if not rest and sum(mono) == 1 and any(mono[v] for v in gone):
                continue
            terms = {tuple(m[j] for j in keep): c for m, c in f.terms if not any(m[v] for v in gone)}
            eqs.append(Polynomial.from_terms(terms))
        return System(tuple(sliced.variables[j] for j in keep), tuple(eqs))

    def lift(self, p: CertifiedPoint) -> CertifiedPoint:
        """A certified point of the sliced system as one of chain_system(model, gauge=True): x_v = 0 exactly."""
        n = 6 * self.layout.n
        mid, rad = [0j] * n, [0.0] * n
        cols = self.columns.tolist()
        for i, j in enumerate(cols):
            mid[j], rad[j] = p.midpoint[i], p.radius[i]
        zeros = tuple(sorted([cols[i] for i in p.zeros] + [v for _, v in self.dropped]))
        return CertifiedPoint(tuple(mid), tuple(rad), p.real, zeros, p.orbit, p.multiplicity)


def reversed_chain(model: ChainModel) -> ChainModel:
    """The same satellite read from its other end: the bodies in reverse order, each one's hinge points prev and next
    swapped. Its Q is the chain's with the bodies' 3 x 3 blocks in reverse order (mechanics.chain.model.q_matrix)."""
    return ChainModel(tuple(ChainBody(b.mass, b.inertia, b.next, b.prev) for b in reversed(model.bodies)))


def body_reversed(n: int) -> np.ndarray:
    """Each of the 6N unknowns (and quadrics) of system_at's order moved to the same place in body N - 1 - j's block
    (its own inverse)."""
    return np.array([6 * (n - 1 - j) + a for j in range(n) for a in range(6)])


def reordered(h: Homotopy, rows: np.ndarray, columns: np.ndarray) -> Homotopy:
    """h with its quadric rows[i] as the i-th and its unknown columns[j] as the j-th."""
    return Homotopy(
        tuple(
            Quadratic(P.c[rows], P.L[np.ix_(rows, columns)], P.H[np.ix_(rows, columns, columns)])
            for P in h.parts
        )
    )


@dataclass(frozen=True)
class Reversal:
    """The gauge slice of `layout` reached through the family of the chain read from its other end (`reversed_chain`,
    whose free bodies are `other`): system_at(n, Q) with Q's blocks reversed is system_at(n, Q) with its quadrics
    and unknowns moved blockwise to body N - 1 - j, so a homotopy of the other family on its slice, permuted, is one
    of this chain's slice. One kept start serves both ends (three bodies: a boom first or last)."""

    layout: Layout

    @property
    def other(self) -> Layout:
        return Layout(self.layout.n, tuple(reversed(self.layout.free)))

    def _order(self, mine: np.ndarray, theirs: np.ndarray) -> np.ndarray:
        """For each of my kept indices (rows or columns), where its image sits among the other slice's."""
        place = {int(v): i for i, v in enumerate(theirs)}
        moved = body_reversed(self.layout.n)
        return np.array([place[int(moved[v])] for v in mine])

    @cached_property
    def rows(self) -> np.ndarray:
        return self._order(Slice(self.layout).rows, Slice(self.other).rows)

    @cached_property
    def columns(self) -> np.ndarray:
        return self._order(Slice(self.layout).columns, Slice(self.other).columns)

    def quadratic(self, q: Quadratic) -> Quadratic:
        """A quadratic system on the other slice, in this slice's order."""
        return self.homotopy(Homotopy((q,))).parts[0]

    def homotopy(self, h: Homotopy) -> Homotopy:
        return reordered(h, self.rows, self.columns)

    def points(self, x: np.ndarray) -> np.ndarray:
        """Points of the other slice (rows) in this slice's unknowns."""
        return x[:, self.columns]


def member_at(lay: Layout, p: np.ndarray) -> Quadratic:
    """The member p's equations (system_at of Q(p)) on the free bodies' slice."""
    return Slice(lay).quadratic(system_at(lay.n, lay.q(p)))


def linear_direction(lay: Layout, rng: np.random.Generator) -> np.ndarray:
    """A random complex direction v in the coordinates Q is linear in (`Layout.linear`), 0 in the others."""
    v = np.zeros(lay.size, complex)
    mask = lay.linear()
    v[mask] = rng.normal(size=int(mask.sum())) + 1j * rng.normal(size=int(mask.sum()))
    return v


def line_through(lay: Layout, p0: np.ndarray, rng: np.random.Generator) -> Line:
    """A random complex line of the family through its member p0 along `linear_direction`: the members p0 + lambda v
    are F0 + lambda Fv (homotopy.trace.Line), each a member of the family, generic with p0 for all but finitely many
    lambda."""
    v = linear_direction(lay, rng)
    F0 = member_at(lay, p0)
    return Line(F0, member_at(lay, p0 + v).plus(F0.scaled(-1.0)))


def member_segment(lay: Layout, p0: np.ndarray, p1: np.ndarray) -> Homotopy:
    """`segment` on the free bodies' slice."""
    return Slice(lay).homotopy(segment(lay, p0, p1))


def exact_q_equal(model: ChainModel, p: np.ndarray) -> float:
    """max |Q(p) - Q(model)|: how well the family's point reproduces the chain (rounding only)."""
    Q = np.array([[float(v) for v in row] for row in q_matrix(model)])
    return float(np.abs(Layout(model.n).q(p) - Q).max())


def random_between(p0: np.ndarray, p1: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A random complex member near the segment p0 -> p1: a detour for paths that the straight segment lost."""
    mid = 0.5 * (p0 + p1)
    scale = np.abs(p1 - p0) + 1e-3
    return mid + scale * (rng.normal(size=len(p0)) + 1j * rng.normal(size=len(p0))) * 0.5


def gauge_segment(lay: Layout, p0: np.ndarray, p1: np.ndarray) -> Homotopy:
    """`segment` in all 6N unknowns with each free body's torque about e_k (identically zero) replaced by its slice
    x_v = 0 (`Slice.dropped`): chain_system(model, gauge=True)'s form, where `member_segment` eliminates x_v."""
    parts = []
    for d, P in enumerate(segment(lay, p0, p1).parts):
        c, L, H = P.c.copy(), P.L.copy(), P.H.copy()
        for row, column in Slice(lay).dropped:
            c[row], L[row], H[row] = 0, 0, 0
            if d == 0:
                L[row, column] = 1
        parts.append(Quadratic(c, L, H))
    return Homotopy(tuple(parts))


def turn_rotation(u: tuple[Fraction, Fraction, Fraction], k: int) -> np.ndarray:
    """O turning a body's axis u onto e_k: rows u / |u| (row k), w1 / |w1| (row s = SLICE_COLUMN[k]) and w2 / |w2|
    (the third, its sign making det O = 1), with w1, w2 the body's slice normals (mechanics.chain.model.slice_normals):
    the family's slice y''_s = 0 is the chain's y . w1 = 0, and its two torques kept are tau . w1 and tau . w2 up to
    scale."""
    w1, w2 = slice_normals(u)
    s = SLICE_COLUMN[k]
    t = 3 - k - s
    O = np.zeros((3, 3))
    for row, v in ((k, u), (s, w1), (t, w2)):
        f = np.array([float(c) for c in v])
        O[row] = f / np.linalg.norm(f)
    if np.linalg.det(O) < 0:
        O[t] = -O[t]
    return O


@dataclass(frozen=True)
class Turn:
    """The bodies of the chain symmetric about their tilted axes u with their hinge points on them
    (mechanics.chain.model.tilted_axis), each turned onto a frame axis e_k of the family Layout(n, free) by the
    rotation O of `turn_rotation`: y'' = O y and z'' = O z for that body's rows, so that Q'' = T Q T^T (T = O on its
    block) is a member of that family; the bodies free about frame axes (`frame`) keep their frames.

    O is irrational (|u| need not be rational), so it lives only in the paths, in doubles: the chain's own gauge
    system over Q (chain_system with gauge=True) is the one every end is certified on."""

    n: int
    tilted: tuple[tuple[int, tuple[Fraction, Fraction, Fraction], int], ...]
    """(body, its axis u, the frame axis k it is turned onto), one per tilted body."""
    frame: tuple[int | None, ...] = ()
    """Per body, the frame axis it is free about (mechanics.chain.model.free_axes); (): none is."""

    @property
    def free(self) -> tuple[int | None, ...]:
        out = list(self.frame or (None,) * self.n)
        for j, _, k in self.tilted:
            out[j] = k
        return tuple(out)

    @property
    def layout(self) -> Layout:
        return Layout(self.n, self.free)

    def reversed(self) -> Turn:
        """The same turns of the chain read from its other end (mechanics.chain.family.reversed_chain)."""
        last = self.n - 1
        return Turn(self.n, tuple((last - j, u, k) for j, u, k in self.tilted), tuple(reversed(self.frame)))

    @cached_property
    def rotations(self) -> dict[int, np.ndarray]:
        """O (`turn_rotation`) of each tilted body."""
        return {j: turn_rotation(u, k) for j, u, k in self.tilted}

    @cached_property
    def T(self) -> np.ndarray:  # noqa: N802 - the change of unknowns' name in the docstring
        """The change of unknowns x'' = T x: O on each tilted body's rows 2 and 3, the identity elsewhere (6N x 6N)."""
        T = np.eye(6 * self.n)
        for j, O in self.rotations.items():
            for r in (6 * j, 6 * j + 3):
                T[r : r + 3, r : r + 3] = O
        return T

    def parameters(self, model: ChainModel) -> np.ndarray:
        """The turned chain's point p1'' of the family: Q'' = T Q T^T, each tilted body's hinge points O V."""
        Tq = np.eye(3 * self.n)
        Vs = hinge_columns(model)
        for j, O in self.rotations.items():
            Tq[3 * j : 3 * j + 3, 3 * j : 3 * j + 3] = O
            Vs[j] = O @ Vs[j]
        Q = np.array([[float(v) for v in row] for row in q_matrix(model)])
        return _parameters(self.layout, Tq @ Q @ Tq.T, Vs, exact=False)

    def homotopy(self, h: Homotopy) -> Homotopy:
        """h(T x): a homotopy in the turned unknowns x'' as one in the chain's own (entries below 1e-15 of the
        largest are rounding of exact zeros, and dropped: the sign symmetries are checked term by term)."""
        T = self.T
        parts = []
        for P in h.parts:
            L, H = P.L @ T, np.einsum("ja,ejk,kb->eab", T, P.H, T)
            tiny = 1e-15 * max(np.abs(L).max(initial=0), np.abs(H).max(initial=0), np.abs(P.c).max(initial=0))
            L[np.abs(L) < tiny], H[np.abs(H) < tiny] = 0, 0
            parts.append(Quadratic(P.c.copy(), L, H))
        return Homotopy(tuple(parts))

    def segment(self, p0: np.ndarray, p1: np.ndarray) -> Homotopy:
        """The family's gauge homotopy from p0 to p1 (`gauge_segment`) in the chain's own unknowns."""
        return self.homotopy(gauge_segment(self.layout, p0, p1))

    def starts(self, x0: np.ndarray) -> np.ndarray:
        """The kept start solutions (on the family's slice, its unknown x_v eliminated) in the chain's unknowns:
        x_v = 0 put back, then x = T^T x''."""
        cut = Slice(self.layout)
        full = np.zeros((len(x0), 6 * self.n), complex)
        full[:, cut.columns] = x0
        return full @ self.T

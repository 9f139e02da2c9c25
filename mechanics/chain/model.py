"""Any chain of hinged bodies (SPEC.md, "Model: any chain of hinged bodies"): description -> 2V -> torque system.

Bodies 1..N in chain order; body i has mass m_i, inertia tensor J_i (body axes, about its centre of mass) and hinge
points prev_i, next_i (from its centre of mass, body axes). R_i is its direction-cosine matrix (rows X, Y, Z orbital;
columns x, y, z body), y_i, z_i its rows 2 and 3. Centres: p_1 = 0, p_(i+1) = p_i + R_i next_i - R_(i+1) prev_(i+1);
r_i = p_i - (sum m_j p_j) / (sum m_j). With the orbital rate 1, up to a constant,

    2V = sum_i [3 z_i J_i z_i^T - y_i J_i y_i^T] + sum_i m_i (r_iY^2 - 3 r_iZ^2).

Every centre is linear in the columns of the matrices, r_i = sum_j R_j c_ij with constant body-j vectors c_ij, so

    2V = Y^T Q Y - 3 Z^T Q Z,    Q_jk = sum_i m_i c_ij c_ik^T - delta_jk J_j     (3N x 3N, symmetric)

with Y = (y_1, ..., y_N), Z = (z_1, ..., z_N). Q is evaluated in Fractions by the formula sympy derives
(`q_matrix`, `q_expression`), the torque equations derived once per structure (N, planar) in the symbols of Q and
kept on disk (`torque_template`, mechanics.core.derivation.generated); a request only evaluates them at its exact rationals.

Torque of body i about its axis e_k (R_i -> R_i exp(theta e_k^), so y_i -> y_i + theta y_i x e_k):

    dV/dtheta_ik = e_k . (u_i x y_i - 3 w_i x z_i),   u_i = sum_j Q_ij y_j,  w_i = sum_j Q_ij z_j,

and |y_i| = |z_i| = 1, y_i . z_i = 0: 6N quadrics in 6N unknowns. Planar chains (cylindrical hinges normal to the
orbital plane): y_i = e_Y, R_i the pitch matrix [[c, 0, s], [0, 1, 0], [-s, 0, c]] of seed 001 (1.1) with
beta = gamma = 0, z_i = (-s_i, 0, c_i); one torque (about y) per body and s_i^2 + c_i^2 = 1: 2N equations.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cache, lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np
from flint import fmpq, fmpq_mat, fmpq_poly

from groebner import CertifiedPoint, Component, Polynomial, Solutions, System, solve
from groebner.certify import Completeness
from mechanics.chain.symmetry import SignSymmetries, sign_symmetries
from mechanics.core.geometry.alignment import Alignment, classify
from mechanics.core.geometry.orientation import complete_rotation, cross_radius, pitch_matrix
from mechanics.core.numbers.intervals import to_fmpq

if TYPE_CHECKING:
    import sympy as sp

Vector = tuple[Fraction, Fraction, Fraction]
Tensor = tuple[Vector, Vector, Vector]

LETTERS = "abcdef"
"""Direction cosines a_mn of body 1, b_mn of body 2, ... (seed 001 naming, extended to six bodies)."""

MAX_BODIES = 6

ONE = Fraction(1)


@dataclass(frozen=True)
class ChainBody:
    """One body: mass, inertia tensor about its centre of mass (body axes), hinge points prev, next (body axes)."""

    mass: Fraction
    inertia: Tensor
    prev: Vector | None = None
    next: Vector | None = None


@dataclass(frozen=True)
class ChainModel:
    """Bodies in chain order; `planar` keeps every body's y axis on the orbit normal (seed 000's planar problem)."""

    bodies: tuple[ChainBody, ...]
    planar: bool = False

    @property
    def n(self) -> int:
        return len(self.bodies)

    @property
    def structure(self) -> tuple[int, bool]:
        """What the symbolic derivation depends on: the number of bodies and planarity."""
        return (self.n, self.planar)


def principal(A, B, C) -> Tensor:
    """diag(A, B, C): principal moments about x, y, z."""
    z = Fraction(0)
    return ((Fraction(A), z, z), (z, Fraction(B), z), (z, z, Fraction(C)))


def check_model(model: ChainModel) -> None:
    """Refuse descriptions that are not a chain: 1..6 bodies, positive masses, symmetric tensors, hinges paired."""
    if not 1 <= model.n <= MAX_BODIES:
        raise ValueError(f"a chain has 1 to {MAX_BODIES} bodies, got {model.n}")
    for i, b in enumerate(model.bodies, 1):
        if b.mass <= 0:
            raise ValueError(f"body {i}: mass must be positive")
        J = b.inertia
        if any(J[a][c] != J[c][a] for a in range(3) for c in range(3)):
            raise ValueError(f"body {i}: the inertia tensor must be symmetric")
        if (i == 1) != (b.prev is None):
            raise ValueError(
                f"body {i}: " + ("the first body has no prev" if i == 1 else "prev hinge point missing")
            )
        if (i == model.n) != (b.next is None):
            raise ValueError(
                f"body {i}: " + ("the last body has no next" if i == model.n else "next hinge point missing")
            )


# ---------------------------------------------------------------------------------------------------------------
# Symbolic derivation, once per structure


def description_symbols(n: int) -> dict[str, list]:
    """Symbols of a description of n bodies: masses, tensor entries (row-major, symmetric), hinge components."""
    import sympy as sp

    m = [sp.Symbol(f"m{i + 1}", positive=True) for i in range(n)]
    J = []
    for i in range(n):
        e = {
            (a, c): sp.Symbol(f"J{i + 1}_{min(a, c) + 1}{max(a, c) + 1}") for a in range(3) for c in range(3)
        }
        J.append(sp.Matrix(3, 3, lambda a, c, e=e: e[(a, c)]))
    prev = [None] + [sp.Matrix(sp.symbols(f"prev{i + 1}_1:4")) for i in range(1, n)]
    nxt = [sp.Matrix(sp.symbols(f"next{i + 1}_1:4")) for i in range(n - 1)] + [None]
    return {"m": m, "J": J, "prev": prev, "next": nxt}


def parameter_list(syms: dict[str, list]) -> list[sp.Symbol]:
    """The free symbols of a description in the order `description_values` gives their values."""
    out = list(syms["m"])
    for J in syms["J"]:
        out += [J[a, c] for a in range(3) for c in range(a, 3)]
    for v in syms["prev"][1:] + syms["next"][:-1]:
        out += list(v)
    return out


def description_values(model: ChainModel) -> list[Fraction]:
    """The values of `parameter_list` for a concrete chain."""
    out = [b.mass for b in model.bodies]
    for b in model.bodies:
        out += [b.inertia[a][c] for a in range(3) for c in range(a, 3)]
    for v in [b.prev for b in model.bodies[1:]] + [b.next for b in model.bodies[:-1]]:
        assert v is not None  # check_model: every hinge between two bodies is given
        out += list(v)
    return out


def centre_vectors(n: int, m: Sequence, prev: Sequence, nxt: Sequence) -> list[list]:
    """c_ij with r_i = sum_j R_j c_ij: p_i = sum_(j<i) R_j next_j - sum_(2<=j<=i) R_j prev_j, minus the mean."""
    import sympy as sp

    zero = sp.zeros(3, 1)
    d = [
        [(nxt[j] if j < i else zero) - (prev[j] if 0 < j <= i else zero) for j in range(n)] for i in range(n)
    ]
    total = sum(m)
    return [
        [d[i][j] - sum((m[k] * d[k][j] for k in range(n)), zero) / total for j in range(n)] for i in range(n)
    ]


def q_expression(n: int, syms: dict[str, list]) -> sp.Matrix:
    """Q = (sum_i m_i c_ij c_ik^T - delta_jk J_j)_jk as a 3n x 3n sympy matrix in the description's symbols."""
    import sympy as sp

    m = syms["m"]
    c = centre_vectors(n, m, syms["prev"], syms["next"])
    Q = sp.zeros(3 * n, 3 * n)
    for j in range(n):
        for k in range(n):
            W = sum((m[i] * c[i][j] * c[i][k].T for i in range(n)), sp.zeros(3, 3))
            if j == k:
                W = W - syms["J"][j]
            Q[3 * j : 3 * j + 3, 3 * k : 3 * k + 3] = W
    return Q


def spec_potential(n: int, syms: dict[str, list], Rs: Sequence[sp.Matrix]) -> sp.Expr:
    """2V exactly as SPEC.md writes it (centres by the recursion, r_i relative to the centre of mass)."""
    import sympy as sp

    m, J = syms["m"], syms["J"]
    p = [sp.zeros(3, 1)]
    for i in range(n - 1):
        p.append(p[-1] + Rs[i] * syms["next"][i] - Rs[i + 1] * syms["prev"][i + 1])
    mean = sum((m[i] * p[i] for i in range(n)), sp.zeros(3, 1)) / sum(m)
    V = sp.Integer(0)
    for i in range(n):
        y, z = Rs[i][1, :], Rs[i][2, :]
        r = p[i] - mean
        V += 3 * (z * J[i] * z.T)[0] - (y * J[i] * y.T)[0] + m[i] * (r[1] ** 2 - 3 * r[2] ** 2)
    return V


def q_matrix(model: ChainModel) -> list[list[Fraction]]:
    """The exact 3N x 3N matrix Q of the chain (2V = Y^T Q Y - 3 Z^T Q Z): `q_expression`'s formula in Fractions.

    c_ij = d_ij - sum_k mu_k d_kj with d_ij = [j < i] next_j - [0 < j <= i] prev_j and mu_k = m_k / sum m, and
    Q_jk = sum_i m_i c_ij c_ik^T - delta_jk J_j (the tests check it against the sympy derivation).
    """
    n = model.n
    m = [b.mass for b in model.bodies]
    total = sum(m, Fraction(0))
    zero = (Fraction(0),) * 3

    def d(i: int, j: int) -> tuple[Fraction, ...]:
        nxt, prev = model.bodies[j].next, model.bodies[j].prev
        a = nxt if j < i and nxt is not None else zero
        b = prev if 0 < j <= i and prev is not None else zero
        return tuple(x - y for x, y in zip(a, b))

    mean = [
        tuple(sum((m[k] * d(k, j)[r] for k in range(n)), Fraction(0)) / total for r in range(3))
        for j in range(n)
    ]
    c = [[tuple(x - y for x, y in zip(d(i, j), mean[j])) for j in range(n)] for i in range(n)]
    N = 3 * n
    Q = [[Fraction(0)] * N for _ in range(N)]
    for j in range(n):
        for k in range(j, n):
            for a in range(3):
                for b in range(3):
                    v = sum((m[i] * c[i][j][a] * c[i][k][b] for i in range(n)), Fraction(0))
                    if j == k:
                        v -= model.bodies[j].inertia[a][b]
                    Q[3 * j + a][3 * k + b] = Q[3 * k + b][3 * j + a] = v
    return Q


def variables(n: int, planar: bool) -> tuple[str, ...]:
    """Unknowns: rows 2 and 3 of each body (a21..a33, b21..), or sine and cosine of each pitch (s1, c1, ...)."""
    if planar:
        return tuple(v for i in range(n) for v in (f"s{i + 1}", f"c{i + 1}"))
    return tuple(f"{LETTERS[i]}{r}{c}" for i in range(n) for r in (2, 3) for c in (1, 2, 3))


def q_symbols(n: int) -> sp.Matrix:
    """A symmetric matrix of symbols q_a_b (a <= b), the structure-level stand-in for Q."""
    import sympy as sp

    N = 3 * n
    s = {(a, b): sp.Symbol(f"q{min(a, b)}_{max(a, b)}") for a in range(N) for b in range(N)}
    return sp.Matrix(N, N, lambda a, b: s[(a, b)])


def rows_of(n: int, planar: bool) -> tuple[list[sp.Matrix], list[sp.Matrix], list[sp.Symbol]]:
    """Symbolic rows y_i, z_i (column vectors) of each body and the unknowns they use."""
    import sympy as sp

    xs = sp.symbols(variables(n, planar))
    ys, zs = [], []
    for i in range(n):
        if planar:
            s, c = xs[2 * i], xs[2 * i + 1]
            ys.append(sp.Matrix([0, 1, 0]))
            zs.append(sp.Matrix([-s, 0, c]))
        else:
            ys.append(sp.Matrix(xs[6 * i : 6 * i + 3]))
            zs.append(sp.Matrix(xs[6 * i + 3 : 6 * i + 6]))
    return ys, zs, list(xs)


def torque_expressions(Q: sp.Matrix, ys: list, zs: list, axes: Sequence[int]) -> list[sp.Expr]:
    """e_k . (u_i x y_i - 3 w_i x z_i) for each body i and each axis k in `axes` (SPEC.md torque equations)."""
    import sympy as sp

    n = len(ys)
    out = []
    for i in range(n):
        u = sum((Q[3 * i : 3 * i + 3, 3 * j : 3 * j + 3] * ys[j] for j in range(n)), sp.zeros(3, 1))
        w = sum((Q[3 * i : 3 * i + 3, 3 * j : 3 * j + 3] * zs[j] for j in range(n)), sp.zeros(3, 1))
        tau = u.cross(ys[i]) - 3 * w.cross(zs[i])
        out += [sp.expand(tau[k]) for k in axes]
    return out


Template = tuple[tuple[tuple[tuple[int, ...], tuple[tuple[tuple[int, int], int], ...]], ...], ...]
"""Per equation: (monomial, linear form in the entries of Q as ((flat index a <= b), integer coefficient)...)."""


@cache
def torque_template(n: int, planar: bool) -> Template:
    """The torque equations of the structure as integer linear forms in Q (`derive_torque_template`), kept on disk
    by mechanics.core.derivation.generated so that no request derives them."""
    from mechanics.core.derivation.generated import cached_data

    data = cached_data(
        f"chain_torques_{n}_{'planar' if planar else 'spatial'}",
        (__file__,),
        lambda: derive_torque_template(n, planar),
    )
    return tuple(
        tuple((tuple(mono), tuple((tuple(ab), k) for ab, k in lin)) for mono, lin in eq) for eq in data
    )


def derive_torque_template(n: int, planar: bool) -> Template:
    """The torque equations of the structure, derived by sympy with symbolic Q, as integer linear forms in Q."""
    import sympy as sp

    Q = q_symbols(n)
    ys, zs, xs = rows_of(n, planar)
    N = 3 * n
    index = {Q[a, b]: (a, b) for a in range(N) for b in range(a, N)}
    eqs = []
    for e in torque_expressions(Q, ys, zs, (1,) if planar else (0, 1, 2)):
        terms = []
        for mono, coeff in sp.Poly(e, *xs).terms():
            lin = tuple(sorted((index[q], int(k)) for q, k in coeff.as_coefficients_dict().items()))
            terms.append((tuple(mono), tuple(lin)))
        eqs.append(tuple(terms))
    return tuple(eqs)


def _unit(n: int, planar: bool) -> list[list[Polynomial]]:
    """|y_i| = |z_i| = 1, y_i . z_i = 0 per body (or s_i^2 + c_i^2 = 1), in the order of seed 001's (2.2)."""
    nv = len(variables(n, planar))

    def mono(*idx: int) -> tuple[int, ...]:
        e = [0] * nv
        for k in idx:
            e[k] += 1
        return tuple(e)

    out: list[list[Polynomial]] = []
    for i in range(n):
        if planar:
            out.append(
                [
                    Polynomial.from_terms(
                        {mono(2 * i, 2 * i): ONE, mono(2 * i + 1, 2 * i + 1): ONE, mono(): -ONE}
                    )
                ]
            )
            continue
        y, z = range(6 * i, 6 * i + 3), range(6 * i + 3, 6 * i + 6)
        out.append(
            [
                Polynomial.from_terms({**{mono(k, k): ONE for k in y}, mono(): -ONE}),
                Polynomial.from_terms({**{mono(k, k): ONE for k in z}, mono(): -ONE}),
                Polynomial.from_terms({mono(a, b): ONE for a, b in zip(y, z)}),
            ]
        )
    return out


@lru_cache(maxsize=64)
def torque_polynomials(model: ChainModel) -> tuple[Polynomial, ...]:
    """The torque equations of the chain with its exact Q (one per body and axis); kept for the last models, as
    the engine's routing, the cost, the gauge slice and the verdicts' spins all read them."""
    Q = q_matrix(model)
    out = []
    for eq in torque_template(model.n, model.planar):
        terms: dict[tuple[int, ...], Fraction] = {}
        for mono, lin in eq:
            c = sum((k * Q[a][b] for (a, b), k in lin), Fraction(0))
            if c:
                terms[mono] = terms.get(mono, Fraction(0)) + c
        out.append(Polynomial.from_terms(terms))
    return tuple(out)


def at_centre(v: Vector | None) -> bool:
    """A hinge point at its body's centre of mass, (0, 0, 0): it lies on every axis of the body (seed 001's a_i = 0,
    mechanics.chain.seed; a sphere hinged there turns about every axis, mechanics.chain.sphere)."""
    return v is not None and all(c == 0 for c in v)


def symmetry_axis(body: ChainBody) -> int | None:
    """k when the body is symmetric about its axis e_k with its hinge points on it: J e_k = lambda e_k, J a multiple
    of the identity on the plane normal to e_k, prev and next along e_k. V is then unchanged by R -> R exp(theta e_k^)
    (the torque about e_k vanishes identically): the body turns freely. None when no axis, or more than one, is such."""
    J = body.inertia
    found = []
    for k in range(3):
        a, b = (i for i in range(3) if i != k)
        symmetric = J[k][a] == J[k][b] == J[a][b] == 0 and J[a][a] == J[b][b]
        on_axis = all(v[a] == v[b] == 0 for v in (body.prev, body.next) if v is not None)
        if symmetric and on_axis:
            found.append(k)
    return found[0] if len(found) == 1 else None


def dot(a: Sequence[Fraction], b: Sequence[Fraction]) -> Fraction:
    return sum((x * y for x, y in zip(a, b)), Fraction(0))


def cross(a: Sequence[Fraction], b: Sequence[Fraction]) -> Vector:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _primitive(v: Sequence[Fraction]) -> Vector:
    """The integer multiple of v with coprime entries and its first nonzero entry positive."""
    from math import gcd, lcm

    den = lcm(*(Fraction(c).denominator for c in v))
    ints = [int(Fraction(c) * den) for c in v]
    g = gcd(*ints)
    sign = 1 if next(c for c in ints if c) > 0 else -1
    return tuple(Fraction(sign * c // g) for c in ints)  # type: ignore[return-value]


def tilted_axis(body: ChainBody) -> Vector | None:
    """u (integers, coprime) when the body is symmetric about the line along u with its hinge points on it, u along
    none of the body's frame axes (those are `symmetry_axis`'s): every hinge point a multiple of u and
    J = mu I + (lambda - mu) u u^T / |u|^2. The body then turns freely about u, its torque u . tau vanishing
    identically: a sphere hinged off its axes, or a boom described in a frame that is not its own (products of
    inertia, hinged on its tilted axis). A body with no hinge point off its centre (one alone, or hinged at its centre:
    mechanics.chain.centred) takes u from its tensor (`tensor_axis`). None otherwise."""
    hinges = [v for v in (body.prev, body.next) if v is not None and any(v)]
    if hinges and any(any(cross(hinges[0], v)) for v in hinges[1:]):
        return None
    axis = tensor_axis(body.inertia) if not hinges else hinges[0]
    if axis is None:
        return None
    u = _primitive(axis)
    if sum(1 for c in u if c) < 2:
        return None
    J = body.inertia
    lam, mu = axis_moments(J, u)
    uu = dot(u, u)
    symmetric = all(
        J[a][c] == (mu if a == c else 0) + (lam - mu) * u[a] * u[c] / uu for a in range(3) for c in range(3)
    )
    return u if symmetric else None


def axis_moments(J: Tensor, u: Vector) -> tuple[Fraction, Fraction]:
    """(lambda, mu): J's moment about u and about w1 normal to it (`slice_normals`); J = mu I + (lambda - mu) u u^T /
    |u|^2 when J is symmetric about u."""
    w, _ = slice_normals(u)
    return (
        dot(u, [dot(row, u) for row in J]) / dot(u, u),
        dot(w, [dot(row, w) for row in J]) / dot(w, w),
    )


def tensor_axis(J: Tensor) -> Vector | None:
    """The axis of a tensor with exactly two equal eigenvalues mu (a rational vector: J - mu I has rank one, and mu,
    a double root of the characteristic polynomial p, is the root of gcd(p, p') over Q); None otherwise."""
    tr = J[0][0] + J[1][1] + J[2][2]
    minors = sum(J[a][a] * J[b][b] - J[a][b] * J[b][a] for a, b in ((0, 1), (0, 2), (1, 2)))
    det = fmpq_mat([[to_fmpq(x) for x in row] for row in J]).det()
    p = fmpq_poly([-det, to_fmpq(minors), -to_fmpq(tr), 1])
    g = p.gcd(p.derivative())
    if g.degree() != 1:
        return None
    root = fmpq(-g[0] / g[1])
    mu = Fraction(int(root.p), int(root.q))
    rows: list[Vector] = [
        (J[a][0] - (mu if a == 0 else 0), J[a][1] - (mu if a == 1 else 0), J[a][2] - (mu if a == 2 else 0))
        for a in range(3)
    ]
    return next((r for r in rows if any(r)), None)


def slice_normals(u: Vector) -> tuple[Vector, Vector]:
    """w1 = e_m x u (m the axis of u's smallest entry in size, the first of equals) and w2 = u x w1: with u, an
    orthogonal basis of rational vectors. The gauge slice of a body free about u is y . w1 = 0, and its torques
    kept are tau . w1 and tau . w2 (`chain_system`)."""
    m = min(range(3), key=lambda a: (abs(u[a]), a))
    e = tuple(Fraction(int(a == m)) for a in range(3))
    w1 = cross(e, u)
    return w1, cross(u, w1)


@lru_cache(maxsize=64)
def tilted_axes(model: ChainModel) -> tuple[Vector | None, ...]:
    """Each body's `tilted_axis` in a spatial chain (planar chains: none)."""
    if model.planar:
        return (None,) * model.n
    return tuple(tilted_axis(b) for b in model.bodies)


def free_axes(model: ChainModel) -> tuple[int | None, ...]:
    """Each body's free axis: k when its torque about e_k, and about no other axis, vanishes identically.

    The torque is dV/dtheta along R_i -> R_i exp(theta e_k^) at every point, so V is then unchanged by that turn: the
    body turns freely. `symmetry_axis` is the usual reason (equal moments, hinge points on the axis); the chain's
    own moments can also make it so (planar: body 1's A equal to its C plus the hinge's M a^2, with body 2 free).
    Planar chains have one torque per body, about y (the pitch): k = 1 or None.
    """
    torques = torque_polynomials(model)
    if model.planar:
        return tuple(1 if f.is_zero else None for f in torques)
    out = []
    for i in range(model.n):
        zero = [k for k in range(3) if torques[3 * i + k].is_zero]
        out.append(zero[0] if len(zero) == 1 else None)
    return tuple(out)


def free_turn_dimensions(model: ChainModel) -> tuple[int, ...]:
    """Per body of a spatial chain, the dimension of the axes u (in its frame) it turns freely about: the u with
    u_x tau_x + u_y tau_y + u_z tau_z identically zero, tau_k its torque polynomials (`free_axes` takes only the
    frame's own axes, alone). A sphere hinged off its centre turns freely about the line through the hinge: 1, and
    about a frame axis only when the hinge lies on one."""
    torques = torque_polynomials(model)
    out = []
    for i in range(model.n):
        rows = [dict(torques[3 * i + k].terms) for k in range(3)]
        monomials = sorted(set().union(*rows))
        if not monomials:
            out.append(3)
            continue
        matrix = fmpq_mat([[to_fmpq(row.get(m, 0)) for m in monomials] for row in rows])
        out.append(3 - matrix.rank())
    return tuple(out)


def turns_off_its_axes(model: ChainModel) -> tuple[int, ...]:
    """The bodies of a spatial chain that turn freely otherwise than about one axis of their frame (`free_axes`) or
    about their tilted axis of symmetry (`tilted_axis`): about more than one axis, or because the chain's moments
    make a torque vanish about a line that is neither. Their families are not described (no gauge slice fits them)."""
    if model.planar:
        return ()
    axes, tilted = free_axes(model), tilted_axes(model)
    dimensions = free_turn_dimensions(model)
    return tuple(
        i for i, d in enumerate(dimensions) if d > 1 or (d == 1 and axes[i] is None and tilted[i] is None)
    )


SLICE_COLUMN = {0: 2, 1: 0, 2: 1}
"""Body axis k free: the gauge slice sets R[Y][SLICE_COLUMN[k]] = 0 (k = x: x23 = 0, as for seed 001's B = C)."""


def slice_variable(model: ChainModel, i: int, k: int) -> int:
    """Index of the unknown the gauge slice of body i (free about e_k) sets to zero: s_i (planar) or row 2's entry."""
    return 2 * i if model.planar else 6 * i + SLICE_COLUMN[k]


def _combination(polys: Sequence[Polynomial], w: Vector) -> Polynomial:
    terms: dict = {}
    for f, c in zip(polys, w):
        for m, v in f.terms:
            terms[m] = terms.get(m, Fraction(0)) + c * v
    return Polynomial.from_terms(terms)


def _tilted_gauge(torques: Sequence[Polynomial], u: Vector, row2: int, nv: int) -> list[Polynomial]:
    """A body free about its tilted axis u (`tilted_axis`): its three torques replaced by tau . w1, tau . w2 and the
    slice y . w1 = 0 (`slice_normals`; y its row 2, unknowns row2 .. row2 + 2). tau . u vanishes identically, so
    tau = 0 exactly when the two kept vanish; the turn about u moves y on a circle about u, which meets the plane
    y . w1 = 0 twice (a turn by pi apart), or lies in it when y is along u."""
    if not _combination(torques, u).is_zero:
        raise ArithmeticError("the torque about the body's tilted axis is not identically zero")
    w1, w2 = slice_normals(u)
    slice_terms = {tuple(int(j == row2 + a) for j in range(nv)): w1[a] for a in range(3)}
    return [_combination(torques, w1), _combination(torques, w2), Polynomial.from_terms(slice_terms)]


def chain_system(model: ChainModel, gauge: bool = False) -> System:
    """The 6N (spatial) or 2N (planar) equations: per body its torques, then its orthonormality (seed 001 order).

    With gauge=True, each body that turns freely about e_k (`free_axes`) has its torque about e_k, identically zero,
    replaced by the slice x = 0 of `slice_variable`: the turn moves R_i's row 2 in the plane normal to e_k, so every
    circle of equilibria meets the slice (twice, a turn by pi apart), or lies in it when row 2 is along e_k. A body
    free about its tilted axis u (`tilted_axis`) has its torques replaced by two combinations and the slice
    y . w1 = 0 (`_tilted_gauge`).
    """
    check_model(model)
    torques = list(torque_polynomials(model))  # the gauge replaces some: a copy of the kept tuple
    per = 1 if model.planar else 3
    nv = len(variables(model.n, model.planar))
    if gauge:
        for i, k in enumerate(free_axes(model)):
            if k is None:
                continue
            t = per * i + (0 if model.planar else k)
            if not torques[t].is_zero:
                raise ArithmeticError(f"body {i + 1}: the torque about its free axis is not identically zero")
            e = [0] * nv
            e[slice_variable(model, i, k)] = 1
            torques[t] = Polynomial.from_terms({tuple(e): ONE})
        for i, u in enumerate(tilted_axes(model)):
            if u is not None:
                torques[3 * i : 3 * i + 3] = _tilted_gauge(torques[3 * i : 3 * i + 3], u, 6 * i, nv)
    unit = _unit(model.n, model.planar)
    eqs: list[Polynomial] = []
    for i in range(model.n):
        eqs += torques[per * i : per * (i + 1)] + unit[i]
    return System(variables(model.n, model.planar), tuple(f for f in eqs if not f.is_zero))


# ---------------------------------------------------------------------------------------------------------------
# Solutions


@dataclass(frozen=True)
class ChainEquilibrium:
    """One certified equilibrium: every body's direction-cosine matrix and the radius of each entry."""

    matrices: tuple[np.ndarray, ...]
    radii: tuple[np.ndarray, ...]
    alignment: Alignment
    point: CertifiedPoint = field(repr=False)

    @property
    def orbit(self) -> int:
        return self.point.orbit


@dataclass(frozen=True)
class ChainEquilibria:
    """All real isolated equilibria, the complex count, the proof flag, families, the symmetries used."""

    model: ChainModel
    system: System
    equilibria: tuple[ChainEquilibrium, ...]
    complete: bool
    complex_count: int
    degree: int | None
    families: tuple[Component, ...]
    symmetries: SignSymmetries
    notes: tuple[str, ...]
    isolated_complete: bool | None = None
    """Every real isolated equilibrium is listed (proven), families or not; None: as `complete`."""
    family_members: tuple[ChainEquilibrium, ...] = ()
    """The certified member of each of the first families (the gauge slice's solutions, in their order)."""
    method: str = "basis"
    """The engine that solved it: 'strata' (two-body, exact), 'basis' (whole ideal), 'homotopy' (continuation)."""
    completeness: Completeness | None = None
    """The homotopy engine's record of how completeness was settled (None: by the degree of the ideal)."""
    judged: Callable[[], list] | None = field(default=None, repr=False, compare=False)
    """The verdicts of `equilibria` from the engine that solved it, when it has its own (the two-body engine's for
    seed 001's geometry: one satellite, one answer); None: mechanics.chain.stability judges them."""
    in_slice: int = 0
    """How many of the last family_members are members of families that lie in the gauge slice (`InSlice`): not
    among the slice's isolated solutions that complex_count counts."""
    judged_families: Callable[[], list] | None = field(default=None, repr=False, compare=False)
    """The FamilyJudgement of each family from the engine that solved it, when it has its own (the rigid body's for
    a chain of one body); None: mechanics.chain.families judges them."""
    member_orbits: tuple[int, ...] = ()
    """The orbit of each of `family_members` under the rotations by pi about the orbital axes, when the engine has
    proven which member each turn maps to (-1: its own); () none known. A turn of the whole satellite maps a family
    onto a family and keeps its verdict (chain_family_judgements judges one member per orbit)."""


def equilibrium_of(model: ChainModel, p: CertifiedPoint) -> ChainEquilibrium:
    """Rows 2, 3 (or sine, cosine) -> full matrices (row 1 = row 2 x row 3), their radii, the alignment."""
    v, r = np.array(p.values), np.array(p.radius)
    mats, rads, zeros = [], [], []
    for i in range(model.n):
        if model.planar:
            s, c = v[2 * i], v[2 * i + 1]
            rs, rc = r[2 * i], r[2 * i + 1]
            mats.append(np.array(pitch_matrix(s, c), dtype=float))
            rads.append(np.array([[rc, 0, rs], [0, 0, 0], [rs, 0, rc]]))
            z = {(1, 0), (1, 2), (2, 1)}
            z |= {(2, 0)} if 2 * i in p.zeros else set()
            z |= {(2, 2)} if 2 * i + 1 in p.zeros else set()
            zeros.append(z)
            continue
        row2, row3 = v[6 * i : 6 * i + 3], v[6 * i + 3 : 6 * i + 6]
        r2, r3 = r[6 * i : 6 * i + 3], r[6 * i + 3 : 6 * i + 6]
        mats.append(complete_rotation(row2, row3))
        rads.append(np.vstack([cross_radius(row2, row3, r2, r3), r2, r3]))
        zeros.append({(1 + (k - 6 * i) // 3, (k - 6 * i) % 3) for k in p.zeros if 6 * i <= k < 6 * i + 6})
    return ChainEquilibrium(tuple(mats), tuple(rads), classify(zeros), p)


ANSWER_RESIDUAL = 1e-9
"""A point an engine gives back without certifying it on the chain's own system (mapped from another system, or
built from another solution) satisfies every equation to this, relative to the equation's largest coefficient
(`verify`)."""


def verify(system: System, eqs: Sequence[ChainEquilibrium]) -> None:
    """Every point's midpoint, and rows 2, 3 of its matrices, satisfy `system` to ANSWER_RESIDUAL (relative to each
    equation's largest coefficient); ArithmeticError otherwise (a mapping or a built member gone wrong is never returned)."""
    if not eqs:
        return
    mids = np.array([e.point.values for e in eqs])
    rows = np.array([np.concatenate([np.asarray(R)[1:].ravel() for R in e.matrices]) for e in eqs])
    for X in (mids, rows):
        for k, f in enumerate(system.equations):
            scale = max(abs(float(c)) for _, c in f.terms)
            value = sum(float(c) * np.prod(X ** np.array(m), axis=1) for m, c in f.terms)
            worst = float(np.max(np.abs(value))) / scale
            if not worst <= ANSWER_RESIDUAL:
                raise ArithmeticError(
                    f"an equilibrium misses equation {k + 1} of the chain's system by {worst:.3g}"
                )


AXIS_NAMES = "xyz"


def _solve_free(model: ChainModel, progress) -> ChainEquilibria:
    """Bodies that turn freely about an axis: the gauge slice by the whole ideal over Q (`free_answer`)."""
    system = chain_system(model, gauge=True)
    sym = sign_symmetries(system)
    result = solve(system, symmetries=list(sym.generators), progress=progress, split_seconds=30.0)
    return free_answer(model, system, sym, result)


def vector_text(v: Sequence[Fraction]) -> str:
    return "(" + ", ".join(str(c) for c in v) + ")"


def free_turns(model: ChainModel, system: System) -> tuple[list[int], list[str], list[str], list[str]]:
    """The bodies that turn freely (`free_axes`, `tilted_axes`) with, for the answer's notes, each one's turn, why it
    is free, and its gauge slice in the unknowns of `system` (chain_system with gauge=True)."""
    bodies, names, why, slices = [], [], [], []
    for i, (k, u) in enumerate(zip(free_axes(model), tilted_axes(model))):
        if k is not None:
            bodies.append(i)
            names.append(f"body {i + 1} about its {AXIS_NAMES[k]} axis")
            why.append(
                f"body {i + 1} is symmetric about its {AXIS_NAMES[k]} axis with its hinge points on it"
                if symmetry_axis(model.bodies[i]) == k
                else f"body {i + 1}'s torque about its {AXIS_NAMES[k]} axis vanishes identically (the chain's "
                "moments about it are equal)"
            )
            slices.append(f"{system.variables[slice_variable(model, i, k)]} = 0")
        elif u is not None:
            w1, _ = slice_normals(u)
            bodies.append(i)
            names.append(f"body {i + 1} about its axis {vector_text(u)}")
            why.append(
                f"body {i + 1} is symmetric about the line along {vector_text(u)} with its hinge points on it"
            )
            row = system.variables[6 * i : 6 * i + 3]
            slices.append(" + ".join(f"{c}*{v}" for c, v in zip(w1, row) if c).replace("+ -", "- ") + " = 0")
    return bodies, names, why, slices


@dataclass(frozen=True)
class InSlice:
    """Families that lie in the gauge slice (a free body's row 2 along its free axis: mechanics.chain.axial), found
    exactly apart from an engine that finds isolated points only: their members (points of the gauge system, two
    per family: its row 3 and its negative), and whether every such family is among them."""

    members: tuple[CertifiedPoint, ...]
    proven: bool


def free_answer(
    model: ChainModel, system: System, sym: SignSymmetries, result: Solutions, in_slice: InSlice | None = None
) -> ChainEquilibria:
    """An engine's solutions of the gauge slice (chain_system with gauge=True) as the chain's answer: each real
    solution is a member of a family.

    Every equilibrium then lies on a torus of turns of the free bodies (none is isolated: the isolated ones are
    complete, and empty); each family is listed once per meeting with the slice (2^k times for k free bodies, the
    members differing by turns by pi), its member as every body's direction-cosine matrix. With `in_slice` (the
    homotopy engine's answers) the families that lie in the slice follow, each listed twice (its member and the turn
    by pi of it).
    """
    free, turned, why, slices = free_turns(model, system)
    names = " and ".join(turned)
    sliced = ", ".join(slices)
    families, members = [], []
    axial = in_slice.members if in_slice is not None else ()
    for p, along in [(p, False) for p in result.real] + [(p, True) for p in axial]:
        e = equilibrium_of(model, p)
        members.append(e)
        families.append(
            Component(
                dimension=len(free),
                equations=(
                    f"turns of {names} through the member given"
                    + (", its row 2 along that axis" if along else ""),
                ),
                zero_variables=() if along else tuple(system.variables[i] for i in p.zeros),
                real_sample=tuple(float(v) for R in e.matrices for v in np.asarray(R).ravel()),
            )
        )
    notes = [
        f"{'; '.join(why)}: {names} turns freely, so every equilibrium "
        f"lies on a {len(free)}-parameter family (none is isolated); each family is listed once per meeting with "
        f"the slice {sliced} ({2 ** len(free)} times, the members differing by turns by pi of the free bodies)",
        *result.notes,
        sym.describe(),
    ]
    if in_slice is not None:
        notes.append(
            f"{len(axial) // 2} families lie in the slice, the free body's row 2 along its axis (the turn moves only "
            f"its row 3), listed after the others, each twice: found exactly (mechanics.chain.axial), as continuation "
            "finds only isolated points"
            if in_slice.proven
            else "families that lie in the slice (the free body's row 2 along its axis) are not described here: "
            "some families may be missing"
        )
    if not result.complete:
        notes.append("the slice's solutions are not proven complete: some families may be missing")
    return ChainEquilibria(
        model=model,
        system=system,
        equilibria=(),
        complete=False,
        complex_count=result.complex_count,
        degree=result.degree,
        families=tuple(families) + result.components,
        family_members=tuple(members),
        symmetries=sym,
        notes=tuple(notes),
        isolated_complete=True,
        method="homotopy" if result.method == "homotopy" else "basis",
        completeness=result.completeness,
        in_slice=len(axial),
    )


def adopted_answer(
    model: ChainModel,
    system: System,
    result: Any,
    notes: tuple[str, ...],
    judged: Callable[[], list],
    judged_families: Callable[[], list],
) -> ChainEquilibria:
    """Another engine's answer to the chain's own system (same unknowns, equations checked equal by the caller) as
    the chain's: its certified points mapped one to one, its proof and families, its own verdicts when asked."""
    sym = sign_symmetries(system)
    return ChainEquilibria(
        model=model,
        system=system,
        equilibria=tuple(equilibrium_of(model, e.point) for e in result.equilibria),
        complete=result.complete,
        complex_count=result.complex_count,
        degree=result.degree,
        families=result.families,
        symmetries=sym,
        notes=(*result.notes, *notes, sym.describe()),
        isolated_complete=result.isolated_complete,
        family_members=tuple(equilibrium_of(model, e.point) for e in getattr(result, "family_members", ())),
        method=result.method,
        judged=judged,
        judged_families=judged_families,
    )


def turns_freely(model: ChainModel) -> bool:
    """Some body turns freely about one axis of its frame (`free_axes`) or about its tilted axis (`tilted_axes`):
    the chain's equilibria are families, solved on the gauge slice (chain_system with gauge=True)."""
    return any(k is not None for k in free_axes(model)) or any(u is not None for u in tilted_axes(model))


def solve_by_basis(model: ChainModel, progress: Callable[[float], None] | None = None) -> ChainEquilibria:
    """The whole-ideal route (groebner.solve): free bodies on their gauge slice, else the chain's system."""
    if turns_freely(model):
        return _solve_free(model, progress)
    system = chain_system(model)
    sym = sign_symmetries(system)
    result = solve(system, symmetries=list(sym.generators), progress=progress, split_seconds=30.0)
    return answer_of(model, system, sym, result)


PLANAR_NOTE = "planar chain: cylindrical hinges normal to the orbital plane, every y axis on the orbit normal"


def answer_of(model: ChainModel, system: System, sym: SignSymmetries, result: Solutions) -> ChainEquilibria:
    """An engine's Solutions of the chain's system as the chain's answer: its real points as equilibria, its
    components as families, its proof, notes and (homotopy) completeness record."""
    notes = list(result.notes) + [sym.describe()] + ([PLANAR_NOTE] if model.planar else [])
    return ChainEquilibria(
        model=model,
        system=system,
        equilibria=tuple(equilibrium_of(model, p) for p in result.real),
        complete=result.complete,
        complex_count=result.complex_count,
        degree=result.degree,
        families=result.components,
        symmetries=sym,
        notes=tuple(notes),
        isolated_complete=result.every_isolated_listed,
        method=result.method,
        completeness=result.completeness,
    )

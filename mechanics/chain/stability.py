"""Verdicts for a chain of hinged bodies: the Hessian of V (from Q) and the gyroscopic linearisation (from T).

Hessian (energy test). With R_i -> R_i exp(theta_i^), a row y of R_i moves as y -> y + y x theta + theta x (theta x y)/2,
so for 2V = Y^T Q Y - 3 Z^T Q Z (mechanics.chain.model) the tangent-space Hessian is

    H = H(Y) - 3 H(Z),   H(Y)_ij = [y_i]x^T Q_ij [y_j]x + delta_ij ((u_i y_i^T + y_i u_i^T)/2 - (u_i . y_i) I),

u_i = sum_j Q_ij y_j; it is evaluated in the number type of the input (exact rationals or arb balls), so
mechanics.core.verdicts.stability.judge counts its inertia rigorously.

Linearisation. In the orbital frame (rate 1 about Y) body i has absolute angular velocity Omega_i + R_i^T e_Y and its
centre r_i = sum_j R_j c_ij moves with r_i' = sum_j P_ij Omega_j, P_ij = -R_j [c_ij]x; the absolute velocity relative
to the system's centre of mass is r_i' + e_Y x r_i. So T = T2 + T1 + T0 with

    T2 = 1/2 Omega^T M Omega,  M = diag(J_j) + sum_i m_i P_i^T P_i;   T1 = b(R) . Omega,
    b_j = J_j R_j^T e_Y + sum_i m_i P_ij^T (e_Y x r_i);   T0 = 1/2 sum_i [y_i J_i y_i^T + m_i |e_Y x r_i|^2],

and V = Pi - T0 is the potential of mechanics.chain.model. With Omega = theta' - theta x theta'/2 + ..., the quadratic
Lagrangian is 1/2 theta'^T M theta' + theta'^T F theta - 1/2 theta^T H theta with F = B - [b0]x/2, B = db/dtheta, so
M theta'' + G theta' + H theta = 0 with G = F - F^T = B - B^T - [b0]x (the convention of mechanics.core.derivation.linearization).
Along R_l -> R_l exp(theta e_k^), dR_j^T = -delta_jl [e_k]x R_j^T and dr_i = P_il e_k, so B in closed form is

    B = P^T diag(m_i [e_Y]x) P + diag_j(J_j [y_j]x + sum_i m_i [c_ij]x [R_j^T w_i]x),   w_i = e_Y x r_i.

The verdicts take M, G exactly (fmpq_mat) or in ball arithmetic (arb_mat) at the equilibrium's boxes
(`chain_pencil_certified`); `chain_pencil` is the same route at float matrices, rounded at the end.
Planar equilibria are judged in space (SPEC.md): every body's three angles, spherical hinges, when the data are even
in the body y axes (no J_xy, J_yz, no hinge point off the x-z plane), so that the reflection Y -> -Y fixes every
planar configuration and its out-of-plane torques vanish; a body that then turns freely about an axis in space (equal
moments, hinge points on the axis) is Routh-reduced, or removed if its moment about it is zero (a rod). The in-plane
verdict (the N pitch coordinates, index 3i + 1, cylindrical hinges) is given beside it, labelled as such; it is the
only one when the data are not even in y (then a planar equilibrium need not be one in space).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np
from flint import arb, arb_mat, ctx, fmpq, fmpq_mat

from mechanics.chain.model import ChainEquilibria, ChainEquilibrium, ChainModel, free_axes, q_matrix
from mechanics.core.derivation.linearization import Pencil, coordinate_names
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.verdicts.families import reduced_verdict
from mechanics.core.verdicts.orbits import one_per_orbit
from mechanics.core.verdicts.scope import RIGID_BODY, Scope, in_plane, spherical
from mechanics.core.verdicts.stability import StabilityVerdict, in_plane_instability, judge

Mat = Any
"""A matrix in the verdict's number type: arb_mat (balls, FLINT's products in C: the same enclosures) or fmpq_mat."""


def _cross_matrix(v: Sequence) -> list[list]:
    """[v]x, with [v]x w = v x w."""
    z = v[0] * 0
    return [[z, -v[2], v[1]], [v[2], z, -v[0]], [-v[1], v[0], z]]


def _to_fmpq(x: Any) -> fmpq:
    """An int, Fraction or fmpq as fmpq."""
    if isinstance(x, fmpq):
        return x
    q = Fraction(x)
    return fmpq(q.numerator, q.denominator)


def _matrix(rows: Sequence[Sequence[Any]], balls: bool) -> Mat:
    """Entries (arb, Fraction, int or fmpq) as an arb_mat (balls) or an exact fmpq_mat."""
    if balls:
        return arb_mat([[x if isinstance(x, arb) else _to_fmpq(x) for x in row] for row in rows])
    return fmpq_mat([[_to_fmpq(x) for x in row] for row in rows])


def _lift(X: fmpq_mat, balls: bool) -> Mat:
    """An exact constant in the verdict's number type (balls: rounded outward at the working precision)."""
    return arb_mat(X) if balls else X


def _entries(A: Mat) -> list[list[Any]]:
    """The entries as lists: arb balls, or Fractions."""
    rows = [[A[i, j] for j in range(A.ncols())] for i in range(A.nrows())]
    if isinstance(A, arb_mat):
        return rows
    return [[Fraction(int(x.p), int(x.q)) for x in row] for row in rows]


def _assemble(blocks: Sequence[Sequence[Mat]], balls: bool) -> Mat:
    """The block matrix [[B_ij]]."""
    return _matrix(
        [[X[a, k] for X in row for k in range(X.ncols())] for row in blocks for a in range(row[0].nrows())],
        balls,
    )


def _diag(blocks: Sequence[Mat], balls: bool) -> Mat:
    """diag(B_1, ..., B_n) of 3 x 3 blocks."""
    zero = _lift(fmpq_mat(3, 3), balls)
    return _assemble(
        [[X if i == j else zero for j in range(len(blocks))] for i, X in enumerate(blocks)], balls
    )


def _cross(v: Mat, balls: bool) -> Mat:
    """[v]x of a 3 x 1 column."""
    return _matrix(_cross_matrix([v[0, 0], v[1, 0], v[2, 0]]), balls)


def _rotations(Rs: Sequence[Sequence[Sequence[Any]]]) -> tuple[list[Mat], bool]:
    """The rotations as matrices, and whether in balls (any entry an arb) or exactly."""
    balls = any(isinstance(x, arb) for R in Rs for row in R for x in row)
    return [_matrix(R, balls) for R in Rs], balls


@lru_cache(maxsize=64)
def _q_exact(model: ChainModel) -> fmpq_mat:
    """Q of mechanics.chain.model.q_matrix as an fmpq_mat (computed once per model)."""
    return _matrix(q_matrix(model), False)


def _part(Q: Mat, ys: Sequence[Mat], balls: bool) -> Mat:
    """H(rows) of the module docstring, rows y_i (3 x 1): X^T Q X + diag_i((u_i y_i^T + y_i u_i^T)/2 - (u_i . y_i) I),
    X = diag([y_i]x), u = Q y."""
    X = _diag([_cross(y, balls) for y in ys], balls)
    u = Q * _assemble([[y] for y in ys], balls)
    half, one = fmpq(1, 2), _lift(fmpq_mat([[1, 0, 0], [0, 1, 0], [0, 0, 1]]), balls)
    own = []
    for i, y in enumerate(ys):
        ui = _matrix([[u[3 * i + a, 0]] for a in range(3)], balls)
        own.append((ui * y.transpose() + y * ui.transpose()) * half - one * (ui.transpose() * y)[0, 0])
    return X.transpose() * Q * X + _diag(own, balls)


def even_in_y(model: ChainModel) -> bool:
    """No J_xy, J_yz and no hinge point off the body x-z plane: Y -> -Y fixes every planar configuration."""
    return all(
        b.inertia[0][1] == 0
        and b.inertia[1][2] == 0
        and all(v is None or v[1] == 0 for v in (b.prev, b.next))
        for b in model.bodies
    )


def judged_in_space(model: ChainModel) -> bool:
    """The default verdict's motion: spatial chains, and planar ones whose planar equilibria are spatial ones."""
    return not model.planar or even_in_y(model)


def planar_indices(model: ChainModel, spatial: bool | None = None) -> list[int]:
    """Tangent coordinates judged: all 3N, or the N pitch rotations (in-plane; the default for planar chains whose
    data are not even in y)."""
    spatial = judged_in_space(model) if spatial is None else spatial
    return list(range(3 * model.n)) if spatial else [3 * i + 1 for i in range(model.n)]


def verdict_scope(model: ChainModel, spatial: bool | None = None) -> Scope:
    """What a chain verdict judges: in space with spherical hinges, or the pitch angles with cylindrical ones."""
    spatial = judged_in_space(model) if spatial is None else spatial
    if not spatial:
        return in_plane(model.n)
    return RIGID_BODY if model.n == 1 else spherical(model.n)


@lru_cache(maxsize=64)
def spatial_spins(model: ChainModel) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """A planar chain judged in space: the coordinates 3i + k of the bodies that turn freely about e_k in space,
    as (frozen: zero moment about e_k, a rod's spin; cyclic: Routh-reduced)."""
    free = free_axes(ChainModel(model.bodies, planar=False))
    turns = [(i, k) for i, k in enumerate(free) if k is not None]
    frozen = tuple(3 * i + k for i, k in turns if model.bodies[i].inertia[k][k] == 0)
    return frozen, tuple(3 * i + k for i, k in turns if model.bodies[i].inertia[k][k] != 0)


def chain_hessian(
    model: ChainModel, Rs: Sequence[Sequence[Sequence[Any]]], spatial: bool | None = None
) -> list[list]:
    """d^2 V(R_i exp(theta_i^)) / dtheta^2 at theta = 0, entries in the number type of Rs (Fraction or arb), over
    the coordinates of `planar_indices`: H = H(Y) - 3 H(Z) of the module docstring."""
    R, balls = _rotations(Rs)
    Q = _lift(_q_exact(model), balls)
    rows = lambda r: [_matrix([[Ri[r, a]] for a in range(3)], balls) for Ri in R]  # noqa: E731
    H = _part(Q, rows(1), balls) - _part(Q, rows(2), balls) * 3
    idx = planar_indices(model, spatial)
    entries = _entries(H)
    return [[entries[a][k] for k in idx] for a in idx]


@lru_cache(maxsize=64)
def centre_offsets(model: ChainModel) -> list[list[list[Fraction]]]:
    """c[i][j] with r_i = sum_j R_j c_ij, exactly (mechanics.chain.model.centre_vectors at the matrices)."""
    n = model.n
    zero = (Fraction(0),) * 3
    nxt = [b.next if b.next is not None else zero for b in model.bodies]
    prv = [b.prev if b.prev is not None else zero for b in model.bodies]
    d = [
        [[(nxt[j][x] if j < i else 0) - (prv[j][x] if 0 < j <= i else 0) for x in range(3)] for j in range(n)]
        for i in range(n)
    ]
    m = [b.mass for b in model.bodies]
    total = sum(m, Fraction(0))
    mean = [
        [sum((m[k] * d[k][j][x] for k in range(n)), Fraction(0)) / total for x in range(3)] for j in range(n)
    ]
    return [[[Fraction(d[i][j][x]) - mean[j][x] for x in range(3)] for j in range(n)] for i in range(n)]


@dataclass(frozen=True)
class _Constants:
    """A chain's constants in the verdict's number type: [c_ij]x, c_ij (3 x 1), J_j, m_i, and the 3N x 3N
    diag(J_j), diag(m_i I) and diag(m_i [e_Y]x)."""

    C: list[list[Mat]]
    c: list[list[Mat]]
    J: list[Mat]
    m: list[Any]
    eY: Mat
    Jd: Mat
    Md: Mat
    E: Mat


@lru_cache(maxsize=256)
def _constants(model: ChainModel, balls: bool, prec: int) -> _Constants:
    """The constants of `_Constants` (balls: at the working precision `prec`); never mutated."""
    n = model.n
    q = lambda rows: _lift(_matrix(rows, False), balls)  # noqa: E731
    offsets = centre_offsets(model)
    C = [[q(_cross_matrix(offsets[i][j])) for j in range(n)] for i in range(n)]
    c = [[q([[x] for x in offsets[i][j]]) for j in range(n)] for i in range(n)]
    J = [q(b.inertia) for b in model.bodies]
    masses = [_to_fmpq(b.mass) for b in model.bodies]
    m = [arb(x) if balls else x for x in masses]
    eY = q(_cross_matrix([Fraction(0), Fraction(1), Fraction(0)]))
    eye = [[Fraction(int(a == k)) for k in range(3)] for a in range(3)]
    Md = _diag([q(eye) * x for x in m], balls)
    E = _diag([eY * x for x in m], balls)
    return _Constants(C, c, J, m, eY, _diag(J, balls), Md, E)


def _sum(terms: Sequence[Mat]) -> Mat:
    total = terms[0]
    for t in terms[1:]:
        total = total + t
    return total


def _kinetic(model: ChainModel, R: Sequence[Mat], balls: bool) -> tuple[Mat, Mat, Mat]:
    """M, b and B = db/dtheta of the module docstring, in closed form (one pass, no difference quotient):

    M = diag(J_j) + P^T m P,  b = diag(J_j) y + P^T m w,
    B = P^T m [e_Y]x P + diag_j(J_j [y_j]x + sum_i m_i [c_ij]x [R_j^T w_i]x),

    with P_ij = -R_j [c_ij]x, y_j = R_j^T e_Y, w_i = e_Y x r_i, r_i = sum_j R_j c_ij, m = diag(m_i I): along
    R_l -> R_l exp(theta e_k^), dR_j^T = -delta_jl [e_k]x R_j^T and dr_i = P_il e_k."""
    n, k = model.n, _constants(model, balls, ctx.prec if balls else 0)
    P = _assemble([[-(R[j] * k.C[i][j]) for j in range(n)] for i in range(n)], balls)
    w = [k.eY * _sum([R[j] * k.c[i][j] for j in range(n)]) for i in range(n)]
    y = [_matrix([[R[j][1, a]] for a in range(3)], balls) for j in range(n)]
    Pt = P.transpose()
    M = k.Jd + Pt * (k.Md * P)
    b = k.Jd * _assemble([[v] for v in y], balls) + Pt * (k.Md * _assemble([[v] for v in w], balls))
    own = [
        _sum(
            [k.J[j] * _cross(y[j], balls)]
            + [k.C[i][j] * _cross(R[j].transpose() * w[i], balls) * k.m[i] for i in range(n)]
        )
        for j in range(n)
    ]
    return M, b, Pt * (k.E * P) + _diag(own, balls)


def chain_pencil_certified(
    model: ChainModel, Rs: Sequence[Sequence[Sequence[Any]]], H: list[list], spatial: bool | None = None
) -> Pencil:
    """M theta'' + G theta' + H theta = 0 at exact rotations or certified balls, exactly or in ball arithmetic,
    restricted to the planar coordinates if planar (M, b, B in closed form: `_kinetic`)."""
    R, balls = _rotations(Rs)
    M, G = _pencil(model, R, balls, spatial)
    return Pencil(M=_entries(M), G=_entries(G), K=H)


def chain_pencil(
    model: ChainModel, Rs: Sequence[np.ndarray], H: np.ndarray, spatial: bool | None = None
) -> Pencil:
    """The same pencil at float matrices (numpy arrays), computed exactly at their binary values and rounded: a
    cross-check of the certified one."""
    R = [_matrix([[Fraction(float(x)) for x in row] for row in np.asarray(Ri, float)], False) for Ri in Rs]
    M, G = _pencil(model, R, False, spatial)
    Hf = np.asarray(H, float)
    f = lambda X: np.array(_entries(X), float)  # noqa: E731
    return Pencil(M=f(M), G=f(G), K=(Hf + Hf.T) / 2)


def _pencil(model: ChainModel, R: Sequence[Mat], balls: bool, spatial: bool | None) -> tuple[Mat, Mat]:
    """M (symmetrised) and G = B - B^T - diag([b_j]x) over the coordinates of `planar_indices`."""
    M, b, B = _kinetic(model, R, balls)
    bj = [_matrix([[b[3 * j + a, 0]] for a in range(3)], balls) for j in range(model.n)]
    G = B - B.transpose() - _diag([_cross(v, balls) for v in bj], balls)
    idx = planar_indices(model, spatial)
    pick = lambda X: _matrix([[X[a, k] for k in idx] for a in idx], balls)  # noqa: E731
    Ms = pick(M)
    return (Ms + Ms.transpose()) * fmpq(1, 2), pick(G)


def _mid(x: Any) -> float:
    return float(x.mid()) if isinstance(x, arb) else float(x)


def chain_verdict(model: ChainModel, e: ChainEquilibrium, spatial: bool | None = None) -> StabilityVerdict:
    """The verdict of SPEC.md at a certified equilibrium: the Hessian and the pencil in ball arithmetic at its boxes,
    over the coordinates of `planar_indices` (a planar equilibrium judged in space: free spins reduced first)."""
    spatial = judged_in_space(model) if spatial is None else spatial
    if model.planar and spatial:
        return planar_in_space(model, e)
    balls = [ball_matrix(R, r) for R, r in zip(e.matrices, e.radii)]
    H = chain_hessian(model, balls, spatial)
    names = [coordinate_names(model.n)[j] for j in planar_indices(model, spatial)]
    return judge(H, chain_pencil_certified(model, balls, H, spatial), names=names)


def planar_in_space(model: ChainModel, e: ChainEquilibrium) -> StabilityVerdict:
    """A planar chain's certified configuration judged in space: its free spins reduced, then the in-plane rule (an
    in-plane growing mode grows in space: the plane is invariant). Its equilibria's verdict, and its families'."""
    v, pencil = _in_space(model, e)
    return in_plane_instability(v, pencil, planar_indices(model, spatial=False))


def _in_space(model: ChainModel, e: ChainEquilibrium) -> tuple[StabilityVerdict, Pencil]:
    """A planar equilibrium's spatial verdict before the in-plane rule (free spins reduced), and its 3N pencil."""
    balls = [ball_matrix(R, r) for R, r in zip(e.matrices, e.radii)]
    H = chain_hessian(model, balls, True)
    pencil = chain_pencil_certified(model, balls, H, True)
    names = coordinate_names(model.n)
    frozen, cyclic = spatial_spins(model)
    v = reduced_verdict(pencil, names, frozen, cyclic) if frozen or cyclic else judge(H, pencil, names=names)
    return v, pencil


def in_space_and_in_plane(
    model: ChainModel, e: ChainEquilibrium
) -> tuple[StabilityVerdict, StabilityVerdict]:
    """A planar equilibrium judged in space and in the plane from one pencil: the in-plane pencil is the spatial
    one's block of the pitch coordinates (the pencil built on the pitch coordinates alone is that block, entry by
    entry), and its verdict is the one the in-plane rule reads."""
    v, pencil = _in_space(model, e)
    pitch = planar_indices(model, spatial=False)
    others = [i for i in range(3 * model.n) if i not in set(pitch)]
    plane = replace(judge(pencil.K, pencil, names=coordinate_names(model.n), frozen=others), removed=())
    return in_plane_instability(v, pencil, pitch, plane), plane


def orbits_hold_in_space(answer: ChainEquilibria) -> bool:
    """Whether the answer's orbits are orbits of symmetries in space: a planar system's sign symmetries need not be,
    unless every one is a rotation by pi about an orbital axis (a symmetry of the spatial problem too)."""
    sym = answer.symmetries
    return not answer.model.planar or sym.rank == len(sym.orbital)


def chain_verdicts(
    answer: ChainEquilibria, progress: Callable[[float], None] | None = None
) -> list[StabilityVerdict]:
    """One verdict per equilibrium of `answer`, judged once per orbit of the chain's sign symmetries.

    The worked example of docs/models.md, two equal rods hinged end to end in the orbital plane: 16 equilibria, 4 stable.

    >>> from collections import Counter
    >>> from fractions import Fraction as F
    >>> from mechanics.chain.model import ChainBody, principal
    >>> from mechanics.chain.solve import solve_chain
    >>> rod = principal(F(1), F(2), F(2))
    >>> x = (F(1), F(0), F(0))
    >>> model = ChainModel((ChainBody(F(1), rod, None, x), ChainBody(F(1), rod, tuple(-v for v in x), None)), True)
    >>> answer = solve_chain(model)
    >>> len(answer.equilibria), answer.complete
    (16, True)
    >>> sorted(Counter(v.verdict for v in chain_verdicts(answer)).items())
    [('stable', 4), ('unstable', 12)]
    """
    if answer.judged is not None:
        return answer.judged()
    eqs, model = answer.equilibria, answer.model
    orbits = [e.orbit for e in eqs]
    if model.planar and judged_in_space(model) and not orbits_hold_in_space(answer):
        orbits = [-1] * len(eqs)  # each judged on its own
    return one_per_orbit(orbits, lambda k: chain_verdict(model, eqs[k]), progress)


def verdicts_with_in_plane(
    answer: ChainEquilibria, progress: Callable[[float], None] | None = None
) -> tuple[list[StabilityVerdict], list[StabilityVerdict] | None]:
    """The verdicts of `chain_verdicts` and, for a planar chain judged in space, its in-plane verdicts beside them
    (the pitch angles only, labelled as such; None otherwise), both from one pencil per equilibrium. `progress` is
    told the fraction judged."""
    model = answer.model
    if answer.judged is not None or not (model.planar and judged_in_space(model)):
        return chain_verdicts(answer, progress), None
    eqs = answer.equilibria
    orbits = [e.orbit for e in eqs] if orbits_hold_in_space(answer) else [-1] * len(eqs)
    pairs = one_per_orbit(orbits, lambda k: in_space_and_in_plane(model, eqs[k]), progress)
    return [p[0] for p in pairs], [p[1] for p in pairs]

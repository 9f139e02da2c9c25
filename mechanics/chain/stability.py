"""Verdicts for a chain of hinged bodies: the Hessian of V (from Q) and the gyroscopic linearisation (from T).

Hessian (energy test). With R_i -> R_i exp(theta_i^), a row y of R_i moves as y -> y + y x theta + theta x (theta x y)/2,
so for 2V = Y^T Q Y - 3 Z^T Q Z (mechanics.chain.model) the tangent-space Hessian is

    H = H(Y) - 3 H(Z),   H(Y)_ij = [y_i]x^T Q_ij [y_j]x + delta_ij ((u_i y_i^T + y_i u_i^T)/2 - (u_i . y_i) I),

u_i = sum_j Q_ij y_j; it is evaluated in the number type of the input (exact rationals or arb balls), so
mechanics.core.stability.judge counts its inertia rigorously.

Linearisation. In the orbital frame (rate 1 about Y) body i has absolute angular velocity Omega_i + R_i^T e_Y and its
centre r_i = sum_j R_j c_ij moves with r_i' = sum_j P_ij Omega_j, P_ij = -R_j [c_ij]x; the absolute velocity relative
to the system's centre of mass is r_i' + e_Y x r_i. So T = T2 + T1 + T0 with

    T2 = 1/2 Omega^T M Omega,  M = diag(J_j) + sum_i m_i P_i^T P_i;   T1 = b(R) . Omega,
    b_j = J_j R_j^T e_Y + sum_i m_i P_ij^T (e_Y x r_i);   T0 = 1/2 sum_i [y_i J_i y_i^T + m_i |e_Y x r_i|^2],

and V = Pi - T0 is the potential of mechanics.chain.model. With Omega = theta' - theta x theta'/2 + ..., the quadratic
Lagrangian is 1/2 theta'^T M theta' + theta'^T F theta - 1/2 theta^T H theta with F = B - [b0]x/2, B = db/dtheta, so
M theta'' + G theta' + H theta = 0 with G = F - F^T = B - B^T - [b0]x (the convention of mechanics.core.linearization).
The verdicts take M, G exactly or in ball arithmetic at the equilibrium's boxes (`chain_pencil_certified`: b is a
polynomial of degree 2 in the matrices, so a central difference gives B exactly); `chain_pencil` is the same route
in floating point.
Planar equilibria are judged in space (SPEC.md): every body's three angles, spherical hinges, when the data are even
in the body y axes (no J_xy, J_yz, no hinge point off the x-z plane), so that the reflection Y -> -Y fixes every
planar configuration and its out-of-plane torques vanish; a body that then turns freely about an axis in space (equal
moments, hinge points on the axis) is Routh-reduced, or removed if its moment about it is zero (a rod). The in-plane
verdict (the N pitch coordinates, index 3i + 1, cylindrical hinges) is given beside it, labelled as such; it is the
only one when the data are not even in y (then a planar equilibrium need not be one in space).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np
from flint import arb, arb_mat, fmpq

from mechanics.chain.model import ChainEquilibria, ChainEquilibrium, ChainModel, free_axes, q_matrix
from mechanics.core.families import reduced_verdict
from mechanics.core.linearization import coordinate_names
from mechanics.core.orbits import one_per_orbit
from mechanics.core.orientation import ball_matrix
from mechanics.core.pencil import Pencil
from mechanics.core.scope import RIGID_BODY, Scope, in_plane, spherical
from mechanics.core.stability import StabilityVerdict, in_plane_instability, judge


def _cross_matrix(v: Sequence) -> list[list]:
    """[v]x, with [v]x w = v x w."""
    z = v[0] * 0
    return [[z, -v[2], v[1]], [v[2], z, -v[0]], [-v[1], v[0], z]]


def _part(Q: list[list], rows: list[list]) -> list[list]:
    """H(rows) of the module docstring for one family of rows (all y_i or all z_i)."""
    n = len(rows)
    zero = rows[0][0] * 0
    H = [[zero] * (3 * n) for _ in range(3 * n)]
    X = [_cross_matrix(r) for r in rows]
    u = [
        [
            sum((Q[3 * i + a][3 * j + b] * rows[j][b] for j in range(n) for b in range(3)), zero)
            for a in range(3)
        ]
        for i in range(n)
    ]
    for i in range(n):
        for j in range(n):
            for a in range(3):
                for b in range(3):
                    H[3 * i + a][3 * j + b] += sum(
                        (
                            X[i][c][a] * Q[3 * i + c][3 * j + d] * X[j][d][b]
                            for c in range(3)
                            for d in range(3)
                        ),
                        zero,
                    )
        uy = sum((u[i][a] * rows[i][a] for a in range(3)), zero)
        for a in range(3):
            for b in range(3):
                H[3 * i + a][3 * i + b] += (u[i][a] * rows[i][b] + rows[i][a] * u[i][b]) / 2 - (
                    uy if a == b else zero
                )
    return H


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
    the coordinates of `planar_indices`."""
    Q: list[list[Any]] = q_matrix(model)
    balls = any(isinstance(x, arb) for R in Rs for row in R for x in row)
    if balls:
        Q = [[arb(fmpq(q.numerator, q.denominator)) for q in row] for row in Q]
        Rs = [
            [
                [
                    x if isinstance(x, arb) else arb(fmpq(Fraction(x).numerator, Fraction(x).denominator))
                    for x in row
                ]
                for row in R
            ]
            for R in Rs
        ]
    HY = _part(Q, [list(R[1]) for R in Rs])
    HZ = _part(Q, [list(R[2]) for R in Rs])
    idx = planar_indices(model, spatial)
    return [[HY[a][b] - 3 * HZ[a][b] for b in idx] for a in idx]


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


def _mat(A: list[list[Any]], B: list[list[Any]]) -> list[list[Any]]:
    """A B in the entries' number type (balls through FLINT's arb_mat: the same enclosure, in C)."""
    if isinstance(A[0][0], arb) and isinstance(B[0][0], arb):
        C = arb_mat(A) * arb_mat(B)
        return [[C[i, j] for j in range(C.ncols())] for i in range(C.nrows())]
    return [
        [sum((A[i][k] * B[k][j] for k in range(len(B))), A[0][0] * 0) for j in range(len(B[0]))]
        for i in range(len(A))
    ]


def _vec(A: list[list[Any]], v: list[Any]) -> list[Any]:
    return [sum((a * x for a, x in zip(row, v)), v[0] * 0) for row in A]


def _kinetic_exact(model: ChainModel, Rs: list[list[list[Any]]], lift) -> tuple[list[list[Any]], list[Any]]:
    """M(R) and b(R) of the module docstring in the number type of Rs (Fractions or balls; `lift` maps a Fraction)."""
    n = model.n
    c = [[[lift(x) for x in cij] for cij in ci] for ci in centre_offsets(model)]
    zero = lift(Fraction(0))
    J = [[[lift(Fraction(x)) for x in row] for row in b.inertia] for b in model.bodies]
    m = [lift(Fraction(b.mass)) for b in model.bodies]
    eY = [zero, lift(Fraction(1)), zero]
    P = [
        [[[-x for x in row] for row in _mat(Rs[j], _cross_matrix(c[i][j]))] for j in range(n)]
        for i in range(n)
    ]
    r = [
        [sum((v[x] for v in (_vec(Rs[j], c[i][j]) for j in range(n))), zero) for x in range(3)]
        for i in range(n)
    ]
    M = [[zero] * (3 * n) for _ in range(3 * n)]
    b = [zero] * (3 * n)
    for j in range(n):
        Rt = [[Rs[j][a][k] for a in range(3)] for k in range(3)]
        own = _vec(J[j], _vec(Rt, eY))
        for a in range(3):
            b[3 * j + a] += own[a]
            for k in range(3):
                M[3 * j + a][3 * j + k] += J[j][a][k]
    for i in range(n):
        Pi = [[P[i][j][a][k] for j in range(n) for k in range(3)] for a in range(3)]  # 3 x 3n
        PiT = [[Pi[a][col] for a in range(3)] for col in range(3 * n)]
        w = _vec(_cross_matrix(eY), r[i])
        PtP, Ptw = _mat(PiT, Pi), _vec(PiT, w)
        for a in range(3 * n):
            b[a] += m[i] * Ptw[a]
            for k in range(3 * n):
                M[a][k] += m[i] * PtP[a][k]
    return M, b


def chain_pencil_certified(
    model: ChainModel, Rs: Sequence[Sequence[Sequence[Any]]], H: list[list], spatial: bool | None = None
) -> Pencil:
    """M theta'' + G theta' + H theta = 0 at exact rotations or certified balls, exactly or in ball arithmetic,
    restricted to the planar coordinates if planar.

    b(R) is a polynomial of degree 2 in the matrices, so its derivative along R_l -> R_l exp(theta e_k^), i.e. in the
    direction D = R_l [e_k]x, is (b(R_l + D) - b(R_l - D)) / 2 exactly: B needs no step size."""
    balls = any(isinstance(x, arb) for R in Rs for row in R for x in row)
    lift = (lambda q: arb(fmpq(q.numerator, q.denominator))) if balls else (lambda q: q)  # noqa: E731
    R = [[[x if isinstance(x, arb) else lift(Fraction(x)) for x in row] for row in Ri] for Ri in Rs]
    return _pencil(model, R, H, lift, spatial)


def chain_pencil(
    model: ChainModel, Rs: Sequence[np.ndarray], H: np.ndarray, spatial: bool | None = None
) -> Pencil:
    """The same pencil in floating point at float matrices (numpy arrays): a cross-check of the certified one."""
    R = [[[float(x) for x in row] for row in np.asarray(Ri, float)] for Ri in Rs]
    p = _pencil(model, R, [], float, spatial)
    Hf = np.asarray(H, float)
    return Pencil(M=np.array(p.M, float), G=np.array(p.G, float), K=(Hf + Hf.T) / 2)


def _pencil(model: ChainModel, R: list[list[list[Any]]], H: Any, lift, spatial: bool | None) -> Pencil:
    """The pencil in the number type of R (`lift` maps a Fraction into it); K = H as given."""
    n = model.n
    M, b0 = _kinetic_exact(model, R, lift)
    B = [[b0[0] * 0] * (3 * n) for _ in range(3 * n)]
    for l in range(n):
        for k in range(3):
            e = [lift(Fraction(int(a == k))) for a in range(3)]
            D = _mat(R[l], _cross_matrix(e))
            plus = [
                Ri if i != l else [[x + y for x, y in zip(u, v)] for u, v in zip(Ri, D)]
                for i, Ri in enumerate(R)
            ]
            minus = [
                Ri if i != l else [[x - y for x, y in zip(u, v)] for u, v in zip(Ri, D)]
                for i, Ri in enumerate(R)
            ]
            bp, bm = _kinetic_exact(model, plus, lift)[1], _kinetic_exact(model, minus, lift)[1]
            for a in range(3 * n):
                B[a][3 * l + k] = (bp[a] - bm[a]) / 2
    G = [[B[a][k] - B[k][a] for k in range(3 * n)] for a in range(3 * n)]
    for j in range(n):
        X = _cross_matrix(b0[3 * j : 3 * j + 3])
        for a in range(3):
            for k in range(3):
                G[3 * j + a][3 * j + k] -= X[a][k]
    idx = planar_indices(model, spatial)
    pick = lambda X: [[X[a][k] for k in idx] for a in idx]  # noqa: E731
    Ms = pick(M)
    return Pencil(
        M=[[(Ms[a][k] + Ms[k][a]) / 2 for k in range(len(idx))] for a in range(len(idx))], G=pick(G), K=H
    )


def _mid(x: Any) -> float:
    return float(x.mid()) if isinstance(x, arb) else float(x)


def chain_verdict(model: ChainModel, e: ChainEquilibrium, spatial: bool | None = None) -> StabilityVerdict:
    """The verdict of SPEC.md at a certified equilibrium: the Hessian and the pencil in ball arithmetic at its boxes,
    over the coordinates of `planar_indices` (a planar equilibrium judged in space: free spins reduced first)."""
    spatial = judged_in_space(model) if spatial is None else spatial
    if model.planar and spatial:
        v, pencil = _in_space(model, e)
        return in_plane_instability(v, pencil, planar_indices(model, spatial=False))
    balls = [ball_matrix(R, r) for R, r in zip(e.matrices, e.radii)]
    H = chain_hessian(model, balls, spatial)
    names = [coordinate_names(model.n)[j] for j in planar_indices(model, spatial)]
    return judge(H, chain_pencil_certified(model, balls, H, spatial), names=names)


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


def chain_verdicts(answer: ChainEquilibria) -> list[StabilityVerdict]:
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
    if model.planar and judged_in_space(model) and not orbits_hold_in_space(answer):
        return [chain_verdict(model, e) for e in eqs]
    return one_per_orbit([e.orbit for e in eqs], lambda k: chain_verdict(model, eqs[k]))


def verdicts_with_in_plane(
    answer: ChainEquilibria,
) -> tuple[list[StabilityVerdict], list[StabilityVerdict] | None]:
    """The verdicts of `chain_verdicts` and, for a planar chain judged in space, its in-plane verdicts beside them
    (the pitch angles only, labelled as such; None otherwise), both from one pencil per equilibrium."""
    model = answer.model
    if answer.judged is not None or not (model.planar and judged_in_space(model)):
        return chain_verdicts(answer), None
    eqs = answer.equilibria
    if orbits_hold_in_space(answer):
        pairs = one_per_orbit([e.orbit for e in eqs], lambda k: in_space_and_in_plane(model, eqs[k]))
    else:
        pairs = [in_space_and_in_plane(model, e) for e in eqs]
    return [p[0] for p in pairs], [p[1] for p in pairs]

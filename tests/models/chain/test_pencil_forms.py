"""The chain's M, G and Hessian in closed form (arb_mat / fmpq_mat products, B = db/dtheta differentiated) against
the entry-by-entry route they replaced (kept here as the reference: the Hessian summed entry by entry, b(R) per
entry and B by 3N exact central differences), over random chains (hypothesis).

At exact rational rotations both are exact: equal. At balls around such rotations the closed form's balls hold the
exact values (the enclosure is rigorous) and the verdicts at certified equilibria are the reference's.

Then the spectrum's isolating boxes (mechanics.core.verdicts.pencil.gershgorin_enclosures, the scaled Gershgorin discs of
V^-1 A V): each holds exactly one eigenvalue of pencils drawn inside the balls, also from spoiled eigenvectors, and
the scaled discs' margins are those of the scaled matrix itself.
"""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import sympy as sp
from chain_strategies import cayley, masses
from flint import arb, arb_mat, ctx, fmpq
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from groebner.exact import precision
from mechanics.chain.model import ChainBody, ChainModel, principal, q_matrix
from mechanics.chain.solve import solve_chain
from mechanics.chain.stability import (
    centre_offsets,
    chain_hessian,
    chain_pencil_certified,
    chain_verdict,
    planar_indices,
)
from mechanics.core.derivation.linearization import Pencil
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.verdicts.pencil import blocks, companion_ball, gershgorin_enclosures, isolating_boxes
from mechanics.core.verdicts.stability import judge

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])

# ---- the reference: the entry-by-entry route, in the number type of `lift`


def _cross(v):
    z = v[0] * 0
    return [[z, -v[2], v[1]], [v[2], z, -v[0]], [-v[1], v[0], z]]


def _mat(A, B):
    return [
        [sum((A[i][k] * B[k][j] for k in range(len(B))), A[0][0] * 0) for j in range(len(B[0]))]
        for i in range(len(A))
    ]


def _vec(A, v):
    return [sum((a * x for a, x in zip(row, v)), v[0] * 0) for row in A]


def reference_part(Q, rows):
    """H(rows) = [y_i]x^T Q_ij [y_j]x + delta_ij ((u_i y_i^T + y_i u_i^T)/2 - (u_i . y_i) I), entry by entry."""
    n, zero = len(rows), rows[0][0] * 0
    H = [[zero] * (3 * n) for _ in range(3 * n)]
    X = [_cross(r) for r in rows]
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


def reference_hessian(model, Rs, lift, spatial):
    Q = [[lift(q) for q in row] for row in q_matrix(model)]
    HY = reference_part(Q, [list(R[1]) for R in Rs])
    HZ = reference_part(Q, [list(R[2]) for R in Rs])
    idx = planar_indices(model, spatial)
    return [[HY[a][b] - 3 * HZ[a][b] for b in idx] for a in idx]


def reference_kinetic(model, Rs, lift):
    """M(R) and b(R): T2 = 1/2 Omega^T M Omega, T1 = b . Omega, entry by entry."""
    n = model.n
    c = [[[lift(x) for x in cij] for cij in ci] for ci in centre_offsets(model)]
    zero = lift(F(0))
    J = [[[lift(F(x)) for x in row] for row in b.inertia] for b in model.bodies]
    m = [lift(F(b.mass)) for b in model.bodies]
    eY = [zero, lift(F(1)), zero]
    P = [[[[-x for x in row] for row in _mat(Rs[j], _cross(c[i][j]))] for j in range(n)] for i in range(n)]
    r = [
        [sum((v[x] for v in (_vec(Rs[j], c[i][j]) for j in range(n))), zero) for x in range(3)]
        for i in range(n)
    ]
    M = [[zero] * (3 * n) for _ in range(3 * n)]
    b = [zero] * (3 * n)
    for j in range(n):
        own = _vec(J[j], _vec([[Rs[j][a][k] for a in range(3)] for k in range(3)], eY))
        for a in range(3):
            b[3 * j + a] += own[a]
            for k in range(3):
                M[3 * j + a][3 * j + k] += J[j][a][k]
    for i in range(n):
        Pi = [[P[i][j][a][k] for j in range(n) for k in range(3)] for a in range(3)]
        PiT = [[Pi[a][col] for a in range(3)] for col in range(3 * n)]
        w = _vec(_cross(eY), r[i])
        PtP, Ptw = _mat(PiT, Pi), _vec(PiT, w)
        for a in range(3 * n):
            b[a] += m[i] * Ptw[a]
            for k in range(3 * n):
                M[a][k] += m[i] * PtP[a][k]
    return M, b


def reference_pencil(model, Rs, H, lift, spatial):
    """B column (l, k) = (b(R_l + D) - b(R_l - D)) / 2, D = R_l [e_k]x (exact: b is of degree 2 in the matrices)."""
    n = model.n
    M, b0 = reference_kinetic(model, Rs, lift)
    B = [[b0[0] * 0] * (3 * n) for _ in range(3 * n)]
    for l in range(n):
        for k in range(3):
            D = _mat(Rs[l], _cross([lift(F(int(a == k))) for a in range(3)]))
            moved = [
                [
                    R if i != l else [[x + s * y for x, y in zip(u, v)] for u, v in zip(R, D)]
                    for i, R in enumerate(Rs)
                ]
                for s in (1, -1)
            ]
            bp, bm = (reference_kinetic(model, Rm, lift)[1] for Rm in moved)
            for a in range(3 * n):
                B[a][3 * l + k] = (bp[a] - bm[a]) / 2
    G = [[B[a][k] - B[k][a] for k in range(3 * n)] for a in range(3 * n)]
    for j in range(n):
        X = _cross(b0[3 * j : 3 * j + 3])
        for a in range(3):
            for k in range(3):
                G[3 * j + a][3 * j + k] -= X[a][k]
    idx = planar_indices(model, spatial)
    Ms = [[M[a][k] for k in idx] for a in idx]
    m = len(idx)
    return Pencil(
        M=[[(Ms[a][k] + Ms[k][a]) / 2 for k in range(m)] for a in range(m)],
        G=[[G[a][k] for k in idx] for a in idx],
        K=H,
    )


def ball_lift(q):
    return arb(fmpq(F(q).numerator, F(q).denominator))


# ---- random chains and rotations

small = st.fractions(min_value=-3, max_value=3, max_denominator=5)
entry = st.fractions(min_value=-2, max_value=2, max_denominator=4)


@st.composite
def chains(draw, even: bool = False):
    """1..3 bodies: full symmetric tensors, hinge points anywhere (even: no J_xy, J_yz, hinges in the x-z plane)."""
    n = draw(st.integers(1, 3))
    bodies = []
    for i in range(n):
        J = [[F(0)] * 3 for _ in range(3)]
        for a in range(3):
            J[a][a] = draw(st.fractions(min_value=1, max_value=60, max_denominator=4))
            for c in range(a):
                J[a][c] = J[c][a] = F(0) if even and 1 in (a, c) else draw(entry)
        point = st.tuples(small, st.just(F(0)) if even else small, small)
        prev = draw(point) if i else None
        nxt = draw(point) if i < n - 1 else None
        bodies.append(ChainBody(draw(masses), tuple(tuple(r) for r in J), prev, nxt))
    return ChainModel(tuple(bodies), planar=even and draw(st.booleans()))


rotation = st.tuples(small, small, small).map(
    lambda abc: [
        [F(int(sp.fraction(x)[0]), int(sp.fraction(x)[1])) for x in row] for row in cayley(*abc).tolist()
    ]
)


def pitch(t: F) -> list[list[F]]:
    """The rational rotation about y with tan(theta / 2) = t: a planar body's orientation."""
    c, s = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
    return [[c, F(0), s], [F(0), F(1), F(0)], [-s, F(0), c]]


def balls_around(Rs, radius: float = 1e-10):
    """Balls around exact rotations: each holds its exact entry (exact zeros and ones stay exact)."""
    return [
        [[arb(float(x), radius) if x not in (0, 1, -1) else arb(int(x)) for x in row] for row in R]
        for R in Rs
    ]


def holds(ball_rows, exact_rows) -> bool:
    """Each ball holds its exact rational. `contains` rounds a rational to a ball at the working precision and asks
    for that whole ball: at 53 bits 5/3's own ball is wider than a tight enclosure's slack, so the rationals are
    made balls at 512 bits (a ball of 2^-500 relative radius inside is the rational inside, up to that)."""
    saved = ctx.prec
    ctx.prec = 512
    try:
        return all(
            x.contains(arb(fmpq(q.numerator, q.denominator)))
            for u, v in zip(ball_rows, exact_rows)
            for x, q in zip(u, v)
        )
    finally:
        ctx.prec = saved


# ---- the tests


@SETTINGS
@given(chains(), st.lists(rotation, min_size=3, max_size=3), st.booleans())
def test_closed_form_is_the_reference_at_exact_rotations(model, rotations, spatial):
    """H, M and G in closed form equal the entry-by-entry route, exactly, at any exact rotations."""
    Rs = rotations[: model.n]
    spatial = spatial or not model.planar
    H = chain_hessian(model, Rs, spatial)
    assert H == reference_hessian(model, Rs, F, spatial)
    ours, theirs = chain_pencil_certified(model, Rs, H, spatial), reference_pencil(model, Rs, H, F, spatial)
    assert ours.M == theirs.M and ours.G == theirs.G
    assert all(isinstance(x, F) for X in (ours.M, ours.G, H) for row in X for x in row)


@SETTINGS
@given(chains(), st.lists(rotation, min_size=3, max_size=3))
def test_closed_form_balls_hold_the_exact_pencil(model, rotations):
    """At balls around exact rotations every ball of H, M and G holds the exact value, and meets the reference's."""
    Rs = rotations[: model.n]
    balls = balls_around(Rs)
    H, Hx = chain_hessian(model, balls, True), chain_hessian(model, Rs, True)
    ours, exact = chain_pencil_certified(model, balls, H, True), chain_pencil_certified(model, Rs, Hx, True)
    assert holds(H, Hx) and holds(ours.M, exact.M) and holds(ours.G, exact.G)
    theirs = reference_pencil(model, balls, reference_hessian(model, balls, ball_lift, True), ball_lift, True)
    assert all(
        x.overlaps(y)
        for X, Y in ((ours.M, theirs.M), (ours.G, theirs.G))
        for u, v in zip(X, Y)
        for x, y in zip(u, v)
    )


@SETTINGS
@given(chains(even=True), st.lists(small, min_size=3, max_size=3))
def test_a_planar_configuration_decouples_in_space(model, ts):
    """Data even in y at pitch-only rotations in balls: every entry coupling a pitch to a roll or yaw is an exact
    zero of M, G and K (B is the derivative itself, no difference quotient of two balls), so the spectrum splits."""
    balls = balls_around([pitch(t) for t in ts[: model.n]])
    H = chain_hessian(model, balls, True)
    p = chain_pencil_certified(model, balls, H, True)
    pitches = set(planar_indices(model, spatial=False))
    for X in (p.M, p.G, p.K):
        assert all(
            X[a][k] == 0 and X[a][k].rad() == 0
            for a in range(3 * model.n)
            for k in range(3 * model.n)
            if (a in pitches) != (k in pitches)
        )
    assert all(set(c) <= pitches or not set(c) & pitches for c in blocks(p.M, p.G, p.K))


def off_axis_two_body() -> ChainModel:
    """tests/service/test_chain_api.py's two bodies with hinge points off the axes (issue 27)."""
    J = principal(1, 2, F(5, 2))
    return ChainModel(
        (ChainBody(F(1), J, None, (F(1), F(1, 2), F(0))), ChainBody(F(2), J, (F(-1), F(0), F(1, 3)), None))
    )


def test_verdicts_at_certified_equilibria_are_the_reference_verdicts():
    """At the certified boxes of an off-axis two-body chain (one equilibrium in eight: the reference is slow), the
    verdict and its rule from the closed form are those from the reference route's pencil and Hessian."""
    model = off_axis_two_body()
    answer = solve_chain(model)
    assert answer.equilibria
    for e in answer.equilibria[::8]:
        balls = [ball_matrix(R, r) for R, r in zip(e.matrices, e.radii)]
        H = reference_hessian(model, balls, ball_lift, True)
        theirs = judge(H, reference_pencil(model, balls, H, ball_lift, True))
        ours = chain_verdict(model, e)
        assert (ours.verdict, ours.rule) == (theirs.verdict, theirs.rule)


# ---- the spectrum's isolating boxes (mechanics.core.verdicts.pencil.gershgorin_enclosures)


@st.composite
def gyroscopic_balls(draw):
    """M > 0 and K symmetric, G skew, as balls of radius 10^-k about random floats (symmetry kept entry by entry)."""
    n = draw(st.integers(1, 4))
    x = st.floats(min_value=-3, max_value=3, allow_nan=False)
    L = np.array([[draw(x) for _ in range(n)] for _ in range(n)])
    mids = {
        "M": L @ L.T + np.eye(n),
        "G": (lambda X: X - X.T)(np.array([[draw(x) for _ in range(n)] for _ in range(n)])),
        "K": (lambda X: X + X.T)(np.array([[draw(x) for _ in range(n)] for _ in range(n)])),
    }
    radius = 10.0 ** -draw(st.integers(4, 14))
    balls = {}
    for name, X in mids.items():
        sign = -1 if name == "G" else 1
        B = [[arb(0)] * n for _ in range(n)]
        for i in range(n):
            for j in range(i, n):
                B[i][j] = arb(float(X[i, j]), radius if name != "G" or i != j else 0)
                B[j][i] = sign * B[i][j] if i != j else B[i][j]
        balls[name] = B
    return balls, radius, draw(st.randoms(use_true_random=False))


def inside(balls, rng) -> dict:
    """A pencil of floats inside the balls, symmetric (M, K) and skew (G) as they are."""
    out = {}
    for name, B in balls.items():
        n = len(B)
        X = np.zeros((n, n))
        for i in range(n):
            for j in range(i, n):
                b = B[i][j]
                X[i, j] = float(b.mid()) + float(b.rad()) * rng.uniform(-0.999, 0.999)
                X[j, i] = -X[i, j] if name == "G" and i != j else X[i, j]
        out[name] = X
    return out


def companion_floats(balls) -> np.ndarray:
    n = len(balls["M"])
    M, G, K = (np.array([[float(x.mid()) for x in row] for row in balls[k]]) for k in "MGK")
    return np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, G)]])


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(gyroscopic_balls(), st.sampled_from([None, 1e-2, 1e-4, 1e-6, 1e-9]))
def test_gershgorin_boxes_hold_one_eigenvalue_of_every_pencil_in_the_balls(case, noise):
    """Each box holds exactly one eigenvalue (FLINT's 128-bit enclosures) of pencils drawn inside the balls, the boxes
    are pairwise disjoint, and each meets exactly one of acb_mat.eig's enclosures at the balls; with LAPACK's
    eigenvectors, or with eigenvectors spoiled by relative noise (the discs' radii then matter)."""
    balls, _, rng = case
    A = companion_ball(balls["M"], balls["G"], balls["K"])
    if noise is None:
        boxes = gershgorin_enclosures(balls["M"], balls["G"], balls["K"])
    else:
        V = np.linalg.eig(companion_floats(balls))[1]
        V = V + noise * np.abs(V).max() * np.array(
            [[complex(rng.gauss(0, 1), rng.gauss(0, 1)) for _ in row] for row in V]
        )
        boxes = isolating_boxes(A, V, np.linalg.inv(V))
    if boxes is None:
        return  # not isolated: ball_spectrum falls back on acb_mat.eig
    assert not any(x.overlaps(y) for i, x in enumerate(boxes) for y in boxes[i + 1 :])
    for _ in range(3):
        p = inside(balls, rng)
        with precision(128):
            eigs = companion_ball(*(p[k].tolist() for k in "MGK")).eig(multiple=True)
        assert all(sum(box.contains(z) for z in eigs) == 1 for box in boxes)
        assert all(sum(box.contains(z) for box in boxes) == 1 for z in eigs)
    try:
        theirs = A.eig()
    except ValueError:
        return
    assert all(sum(box.overlaps(z) for z in theirs) == 1 for box in boxes)


def test_spoiled_eigenvectors_give_wider_boxes_that_still_hold_the_eigenvalues():
    """One pencil, eigenvectors spoiled by 1e-3: the boxes are found, wider than LAPACK's, around the eigenvalues."""
    M = [[arb(2, 1e-9), arb(0.5, 1e-9)], [arb(0.5, 1e-9), arb(1, 1e-9)]]
    G = [[arb(0), arb(3, 1e-9)], [arb(-3, 1e-9), arb(0)]]
    K = [[arb(4, 1e-9), arb(1, 1e-9)], [arb(1, 1e-9), arb(2, 1e-9)]]
    balls = {"M": M, "G": G, "K": K}
    tight = gershgorin_enclosures(M, G, K)
    V = np.linalg.eig(companion_floats(balls))[1] * (
        1 + 1e-3 * np.array([[1, -2, 3, 1], [2, 1, -1, 3], [-3, 2, 1, 1], [1, 1, 2, -2]])
    )
    wide = isolating_boxes(companion_ball(M, G, K), V, np.linalg.inv(V))
    assert tight is not None and wide is not None
    assert all(any(w.contains(b) for w in wide) for b in tight)
    assert max(float(w.real.rad()) for w in wide) > 100 * max(float(b.real.rad()) for b in tight)


@settings(max_examples=60, deadline=None)
@given(
    st.integers(2, 5).flatmap(lambda n: st.tuples(*[st.lists(entry, min_size=n, max_size=n)] * n)), st.data()
)
def test_margins_are_those_of_the_scaled_discs(rows, data):
    """m_ki > 0 exactly when Gershgorin disc k of the matrix with row k scaled by t and column k by 1/t meets no
    disc i of it (the discs computed from that matrix itself; margins within 1e-9 of zero left out)."""
    from mechanics.core.verdicts.pencil import _margins

    B = np.array([[float(x) for x in row] for row in rows]) + np.diag(np.arange(len(rows)) * 2.0)
    N = len(B)
    t = [data.draw(st.sampled_from([1.0, 0.5, 0.1, 0.01])) for _ in range(N)]
    a = np.abs(B) * (1 - np.eye(N))
    r = a.sum(axis=1)
    d = np.abs(np.diag(B)[:, None] - np.diag(B)[None, :])
    m = _margins(arb_mat(d.tolist()), [arb(x) for x in r], arb_mat(a.tolist()).transpose(), t)
    for k in range(N):
        S = B.copy()
        S[k, :] *= t[k]
        S[:, k] /= t[k]
        radius = (np.abs(S) * (1 - np.eye(N))).sum(axis=1)
        for i in range(N):
            gap = d[k, i] - radius[k] - radius[i]
            if i != k and abs(gap) > 1e-9:
                assert (m[k][i] > 0) == (gap > 0)

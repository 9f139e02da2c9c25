"""The verdict engine's quick paths (issue 29, item 7) give what the plain definitions give, to the last bit.

Each quick path skips work whose result is known (a minimal polynomial equal to a squarefree characteristic one, a
continued fraction of a near-integer, a block decided before, x - 0 at the working precision) or converts in bulk.
Each is compared here with the plain computation it replaces, on the blocks and balls of real two-body answers.
"""

from __future__ import annotations

import random
from fractions import Fraction as F

import numpy as np
import pytest
from flint import acb, acb_mat, arb, fmpq, fmpq_mat

from groebner.exact import precision
from mechanics.core.derivation.linearization import linearize_certified, potential_coefficients
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.geometry.parameters import HingedBody, Inertia, two_body_coefficients
from mechanics.core.numbers.intervals import fraction_of_arb, to_arb, to_fmpq
from mechanics.core.verdicts import inertia as I
from mechanics.core.verdicts import pencil as P
from mechanics.core.verdicts import stability as S
from mechanics.two_body.equilibria import solve_two_body
from mechanics.two_body.verdicts import two_body_chain

BODIES = (
    HingedBody(F(100), Inertia(F(30), F(40), F(50)), F(1)),
    HingedBody(F(10), Inertia(F(2), F(12), F(13)), F(-2)),
)


@pytest.fixture(scope="module")
def pencils():
    """The pencil at one point of each orbit of the example's answer (exact at signed permutations, else balls)."""
    answer = solve_two_body(two_body_coefficients(*BODIES))
    chain = two_body_chain(*BODIES)
    coeffs = potential_coefficients(chain)
    seen, out = set(), []
    for e in answer.equilibria:
        if e.point.orbit in seen:
            continue
        seen.add(e.point.orbit)
        Rs, _ = S.exact_or_given(coeffs, [ball_matrix(e.R1, e.radius1), ball_matrix(e.R2, e.radius2)])
        out.append(linearize_certified(chain, Rs))
    return out


def _blocks(pencils):
    for p in pencils:
        for idx in P.blocks(p.M, p.G, p.K):
            yield tuple(P.sub(X, idx) for X in (p.M, p.G, p.K))


def _same_ball(x: arb, y: arb) -> bool:
    return x.mid() == y.mid() and x.rad() == y.rad()


def _same_complex(x: acb, y: acb) -> bool:
    return _same_ball(x.real, y.real) and _same_ball(x.imag, y.imag)


def _plain_companion(M, G, K, ring):
    """[[0, I], [-M^-1 K, -M^-1 G]], filled entry by entry."""
    n = len(M)
    if ring is fmpq_mat:
        q = lambda X: fmpq_mat([[to_fmpq(x) for x in row] for row in X])  # noqa: E731
        Mi = q(M).inv()
        B, C = -(Mi * q(K)), -(Mi * q(G))
    else:
        from flint import arb_mat

        b = lambda X: arb_mat([[to_arb(x) for x in row] for row in X])  # noqa: E731
        B, C = -b(M).solve(b(K)), -b(M).solve(b(G))
    A = ring(2 * n, 2 * n)
    for i in range(n):
        A[i, n + i] = 1
        for j in range(n):
            A[n + i, j], A[n + i, n + j] = B[i, j], C[i, j]
    return A


def test_companions_are_the_plain_ones(pencils):
    exact = balls = 0
    for m, g, k in _blocks(pencils):
        if P.all_exact(m, g, k):
            exact += 1
            assert P.companion_exact(m, g, k) == _plain_companion(m, g, k, fmpq_mat)
        else:
            balls += 1
            with precision(53):
                A, B = P.companion_ball(m, g, k), _plain_companion(m, g, k, acb_mat)
            assert all(_same_complex(x, y) for x, y in zip(A.entries(), B.entries(), strict=True))
    assert exact and balls


def test_a_squarefree_characteristic_polynomial_is_the_minimal_one(pencils):
    """The minimal polynomial is skipped when chi is squarefree: every factor then has Jordan size 1."""
    squarefree = 0
    for m, g, k in _blocks(pencils):
        if not P.all_exact(m, g, k):
            continue
        A = P.companion_exact(m, g, k)
        chi = A.charpoly()
        _, factors = chi.factor()
        if all(e == 1 for _, e in factors):
            squarefree += 1
            assert A.minpoly() == chi
            assert all(P._multiplicity(f, A.minpoly()) == 1 for f, _ in factors)
    assert squarefree


def test_a_block_decided_again_is_decided_alike(pencils):
    """exact_spectrum keeps what it decided; the kept answer is the one a fresh computation gives."""
    for m, g, k in _blocks(pencils):
        if P.all_exact(m, g, k):
            kept = P.exact_spectrum(m, g, k)
            fresh = P._exact_spectrum.__wrapped__(P._exact_key(m), P._exact_key(g), P._exact_key(k))
            assert kept == fresh
            assert [str(e.imag_ball) for e in kept.eigenvalues] == [
                str(e.imag_ball) for e in fresh.eigenvalues
            ]
            ints = [[int(x) if x.denominator == 1 else x for x in row] for row in m]
            assert P.exact_spectrum(ints, g, k) == kept  # ints and Fractions of one value are one key


def test_exact_complex_is_each_double_exactly():
    rng = np.random.default_rng(1)
    X = rng.normal(size=(6, 6)) + 1j * rng.normal(size=(6, 6))
    X[0, 0], X[1, 1] = -0.0 + 0j, 1e-300 - 1e300j
    for prec in (30, 53, 128):
        with precision(prec):
            got = P._exact_complex(X)
        assert all(
            x.real == arb(float(z.real))
            and x.imag == arb(float(z.imag))
            and x.real.rad() == 0 == x.imag.rad()
            for x, z in zip(got.entries(), X.ravel(), strict=True)
        )
    assert P._exact_complex(np.eye(2)).entries() == [1, 0, 0, 1]


def test_near_integers_are_their_nearest_simple_rationals():
    """The continued fraction is skipped for a midpoint within NEAR of an integer: it would find that integer."""
    rng = random.Random(3)
    values = [
        0.0,
        1.0,
        -1.0,
        2.0**-45,
        1 - 2.0**-45,
        -7 + 2.0**-41,
        3 + 2.0**-39,
        0.5,
        1 / 3,
        2.0**19 + 2.0**-21,
    ]
    values += [rng.choice([-1, 0, 1]) + rng.uniform(-1, 1) * 2.0 ** rng.randint(-60, -30) for _ in range(300)]
    for v in values:
        for rad in (0.0, 1e-15, 1e-9):
            x = arb(v, rad)
            plain = fraction_of_arb(x).limit_denominator(S.MAX_DENOMINATOR)
            quick = S._near_integer(x)
            assert quick is None or quick == plain, v
            assert S._simple_rational(x) == (plain if x.contains(arb(to_fmpq(plain))) else None)
    assert S._near_integer(arb(1 - 2.0**-45)) == 1 and S._near_integer(arb(0.5)) is None


def test_hessian_enclosures_are_the_plain_ones(pencils):
    """Weyl's and Ostrowski's sums skip x - 0 off the diagonal: the same balls, so the same enclosures."""

    def plain(H):
        n = len(H)
        Hf = np.array([[float(x.mid()) if isinstance(x, arb) else float(x) for x in row] for row in H])
        lam, Q = np.linalg.eigh((Hf + Hf.T) / 2)
        from flint import arb_mat

        Qa = arb_mat([[float(Q[i, j]) for j in range(n)] for i in range(n)])
        Hp = Qa.transpose() * arb_mat([[to_arb(x) for x in row] for row in H]) * Qa
        Fp = Qa.transpose() * Qa
        e2, f2 = arb(0), arb(0)
        for i in range(n):
            for j in range(n):
                d = Hp[i, j] - (arb(float(lam[i])) if i == j else 0)
                e2 += d * d
                h = Fp[i, j] - (1 if i == j else 0)
                f2 += h * h
        return e2, f2

    for p in pencils:
        got = I.eigenvalue_enclosures(p.K)
        e2, f2 = plain(p.K)
        e, f = e2.upper().sqrt(), f2.upper().sqrt()
        t = 1 + f.union(-f)
        lam = np.linalg.eigh(
            (lambda Hf: (Hf + Hf.T) / 2)(np.array([[I._float(x) for x in row] for row in p.K]))
        )[0]
        assert got == tuple(I._outward((arb(float(lam[k])) + e.union(-e)) / t) for k in range(len(p.K)))
        if P.all_exact(p.K):
            m = fmpq_mat([[fmpq(F(x).numerator, F(x).denominator) for x in row] for row in p.K])
            c = [F(int(q.p), int(q.q)) for q in m.charpoly().coeffs()]
            zero = next(i for i, v in enumerate(c) if v != 0)
            signs = [v > 0 for v in c[zero:] if v != 0]
            positive = sum(1 for a, b in zip(signs, signs[1:]) if a != b)
            assert I.exact_inertia(p.K) == (len(p.K) - positive - zero, zero, positive)


def test_pencil_rows_are_copied_not_shared():
    """judge copies the pencil it keeps: a caller's matrices are never the verdict's."""
    M = [[F(1), F(0)], [F(0), F(2)]]
    rows = S._exact_rows(M, ())
    assert rows == M and rows is not M and all(a is not b for a, b in zip(rows, M))
    assert S._exact_rows([[1.5, True], [0, arb(2)]], ()) == [[F(3, 2), F(1)], [0, arb(2)]]
    assert S._exact_rows(M, (0,)) == [[F(2)]]

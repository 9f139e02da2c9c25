"""Each piece of groebner on its own (in the manner of sympy's polys/tests): bases, standard monomials, normal forms,
the zero-pattern split, sign groups, Krawczyk, the fraction-free determinant, lifting, and the invariants."""

from __future__ import annotations

import random
from fractions import Fraction as F
from itertools import product

import flint
import hypothesis.strategies as st
import numpy as np
import pytest
import sympy
from hypothesis import given, settings

from groebner.basis import groebner_basis
from groebner.certify import CertifiedPoint, krawczyk, meeting_pairs, pairwise_disjoint
from groebner.decompose import split
from groebner.evaluate import CompiledSystem, derivative
from groebner.exact import multiplication_matrix, solve_zero_dimensional
from groebner.invariants import InvariantViolated, check
from groebner.linear import bareiss_det
from groebner.quotient import f2_rref, lift, quotient, sign_symmetries
from groebner.solver import Solutions
from groebner.symmetry import SignGroup, is_symmetry
from groebner.system import Polynomial, System

x, y, z = sympy.symbols("x y z")


def _sys(eqs, gens=(x, y)):
    return System.from_sympy(eqs, list(gens))


# bases, standard monomials, normal forms -------------------------------------------------------


def test_unit_ideal_and_dimension():
    assert groebner_basis(_sys([x - 1, x - 2])).is_unit
    assert groebner_basis(_sys([x * y])).dimension() == 1
    assert groebner_basis(_sys([x**2 - 1, y**3 - 2])).dimension() == 0


@settings(max_examples=30, deadline=None)
@given(a=st.integers(1, 5), b=st.integers(1, 5), c=st.integers(-7, 7))
def test_standard_monomials_count_the_solutions(a, b, c):
    """x^a = 2, y^b = x + c: a b solutions with multiplicity (Bezout, a triangular system), so a b standard monomials."""
    gb = groebner_basis(_sys([x**a - 2, y**b - x - c]))
    std = gb.standard_monomials()
    assert len(std) == a * b
    assert std[0] == (0, 0) and all(sum(m) <= a + b for m in std)


def test_normal_form_is_exact():
    """Modulo x^2 - 2: x^3 = 2 x and x^4 = 4."""
    gb = groebner_basis(_sys([x**2 - 2, y - 1]))
    assert gb.normal_form((3, 0)) == {(1, 0): F(2)}
    assert gb.normal_form((4, 2)) == {(0, 0): F(4)}


def test_multiplication_matrix_has_the_solutions_as_eigenvalues():
    """Stickelberger: the eigenvalues of M_x on Q[x, y]/I are the x-coordinates of the solutions."""
    gb = groebner_basis(_sys([x**2 - 3 * x + 2, y - x]))
    M = multiplication_matrix(gb, gb.standard_monomials(), {(1, 0): 1})
    chi = M.charpoly()
    assert chi == flint.fmpq_poly([2, -3, 1])


# derivatives and Krawczyk ---------------------------------------------------------------------


def test_derivative():
    f = _sys([x**3 * y - 2 * y]).equations[0]
    assert derivative(f, 0) == _sys([3 * x**2 * y]).equations[0]
    assert derivative(f, 1) == _sys([x**3 - 2]).equations[0]


@settings(max_examples=30, deadline=None)
@given(r=st.integers(1, 9), s=st.integers(-4, 4))
def test_krawczyk_certifies_a_box_round_a_known_root(r, s):
    """x^2 = r, y = x + s: the root (sqrt r, sqrt r + s) is certified in a small box; a box off it is not."""
    c = CompiledSystem.of(_sys([x**2 - r, y - x - s]))
    root = np.array([np.sqrt(r), np.sqrt(r) + s])
    p = krawczyk(c, root, 1e-8)
    assert p is not None and all(abs(m - v) <= 1e-8 for m, v in zip(p.midpoint, root))
    assert krawczyk(c, root + 0.5, 1e-8) is None


def test_pairwise_disjoint():
    a = CertifiedPoint((1.0, 2.0), (1e-9, 1e-9), True)
    b = CertifiedPoint((1.0 + 1e-8, 2.0), (1e-9, 1e-9), True)
    c = CertifiedPoint((1.0 + 1e-10, 2.0), (1e-9, 1e-9), True)
    assert pairwise_disjoint([a, b]) and not pairwise_disjoint([a, c])


def _meet(p: CertifiedPoint, q: CertifiedPoint) -> bool:
    """Every pair compared, each radius widened by 1e-300 as meeting_pairs widens it (so boxes of radius 0 one
    subnormal apart, (0, 0) and (5e-324 + 5e-324 i, 0), meet: the conservative side)."""
    return all(
        abs(a.real - b.real) <= (r + 1e-300) + (s + 1e-300)
        and abs(a.imag - b.imag) <= (r + 1e-300) + (s + 1e-300)
        for a, b, r, s in zip(p.midpoint, q.midpoint, p.radius, q.radius)
    )


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6)), min_size=1, max_size=4),
    st.lists(
        st.tuples(st.integers(0, 3), st.floats(-1e-6, 1e-6), st.floats(0, 1e-6), st.booleans()),
        min_size=2,
        max_size=30,
    ),
)
def test_pairwise_disjoint_is_every_pair_compared(centres, members):
    """The windowed search (one binary search per box) against comparing every pair: clusters of boxes around a few
    centres, up to 1e6 in size, moved and sized by up to 1e-6, so that some meet and the floating projections round."""
    points = []
    for k, shift, radius, conj in members:
        x, y = centres[k % len(centres)]
        z = complex(x + shift, y - shift if conj else y + shift)
        points.append(CertifiedPoint((z, complex(y, x)), (radius, radius), False))
    pairs = {(i, j) for i, p in enumerate(points) for j, q in enumerate(points) if i < j and _meet(p, q)}
    assert pairwise_disjoint(points) == (not pairs)
    assert {tuple(sorted(ij)) for ij in meeting_pairs(points)} == pairs


# zero patterns, sign groups, quotients ---------------------------------------------------------


def test_split_by_zero_pattern():
    """x (x^2 + y^2 - 1) = y (x^2 + y^2 - 1) = 0: the origin (finite branch) and the circle (dimension 1)."""
    branches, finished = split(_sys([x * (x**2 + y**2 - 1), y * (x**2 + y**2 - 1)]))
    assert finished
    dims = sorted(b.dimension for b in branches)
    assert dims[0] == 0 and dims[-1] == 1


def test_sign_group_is_generated_and_checked():
    s = _sys([x**2 + y**2 - 1, x * y - z**2], (x, y, z))
    assert is_symmetry(s, (-1, -1, 1)) and is_symmetry(s, (1, 1, -1)) and not is_symmetry(s, (-1, 1, 1))
    G = SignGroup.generated_by(s, [(-1, -1, 1), (1, 1, -1)])
    assert G.order == 4
    with pytest.raises(ValueError):
        SignGroup.generated_by(s, [(-1, 1, 1)])


@settings(max_examples=30, deadline=None)
@given(rows=st.lists(st.lists(st.integers(0, 1), min_size=5, max_size=5), min_size=1, max_size=5))
def test_f2_kernel_is_the_group_of_every_sign_vector_that_keeps_parity(rows):
    """The F2 kernel agrees with brute force over all 32 sign vectors."""
    from groebner.quotient import f2_kernel

    basis = f2_kernel(rows, 5)
    span = {
        tuple(sum(c * v[j] for c, v in zip(coeffs, basis)) % 2 for j in range(5))
        for coeffs in product((0, 1), repeat=len(basis))
    }
    brute = {
        v for v in product((0, 1), repeat=5) if all(sum(a * b for a, b in zip(r, v)) % 2 == 0 for r in rows)
    }
    assert span == brute
    R, piv = f2_rref(rows, 5)
    assert len(R) == len(piv) == 5 - len(basis)


def test_quotient_and_lift_give_back_every_solution():
    """x^2 y^2 = 4, x^2 + y^2 = 5 on the torus: 8 solutions, one quotient point per sign orbit of 4."""
    s = _sys([x**2 * y**2 - 4, x**2 + y**2 - 5])
    group = sign_symmetries(s)
    Q = quotient(s, (), (), group)
    assert Q.order == 4
    sol = solve_zero_dimensional(Q.system, nvars=Q.base.nvars)
    points = [p for qp in sol.points for p in lift(Q, qp)]
    got = sorted((round(float(p.values[0].real), 9), round(float(p.values[1].real), 9)) for p in points)
    want = sorted((a, b) for a in (-2, -1, 1, 2) for b in (-2, -1, 1, 2) if a * a + b * b == 5)
    assert got == [(float(a), float(b)) for a, b in want]


# fraction-free determinant ---------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(st.lists(st.integers(-9, 9), min_size=9, max_size=9))
def test_bareiss_det_agrees_with_sympy(entries):
    ctx = flint.fmpq_mpoly_ctx.get(("u",), "degrevlex")
    u = ctx.gens()[0]
    M = [[u * entries[3 * i + j] + int(i == j) for j in range(3)] for i in range(3)]
    d = bareiss_det(M)
    U = sympy.Symbol("u")
    expected = sympy.Matrix(3, 3, lambda i, j: U * entries[3 * i + j] + int(i == j)).det()
    assert sympy.expand(sympy.sympify(str(d).replace("^", "**"), locals={"u": U}) - expected) == 0


# invariants ------------------------------------------------------------------------------------


def test_invariants_refuse_a_duplicate_and_an_excess():
    a = CertifiedPoint((1.0,), (1e-15,), True, multiplicity=1)
    twice = Solutions(("x",), (a, a), 2, True)
    with pytest.raises(InvariantViolated):
        check(twice, None)
    b = CertifiedPoint((2.0,), (1e-15,), True, multiplicity=2)
    excess = Solutions(("x",), (a, b), 2, True)
    with pytest.raises(InvariantViolated):
        check(excess, None)
    check(Solutions(("x",), (a, CertifiedPoint((2.0,), (1e-15,), True, multiplicity=1)), 2, True), None)


def test_exact_solve_of_random_triangular_systems_is_complete():
    """x^2 = p, y^2 = x + q with random rationals: 4 solutions (distinct unless x + q = 0), each ball tight."""
    rng = random.Random(3)
    for _ in range(10):
        p, q = F(rng.randint(1, 30), rng.randint(1, 7)), F(rng.randint(-20, 20), rng.randint(1, 7))
        sol = solve_zero_dimensional(
            _sys(
                [
                    x**2 - sympy.Rational(p.numerator, p.denominator),
                    y**2 - x - sympy.Rational(q.numerator, q.denominator),
                ]
            )
        )
        assert sol.degree == 4 and sum(pt.multiplicity for pt in sol.points) == 4
        for pt in sol.points:
            xv, yv = pt.values
            assert (xv * xv - flint.fmpq(p.numerator, p.denominator)).contains(0)
            assert (yv * yv - xv - flint.fmpq(q.numerator, q.denominator)).contains(0)


def test_polynomial_terms_are_canonical():
    f = Polynomial.from_terms({(1, 0): F(2), (0, 1): F(0), (0, 0): F(-1)})
    assert f.terms == (((0, 0), F(-1)), ((1, 0), F(2))) and f.degree() == 1


def test_coordinates_that_vanish_are_exact_zeros():
    """x (x - 1) = 0, y^2 = x + 1: at x = 0 the ball of x is exactly 0 (gcd(chi, r_x) decides), elsewhere not."""
    sol = solve_zero_dimensional(_sys([x * (x - 1), y**2 - x - 1]))
    zero_x = [p for p in sol.points if p.values[0] == 0]
    assert len(zero_x) == 2 and all(p.values[0].rad() == 0 for p in zero_x)
    assert all(not p.values[0].contains(0) for p in sol.points if p not in zero_x)


def test_clustered_solutions_are_solved_exactly_when_the_numerics_fail():
    """(x - 1)^2 (x - 2) = 0, y = x: a double root. The answer is complete, the double root listed once, with
    multiplicity 2 (the whole ideal's exact representation), never two meeting boxes."""
    from groebner.solver import solve

    r = solve(_sys([(x - 1) ** 2 * (x - 2), y - x]))
    assert r.complete and r.degree == 3
    assert sorted((round(p.values[0].real, 9), p.multiplicity) for p in r.points) == [(1.0, 2), (2.0, 1)]

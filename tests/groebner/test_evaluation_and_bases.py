"""Engine pieces made cheaper for the atlas: ball evaluation from precompiled terms, standard monomials degree by degree,
groebner.strata.inconsistent."""

from __future__ import annotations

from fractions import Fraction as F

import flint
import hypothesis.strategies as st
import pytest
import sympy
from hypothesis import given, settings

from groebner.basis import QuotientTooLarge
from groebner.evaluate import CompiledSystem, ball_terms, derivative, terms_value
from groebner.exact import precision
from groebner.strata import inconsistent
from groebner.system import Polynomial, System

NVARS = 3
rationals = st.builds(
    lambda n, k: F(n, 2**k), st.integers(-40, 40), st.integers(0, 3)
)  # dyadic: exact as balls
monomials = st.tuples(*[st.integers(0, 3)] * NVARS)
polynomials = st.dictionaries(monomials, rationals.filter(lambda c: c != 0), max_size=6).map(
    Polynomial.from_terms
)
points = st.tuples(*[rationals] * NVARS)
EXACT_BITS = 256
"""Enough for every value here to be exact (|value| < 2^80, denominators 2^27): balls at exact points stay points."""


def _exact(f: Polynomial, x) -> F:
    total = F(0)
    for m, c in f.terms:
        t = c
        for xi, e in zip(x, m):
            t *= xi**e
        total += t
    return total


def _acb(q: F, radius: float) -> flint.acb:
    return flint.acb(flint.arb(flint.fmpq(q.numerator, q.denominator), radius))


@settings(max_examples=150, deadline=None)
@given(polynomials, points, st.sampled_from([0.0, 1e-20, 1e-3]))
def test_terms_value_holds_the_exact_value(f, x, radius):
    """At balls around a rational point the value's ball holds the exact value; at exact balls it is that value."""
    with precision(EXACT_BITS):
        value = terms_value(ball_terms(f), [_acb(q, radius) for q in x], flint.acb(0))
        exact = _exact(f, x)
        assert value.contains(flint.fmpq(exact.numerator, exact.denominator))
        if radius == 0:
            assert value == flint.acb(flint.fmpq(exact.numerator, exact.denominator))


def test_ball_terms_factors_repeat_the_exponents():
    f = Polynomial.from_terms({(2, 0, 1): F(3, 2), (0, 1, 0): F(-1)})
    assert [(c, i) for c, i in ball_terms(f)] == [(flint.fmpq(-1), (1,)), (flint.fmpq(3, 2), (0, 0, 2))]
    assert ball_terms(Polynomial.from_terms({})) == ()


@settings(max_examples=40, deadline=None)
@given(st.lists(polynomials, min_size=1, max_size=3), points)
def test_compiled_jacobian_ball_is_the_derivatives_value(fs, x):
    """jacobian_ball (precompiled, cached on the CompiledSystem) agrees with the exact derivatives, twice."""
    compiled = CompiledSystem.of(System(("x", "y", "z"), tuple(fs)))
    with precision(EXACT_BITS):
        balls = [_acb(q, 0.0) for q in x]
        for _ in range(2):
            J = compiled.jacobian_ball(balls, flint.acb(0))
            V = compiled.value_ball(balls, flint.acb(0))
            for f, row, v in zip(fs, J, V):
                assert v == flint.acb(flint.fmpq(_exact(f, x).numerator, _exact(f, x).denominator))
                for i, entry in enumerate(row):
                    d = _exact(derivative(f, i), x)
                    assert entry == flint.acb(flint.fmpq(d.numerator, d.denominator))


def test_inconsistent_is_one_in_the_ideal():
    x, y = sympy.symbols("x y")
    assert inconsistent(System.from_sympy([x * y - 1, x**2 - y, x], [x, y]))
    assert inconsistent(System.from_sympy([x - 1, x - 2], [x, y]))
    assert not inconsistent(System.from_sympy([x * y - 1, x**2 - y], [x, y]))  # x^3 = 1
    assert not inconsistent(System.from_sympy([x**2 * y], [x, y]))  # solutions with a zero coordinate count


@settings(max_examples=120, deadline=None)
@given(
    st.lists(st.integers(1, 4), min_size=1, max_size=3),
    st.lists(st.lists(st.integers(0, 3), min_size=3, max_size=3), max_size=5),
)
def test_standard_monomials_are_those_no_leading_monomial_divides(powers, others):
    """A monomial ideal (x_i^a_i, and some other monomials): the standard monomials found degree by degree are
    exactly the monomials (below the pure powers) that no generator divides, sorted by degree then exponents."""
    from itertools import product

    from groebner.basis import _SLACK, GroebnerBasis
    from groebner.system import flint_context

    n = len(powers)
    names = tuple(f"x{i}" for i in range(n))
    ctx = flint_context(names + (_SLACK,))
    gens = [tuple(a if j == i else 0 for j in range(n)) for i, a in enumerate(powers)]
    gens += [tuple(m[:n]) for m in others if any(m[:n])]
    gb = GroebnerBasis(names, tuple(ctx.from_dict({g + (0,): 1}) for g in gens), ctx)
    divides = lambda g, m: all(a <= b for a, b in zip(g, m))  # noqa: E731
    expected = [m for m in product(*[range(a) for a in powers]) if not any(divides(g, m) for g in gens)]
    assert gb.standard_monomials() == sorted(expected, key=lambda m: (sum(m), m))
    assert len(gb.standard_monomials(limit=len(expected))) == len(expected)
    if len(expected) > 1:
        with pytest.raises(QuotientTooLarge):
            gb.standard_monomials(limit=0)


def test_standard_monomials_of_the_unit_ideal_are_none():
    x, y = sympy.symbols("x y")
    from groebner.basis import groebner_basis

    assert groebner_basis(System.from_sympy([x - 1, x - 2], [x, y])).standard_monomials() == []

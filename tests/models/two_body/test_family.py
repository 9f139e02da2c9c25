"""The two-body family's eliminants (mechanics.two_body.family): what they rule out is empty, answers unchanged."""

from __future__ import annotations

import random
from fractions import Fraction as F
from functools import cache

import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from groebner import solve
from groebner.parametric import eliminants
from groebner.strata import sign_symmetries, solve_stratum
from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.two_body.family import emptiness, family_point, parameter_values, two_body_family
from mechanics.two_body.system import COLUMN_PAIRS, SIGN_GENERATORS, two_body_system

nonzero = st.fractions(min_value=-40, max_value=40, max_denominator=12).filter(lambda v: v != 0)
near_one = st.sampled_from([F(1), F(-1), F(1001, 1000), F(-999, 1000), F(1, 2), F(2), F(-2)])


def test_the_family_at_a_point_is_the_system():
    for m in [(F(3, 10), F(-7, 10), F(1, 2), F(17, 10)), (F(1), F(-1), F(2), F(1, 2))]:
        c = dimensionless_coefficients(*m)
        assert two_body_family().at(parameter_values(c)) == two_body_system(c)


def test_most_strata_of_a_generic_point_are_proven_empty():
    c = dimensionless_coefficients(F(7, 3), F(-5, 4), F(9, 2), F(-11, 6))
    assert len(family_point(c).empty_strata(two_body_system(c))) >= 30
    assert len(emptiness().eliminants) >= 30


@given(
    st.tuples(
        st.one_of(nonzero, near_one), st.one_of(nonzero, near_one), nonzero, st.one_of(nonzero, near_one)
    )
)
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_every_stratum_ruled_out_is_empty(m):
    """Solved anyway, each stratum the eliminants rule out has no point (generic and bifurcation points alike)."""
    c = dimensionless_coefficients(*m)
    system = two_body_system(c)
    group = sign_symmetries(system, COLUMN_PAIRS)
    for zero in sorted(family_point(c).empty_strata(system)):
        stratum = solve_stratum(system, zero, random.Random(3), COLUMN_PAIRS, group)
        assert not stratum.points and stratum.dimension == 0, zero


def test_answers_are_the_same_without_the_eliminants():
    for m in [(F(23, 12), F(-15, 2), F(-11, 2), F(31, 4)), (F(1), F(5, 3), F(-3, 5), F(7, 4))]:
        c = dimensionless_coefficients(*m)
        system = two_body_system(c)
        kw = dict(symmetries=list(SIGN_GENERATORS), pairs=COLUMN_PAIRS)
        a, b = solve(system, family=family_point(c), **kw), solve(system, **kw)
        key = lambda p: [(v.real, v.imag) for v in p.midpoint]  # noqa: E731
        assert sorted(map(key, a.points)) == sorted(map(key, b.points))
        assert (a.complete, a.degree, a.complex_count) == (b.complete, b.degree, b.complex_count)


@cache
def _complete_eliminants(zero: tuple[int, ...]) -> tuple:
    """The parameters' part of a complete lex basis of J_S, as sympy polynomials: a Groebner basis of J_S ∩ Q[p]."""
    return tuple(_as_sympy(g) for g in eliminants(two_body_family(), zero))


def _as_sympy(g):
    p = sympy.symbols(two_body_family().parameters)
    return sum(
        sympy.Rational(c.numerator, c.denominator) * sympy.Mul(*(s**e for s, e in zip(p, m)))
        for m, c in g.terms
    )


@given(st.integers(250, 1200), st.integers(30, 500), st.integers(200, 2000))
@settings(max_examples=10, deadline=None)
def test_a_stopped_basis_gives_eliminants_of_the_ideal(ideal, length, bits):
    """eliminants stopped at limits (groebner.parametric, as the family learns them) give polynomials of J_S ∩ Q[p]:
    each reduces to 0 by the complete lex basis' part in the parameters (the Elimination Theorem). For the pattern
    (3, 9) the complete basis takes 0.7 s, and runs stopped at these limits find 2 or 3 eliminants."""
    complete = _complete_eliminants((3, 9))
    found = eliminants(two_body_family(), (3, 9), (ideal, length, bits))
    for g in found:
        _, remainder = sympy.reduced(
            _as_sympy(g), complete, *sympy.symbols(two_body_family().parameters), order="lex"
        )
        assert remainder == 0, g


def test_stopped_bases_find_eliminants():
    """The test above is not empty: a run stopped early still finds eliminants, and none is a mere multiple of 1."""
    found = eliminants(two_body_family(), (3, 9), (300, 50, 500))
    assert found and all(g.terms and any(any(m) for m, _ in g.terms) for g in found)

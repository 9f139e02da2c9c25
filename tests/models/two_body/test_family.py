"""The two-body family's eliminants (mechanics.two_body.family): what they rule out is empty, answers unchanged."""

from __future__ import annotations

import random
from fractions import Fraction as F

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from groebner import solve
from groebner.strata import sign_symmetries, solve_stratum
from mechanics.core.parameters import dimensionless_coefficients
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

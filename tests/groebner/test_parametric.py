"""groebner.parametric: eliminants prove strata empty for a whole family, and nothing else."""

from __future__ import annotations

import random
from fractions import Fraction as F

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from groebner import solve
from groebner.parametric import Emptiness, ParameterPoint, ParametricSystem, eliminants
from groebner.strata import solve_stratum, zero_patterns
from groebner.system import Polynomial


def poly(terms: dict) -> Polynomial:
    return Polynomial.from_terms({m: F(c) for m, c in terms.items()})


# x y = p, x + y = q in (x, y; p, q): x = 0 needs p = 0; both nonzero needs p != 0 or ... (nothing)
FAMILY = ParametricSystem(
    ("x", "y"),
    ("p", "q"),
    (poly({(1, 1, 0, 0): 1, (0, 0, 1, 0): -1}), poly({(1, 0, 0, 0): 1, (0, 1, 0, 0): 1, (0, 0, 0, 1): -1})),
)


def test_eliminants_of_a_stratum_are_the_conditions_on_the_parameters():
    (g,) = eliminants(FAMILY, (0,))  # x = 0: then p = x y = 0
    assert g.terms == (((1, 0), F(1)),)
    assert (
        eliminants(FAMILY, ()) == ()
    )  # both nonzero: possible for every (p, q) with p != 0 ... no eliminant
    both = eliminants(FAMILY, (0, 1))  # x = y = 0: p = q = 0
    assert sorted(g.terms for g in both) == [(((0, 1), F(1)),), (((1, 0), F(1)),)]


@given(
    st.fractions(min_value=-5, max_value=5, max_denominator=7),
    st.fractions(min_value=-5, max_value=5, max_denominator=7),
)
@settings(max_examples=30, deadline=None)
def test_a_stratum_proven_empty_has_no_solution(p, q):
    emptiness = Emptiness.learned(FAMILY, [(0,), (1,), (0, 1), ()])
    point = ParameterPoint(emptiness, (p, q))
    system = FAMILY.at(point.values)
    proven = point.empty_strata(system)
    for zero in zero_patterns(system):
        stratum = solve_stratum(system, zero, random.Random(1))
        if zero in proven:
            assert not stratum.points and stratum.dimension == 0
    # and the answer is the same with and without the eliminants
    with_family = solve(system, pairs=(), family=point)
    without = solve(system, pairs=())
    key = lambda x: [(v.real, v.imag) for v in x.midpoint]  # noqa: E731
    assert sorted(map(key, with_family.points)) == sorted(map(key, without.points))
    assert with_family.complete == without.complete


def test_a_point_of_another_system_is_refused():
    point = ParameterPoint(Emptiness.learned(FAMILY, [(0,)]), (F(1), F(2)))
    other = ParametricSystem(FAMILY.variables, FAMILY.parameters, FAMILY.equations[:1]).at(point.values)
    with pytest.raises(ValueError):
        point.empty_strata(other)


def test_emptiness_round_trips_through_its_dict():
    e = Emptiness.learned(FAMILY, [(0,), (1,), (0, 1)])
    assert Emptiness.from_dict(e.to_dict()) == e

"""The generic solver on systems whose solutions we know independently."""

from itertools import product

import numpy as np
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from groebner import System, solve

x, y, z = sympy.symbols("x y z")


def test_circle_and_line():
    r = solve(System.from_sympy([x**2 + y**2 - 1, x - y], [x, y]))
    assert r.complete and r.degree == 2
    vals = sorted(p.values for p in r.real)
    h = 1 / np.sqrt(2)
    assert np.allclose(vals, [(-h, -h), (h, h)])
    for p in r.real:
        assert max(p.radius) < 1e-6


def test_complex_solutions_are_certified_non_real():
    r = solve(System.from_sympy([x**2 + 1, y - x], [x, y]))
    assert r.complete and r.degree == 2 and len(r.real) == 0
    assert all(p.is_real_excluded() for p in r.points)


def test_inconsistent_system_has_no_solution_and_is_complete():
    r = solve(System.from_sympy([x**2 + y**2 - 1, x**2 + y**2 - 4], [x, y]))
    assert r.degree == 0 and r.complete and not r.points


def test_positive_dimensional_is_reported_not_failed():
    r = solve(System.from_sympy([x * (x**2 + y**2 - 1), y * (x**2 + y**2 - 1)], [x, y]))
    assert not r.complete
    assert r.components and r.components[0].dimension == 1


def test_double_root_is_listed_once_with_its_multiplicity():
    """Issue 12: a solution of multiplicity k is one cluster with multiplicity k; complete means they add to deg I."""
    r = solve(System.from_sympy([(x - 1) ** 2, y - 2], [x, y]))
    assert r.degree == 2 and r.complete
    assert [(p.values, p.multiplicity) for p in r.points] == [((1.0, 2.0), 2)]


roots = st.lists(
    st.fractions(min_value=-5, max_value=5, max_denominator=7), min_size=1, max_size=3, unique=True
)


@settings(max_examples=25, deadline=None)
@given(roots, roots, roots)
def test_product_systems_find_every_rational_root(rx, ry, rz):
    """prod(x - r) = 0 etc. with a linear coupling: the solutions are known exactly."""
    f = sympy.prod([x - sympy.Rational(r.numerator, r.denominator) for r in rx])
    g = sympy.prod([y - sympy.Rational(r.numerator, r.denominator) for r in ry])
    h = sympy.prod([z - x - y - sympy.Rational(r.numerator, r.denominator) for r in rz])
    res = solve(System.from_sympy([f, g, h], [x, y, z]))
    expect = sorted((float(a), float(b), float(a + b + c)) for a, b, c in product(rx, ry, rz))
    key = lambda v: tuple(round(c, 9) + 0.0 for c in v)
    got = sorted((p.values for p in res.real), key=key)
    assert res.complete and res.degree == len(expect)
    assert np.allclose(got, expect, atol=1e-9)
    for p, e in zip(sorted(res.real, key=lambda p: key(p.values)), expect):
        assert all(abs(v - w) <= r for v, w, r in zip(p.values, e, p.radius))


def test_rejects_a_non_symmetry():
    import pytest

    s = System.from_sympy([x**2 + y - 1, x - y], [x, y])
    with pytest.raises(ValueError):
        solve(s, symmetries=[(-1, 1)])

"""Pieces of the exact route that issue 29 added: the dimension's search, invariant coordinates, the torus system
with fewer saturating factors, and permutation symmetries (groebner.basis, quotient, strata, symmetry)."""

from __future__ import annotations

import itertools
import random
from fractions import Fraction as F

import sympy
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from groebner.basis import groebner_basis, largest_free_set
from groebner.exact import solve_zero_dimensional
from groebner.quotient import invariant_coordinates, lift, quotient, sign_symmetries
from groebner.strata import on_torus, quotient_points, renamed, renamed_pattern, solve_stratum
from groebner.symmetry import is_permutation_symmetry
from groebner.system import System, saturated
from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.two_body import COLUMN_PAIRS, two_body_system
from mechanics.two_body.system import MIRROR


def _brute_force(supports: frozenset[frozenset[int]], n: int) -> int:
    for size in range(n, -1, -1):
        for free in itertools.combinations(range(n), size):
            if not any(s <= frozenset(free) for s in supports):
                return size
    return 0


@settings(max_examples=200, deadline=None)
@given(
    st.integers(1, 9).flatmap(
        lambda n: st.tuples(st.just(n), st.sets(st.frozensets(st.integers(0, n - 1), min_size=1), max_size=8))
    )
)
def test_largest_free_set_is_the_largest_by_brute_force(case):
    n, supports = case
    assert largest_free_set(frozenset(supports), frozenset(range(n))) == _brute_force(frozenset(supports), n)


@settings(max_examples=5, deadline=None)
@given(st.integers(2, 30), st.integers(1, 9), st.integers(2, 30), st.integers(1, 9))
def test_invariant_coordinates_undo_the_lift(p, q, r, s):
    """Every point |H| lifts a quotient solution to has that solution as its invariant coordinates, where the
    stratum is finite and not empty: at (2, 2, 2, 1) (m1 = 1), (19, 7, 24, 8) (m2 = -n2, body 2 axisymmetric) or
    (2, 1, 2, 8) (m2 n2 = -1) it is not, and there is nothing to lift."""
    system = two_body_system(dimensionless_coefficients(F(p, q), F(-r, s), F(r + 1, s), F(p + 2, q)))
    group = sign_symmetries(system, COLUMN_PAIRS)
    Q = quotient(system, (2, 5), COLUMN_PAIRS, group)
    found = quotient_points(Q, random.Random(1))
    assume(not isinstance(found, int) and found[0])
    assert not isinstance(found, int)  # for the type checker: assumed above
    for point in found[0]:
        for x in lift(Q, point):
            y = invariant_coordinates(Q, x.values)
            assert all(a.overlaps(b) for a, b in zip(y, point.values[: Q.base.nvars]))


x, y, z = sympy.symbols("x y z")


@settings(max_examples=25, deadline=None)
@given(st.lists(st.integers(-4, 4), min_size=6, max_size=6))
def test_the_torus_system_has_the_saturated_degree(c):
    """Fewer saturating factors, the same quotient ring: deg and points as saturated(base)."""
    base = System.from_sympy(
        [x * y - c[0] - 1, (y - c[1]) * (z - c[2]) + c[3] * x, x**2 + z**2 - c[4] ** 2 - 1 - c[5] * y],
        [x, y, z],
    )
    full, lean = saturated(base), on_torus(base)
    if groebner_basis(full).dimension() != 0:
        assert groebner_basis(lean).dimension() == groebner_basis(full).dimension()
        return
    a, b = solve_zero_dimensional(full, nvars=3), solve_zero_dimensional(lean, nvars=3)
    assert a.degree == b.degree
    assert len(a.points) == len(b.points)
    for p in a.points:
        assert sum(all(u.overlaps(v) for u, v in zip(p.values, q.values)) for q in b.points) == 1


def test_the_mirror_renames_a_stratum_onto_its_image():
    c = dimensionless_coefficients(F(3), F(2, 5), F(-2, 5), F(-3))
    system = two_body_system(c)
    assert is_permutation_symmetry(system, MIRROR)
    assert not is_permutation_symmetry(
        two_body_system(dimensionless_coefficients(F(3), F(2, 5), F(-1, 5), F(-3))), MIRROR
    )
    group = sign_symmetries(system, COLUMN_PAIRS)
    rng = random.Random(1)
    source = solve_stratum(system, (2, 5), rng, COLUMN_PAIRS, group)
    image = solve_stratum(system, renamed_pattern((2, 5), MIRROR), rng, COLUMN_PAIRS, group)
    moved = renamed(source, MIRROR)
    assert (
        moved.zero == image.zero
        and moved.degree == image.degree
        and len(moved.points) == len(image.points) > 0
    )
    for p in moved.points:
        assert sum(all(u.overlaps(v) for u, v in zip(p.values, q.values)) for q in image.points) == 1

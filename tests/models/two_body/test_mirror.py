"""The mirror class m1 = -n2, m2 = -n1 (mechanics.two_body.system.MIRROR, issue 29): bodies that mirror each other.

There the solver renames strata and closures instead of computing them again; its answer must be the answer
computed without the mirror, mapped onto itself by the mirror, certified (groebner.invariants.check ran), and each
renamed stratum must hold what msolve finds on that stratum's own system.
"""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from msolve_oracle import msolve_binary, real_solutions

from groebner import solve
from groebner.quotient import invariant_coordinates, quotient, sign_symmetries
from groebner.strata import renamed_pattern, solve_by_strata
from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.two_body import COLUMN_PAIRS, SIGN_GENERATORS, VARIABLES, solve_two_body, two_body_system
from mechanics.two_body.family import family_point
from mechanics.two_body.system import MIRROR, permutation_symmetries


@st.composite
def ratios(draw) -> F:
    """A dimensionless parameter away from 0 and the bifurcation lines |m| = 1."""
    v = F(draw(st.integers(2, 40)), draw(st.integers(1, 12)))
    if v == 1:
        v = F(3, 2)
    return v if draw(st.booleans()) else -v


def double_family_mirror(a: F) -> tuple[F, F, F, F]:
    """m1 m2 = 1, n1 n2 = 1 and m1 = -n2 at once (the issue's (2, 1/2, -1/2, -2) is a = 2)."""
    return (a, 1 / a, -1 / a, -a)


def _real_points(answer) -> list[tuple[float, ...]]:
    return sorted(tuple(round(float(v.real), 9) + 0.0 for v in e.point.midpoint) for e in answer.equilibria)


def _families(answer) -> list[tuple]:
    return sorted((c.dimension, c.zero_variables, c.equations) for c in answer.families)


def _mirrored(point: tuple[float, ...]) -> tuple[float, ...]:
    out = [0.0] * len(point)
    for j, v in enumerate(point):
        out[MIRROR[j]] = v
    return tuple(out)


def test_the_mirror_is_a_symmetry_exactly_where_the_bodies_mirror_each_other():
    assert permutation_symmetries(dimensionless_coefficients(*double_family_mirror(F(2))))
    assert permutation_symmetries(dimensionless_coefficients(F(3), F(1, 5), F(-1, 5), F(-3)))
    assert not permutation_symmetries(dimensionless_coefficients(F(3), F(1, 3), F(-2, 5), F(-5, 2)))
    with pytest.raises(ValueError):  # not a symmetry: refused, not trusted
        solve(
            two_body_system(dimensionless_coefficients(F(3), F(1, 3), F(-2, 5), F(-5, 2))),
            permutations=[MIRROR],
        )


@settings(max_examples=1, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ratios())
def test_a_mirror_point_is_answered_as_without_the_mirror(a):
    """Same equilibria, families and counts with the mirror as without it; the answer maps onto itself."""
    c = dimensionless_coefficients(*double_family_mirror(a))
    ours = solve_two_body(c)
    plain = solve(
        two_body_system(c), symmetries=list(SIGN_GENERATORS), pairs=COLUMN_PAIRS, family=family_point(c)
    )  # the same route with no permutation (groebner.invariants.check ran on both)
    assert ours.method == plain.method == "strata"
    assert (ours.complex_count, ours.complete, ours.isolated_complete) == (
        plain.complex_count,
        plain.complete,
        plain.every_isolated_listed,
    )
    assert ours.isolated_complete  # every isolated equilibrium listed, proven
    assert _real_points(ours) == sorted(
        tuple(round(float(v.real), 9) + 0.0 for v in p.midpoint) for p in plain.real
    )
    assert _families(ours) == sorted((c.dimension, c.zero_variables, c.equations) for c in plain.components)
    points = _real_points(ours)
    assert sorted(_mirrored(p) for p in points) == points
    patterns = {c.zero_variables for c in ours.families}
    index = {v: i for i, v in enumerate(VARIABLES)}
    assert {
        tuple(VARIABLES[k] for k in renamed_pattern(tuple(index[v] for v in z), MIRROR)) for z in patterns
    } == (patterns)


@pytest.mark.skipif(msolve_binary() is None, reason="msolve oracle not installed (scripts/test installs it)")
@settings(max_examples=1, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ratios(), ratios())
def test_renamed_strata_agree_with_msolve(a, b):
    """Every finite stratum the mirror renamed, on a point without families (zero-dimensional) and on the double family
    point: msolve's real roots of that stratum's quotient system, one to one with the renamed points' invariant
    coordinates, and |H| points over each quotient point."""
    assume(
        abs(a) != abs(b) and a * b != 1
    )  # b = a: both bodies axisymmetric; a b = 1: the double family point
    for point in ((a, b, -b, -a), double_family_mirror(a)):
        c = dimensionless_coefficients(*point)
        system = two_body_system(c)
        group = sign_symmetries(system, COLUMN_PAIRS)
        empty = family_point(c).empty_strata(system)
        strata = solve_by_strata(system, pairs=COLUMN_PAIRS, permutations=[MIRROR], proven_empty=empty)
        seen: set[tuple[int, ...]] = set()
        checked = 0
        for s in strata:
            image = renamed_pattern(s.zero, MIRROR)
            seen.add(s.zero)
            if s.dimension > 0 or image not in seen or image == s.zero:
                continue  # solved, not renamed
            Q = quotient(system, s.zero, COLUMN_PAIRS, group)
            ours = [
                np.array([complex(v.mid()) for v in invariant_coordinates(Q, p.values)]) for p in s.points
            ]
            boxes, _ = real_solutions(Q.system, timeout=60)
            theirs = [np.array([(lo + hi) / 2 for lo, hi in box[: Q.base.nvars]]) for box in boxes]
            real = {tuple(np.round(v.real, 8)) for v in ours if np.abs(v.imag).max() < 1e-12}
            assert len(real) == len(theirs), s.zero
            for w in theirs:
                assert (
                    sum(1 for v in real if np.abs(np.array(v) - w).max() < 1e-6 * (1 + np.abs(w).max())) == 1
                )
            assert len(s.points) == Q.order * len({tuple(np.round(v, 8)) for v in ours})
            checked += 1
        assert checked > 0

"""The elimination route refines where ball arithmetic loses z (groebner.strata._substituted), and stays exact.

Near the bifurcations m1 = 1, n1 = 1 with rationals of many digits, w has |z| ~ 1e19 at the first target and the
balls of z = A_0(w)^-1 b_0(w) hold 0 by cancellation alone. There the eliminated system's points are refined (the
target squared) instead of solving the stratum again without elimination; each such stratum must still give what
the route without elimination gives: the same degree and the same points, ball for ball.
"""

from __future__ import annotations

import random
from fractions import Fraction as F

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import groebner.strata as strata
from groebner.exact import solve_zero_dimensional
from groebner.linear import eliminate_rows
from groebner.quotient import quotient, sign_symmetries
from groebner.stratified import TARGET
from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.two_body import COLUMN_PAIRS, two_body_system


def _near_bifurcations(digits: int, a: int, b: int, c: int) -> tuple[F, F, F, F]:
    """m1, m2 and n1 within 10^-digits of 1 (above, below, below), n2 = 5/7."""
    q = 10**digits + c
    return F(q + a, q), F(q - a - b, q), F(q - b, q), F(5, 7)


def _lost_at_first_target(Q, block, rows) -> bool:
    """Some point of the eliminated system has a z whose ball holds 0 (or A_0 not proven invertible) at 1e-30."""
    E = eliminate_rows(Q.base, block, rows)
    main = solve_zero_dimensional(E.system, nvars=len(E.keep), nonzero=True, target=TARGET)
    return any(strata._back(E, Q.base.nvars, p, main.bits) is None for p in main.points)


def _same_points(ours, theirs) -> bool:
    return len(ours) == len(theirs) and all(
        sum(1 for q in theirs if all(u.overlaps(v) for u, v in zip(p.values, q.values))) == 1 for p in ours
    )


COMPARED = 3
"""Refined strata compared with the route without elimination per point (it takes seconds on 60-digit rationals)."""


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(36, 59), st.integers(1, 9), st.integers(1, 9), st.integers(0, 999))
def test_refined_strata_are_the_strata_without_elimination(digits, a, b, c):
    system = two_body_system(dimensionless_coefficients(*_near_bifurcations(digits, a, b, c)))
    group = sign_symmetries(system, COLUMN_PAIRS)
    rng = random.Random(1)
    refined = 0
    for zero in strata.zero_patterns(system):
        Q = quotient(system, zero, COLUMN_PAIRS, group)
        block, rows = strata._elimination(Q, rng)
        if refined == COMPARED or block is None or rows is None or not _lost_at_first_target(Q, block, rows):
            continue
        refined += 1
        E = eliminate_rows(Q.base, block, rows)
        substituted = strata._substituted(E, Q.base.nvars, TARGET)
        assert substituted is not None, (
            f"{zero}: refining did not decide z, the route without elimination was taken"
        )
        by_rows = strata._points_by_rows(Q, block, rows, TARGET)
        plain = strata._plain(Q, TARGET)
        assert not isinstance(by_rows, int) and not isinstance(plain, int)
        assert by_rows[1] == plain[1], (zero, by_rows[1], plain[1])
        assert _same_points(by_rows[0], plain[0]), zero
    assert refined > 0, "no stratum needed refining: the point is not the kind this test is about"

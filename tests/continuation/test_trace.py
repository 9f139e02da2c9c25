"""The trace test (homotopy.trace): over a random line of a family of dense quadrics, the Bezout count of solutions
of a member (all 2^n, by a total-degree homotopy) gives a linear trace, and the same set with any one solution left
out does not."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from homotopy.monodromy import total_degree_roots
from homotopy.quadratic import Quadratic
from homotopy.trace import SEPARATION, TOLERANCE, Line, curve, lifted, trace_test

FEW = settings(max_examples=10, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
"""Derandomized: the test rests on path tracking, whose rare misses (none in 900 draws by hand, seeds 0-299 for
each n) are not what it tests; fixed examples keep the suite deterministic."""


def dense(n: int, rng: np.random.Generator) -> Quadratic:
    """n quadrics in n unknowns with every monomial and standard complex normal coefficients."""
    z = lambda *shape: rng.normal(size=shape) + 1j * rng.normal(size=shape)  # noqa: E731
    H = z(n, n, n)
    return Quadratic(z(n), z(n, n), H + H.transpose(0, 2, 1))


def line_and_roots(n: int, seed: int) -> tuple[Line, np.ndarray, np.random.Generator]:
    rng = np.random.default_rng(seed)
    line = Line(dense(n, rng), dense(n, rng))
    return line, total_degree_roots(line.F0, rng), rng


@FEW
@given(st.integers(min_value=1, max_value=3), st.integers(0, 2**31), st.data())
def test_every_solution_gives_a_linear_trace_and_one_left_out_does_not(n, seed, data):
    line, x0, rng = line_and_roots(n, seed)
    assume(len(x0) == 2**n)  # the total-degree run found them all (it does but on a set of measure zero)
    full = trace_test(line, x0, rng)
    assert full.passed and full.solutions == 2**n and full.residual <= TOLERANCE
    assert full.weakest >= SEPARATION * TOLERANCE  # each solution alone would have been missed visibly
    k = data.draw(st.integers(0, 2**n - 1))
    short = trace_test(line, np.delete(x0, k, axis=0), np.random.default_rng(seed + 1))
    assert not short.passed and short.residual > TOLERANCE


def test_the_curve_is_the_line_with_y_for_lambda_x():
    """C' (homotopy.trace.curve) vanishes at (x, lambda x, lambda) exactly when F0 + lambda Fv does at x."""
    rng = np.random.default_rng(3)
    line = Line(dense(3, rng), dense(3, rng))
    x, lam = rng.normal(size=(4, 3)) + 1j * rng.normal(size=(4, 3)), 0.7 - 0.4j
    c, L, H = curve(line)
    z = lifted(x, lam)
    values = c + z @ L.T + 0.5 * np.einsum("ejk,bj,bk->be", H, z, z)
    assert np.allclose(values[:, :3], line.at(lam).value(x)) and np.allclose(values[:, 3:], 0)


@pytest.mark.parametrize("n", [2, 3])
def test_a_member_solved_twice_over_is_not_complete(n):
    """Duplicated solutions are not a witness set: the trace of x0 counted twice is not linear."""
    line, x0, rng = line_and_roots(n, 11)
    assert not trace_test(line, np.vstack([x0, x0[:1]]), rng).passed

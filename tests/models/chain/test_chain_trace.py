"""The trace test on the spatial chain family (homotopy.trace over mechanics.chain.family.line_through): the line
stays in the family, one body's 24 equilibria (the classical count) pass it and 23 do not, and the kept starts carry
the outcome their answers cite."""

from __future__ import annotations

import numpy as np
import pytest

from homotopy.monodromy import random_parameters, total_degree_roots
from homotopy.trace import trace_test
from mechanics.chain.family import Layout, line_through, linear_direction, member_at
from mechanics.chain.starts import TRACE_COMMAND, arg, start_of


def _second_difference(lay: Layout, p0: np.ndarray, v: np.ndarray) -> float:
    """max |F(p0 + 2v) - 2 F(p0 + v) + F(p0)| over the quadratic coefficients: 0 when F is linear along v."""
    F = [member_at(lay, p0 + k * v) for k in range(3)]
    return float(np.abs(F[2].H - 2 * F[1].H + F[0].H).max())


@pytest.mark.parametrize("n, free", [(1, ()), (2, ()), (2, (None, 0)), (3, (None, 1, None))])
def test_the_line_stays_in_the_family(n, free):
    """The members along Layout.linear are linear in lambda, and line_through's line is the family's member at every
    lambda; a direction that moves a hinge column is not linear (so the mask matters)."""
    lay = Layout(n, free)
    rng = np.random.default_rng(n)
    p0 = random_parameters(lay.size, rng)
    mask = lay.linear()
    v = linear_direction(lay, np.random.default_rng(7))
    scale = float(np.abs(member_at(lay, p0).H).max())
    assert _second_difference(lay, p0, v) <= 1e-12 * scale
    line = line_through(lay, p0, np.random.default_rng(7))
    for lam in (0.4 - 0.3j, 2.5 + 1j):
        member, on_line = member_at(lay, p0 + lam * v), line.at(lam)
        assert np.allclose(member.H, on_line.H) and np.allclose(member.L, on_line.L)
        assert np.allclose(member.c, on_line.c)
    if not mask.all():
        assert _second_difference(lay, p0, np.where(mask, 0, random_parameters(lay.size, rng))) > 1e-6 * scale


@pytest.mark.parametrize("seed", [5, 6])
def test_one_body_has_its_24_and_no_more(seed):
    """One rigid body at a random complex member: the 24 solutions of a total-degree homotopy (the classical count)
    pass the trace test, and any 23 of them fail it."""
    lay = Layout(1)
    rng = np.random.default_rng(seed)
    p0 = random_parameters(lay.size, rng)
    x0 = total_degree_roots(member_at(lay, p0), rng)
    assert len(x0) == 24
    line = line_through(lay, p0, rng)
    full = trace_test(line, x0, rng)
    assert full.passed, full
    assert not trace_test(line, x0[1:], np.random.default_rng(seed + 10)).passed


TWO_BODIES = [(), (None, 0), (None, 1), (None, 2), (0, None), (1, None), (2, None)]
"""The kept starts of two bodies: in general position, and each pattern with one body free about a frame axis."""


@pytest.mark.parametrize("free", TWO_BODIES)
def test_the_kept_starts_of_two_bodies_passed_and_their_answers_say_so(free):
    """Each file keeps the outcome of `python -m mechanics.chain.starts --trace 2[:AXES]`: all of x0, a linear trace,
    each solution visible on its own; the answers' evidence of N quotes it with the command."""
    s = start_of(2, free)
    assert s.trace is not None and s.trace.passed and s.trace.solutions == len(s.x0) == (352 if free else 960)
    seed = f" --seed={s.trace_seed}" if s.trace_seed else ""
    assert s.trace.evidence in s.evidence and f"({TRACE_COMMAND} {arg(2, free)}{seed})" in s.evidence


def test_an_outcome_not_shown_linear_is_said_so():
    """The evidence never says more than the run measured: a trace above the tolerance reads "not shown linear"."""
    from dataclasses import replace

    s = start_of(2)
    assert s.trace is not None
    worse = replace(s, trace=replace(s.trace, residual=1e-6))
    assert "not shown linear" in worse.evidence and "not shown linear" not in s.evidence

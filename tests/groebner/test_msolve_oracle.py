"""Our solver against msolve, an independent Groebner solver, on random dense systems."""

import random

import pytest
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from msolve_oracle import msolve_binary, real_solutions

from groebner import System, solve

pytestmark = pytest.mark.skipif(
    msolve_binary() is None, reason="msolve oracle not installed (scripts/test installs it)"
)

x, y, z = sympy.symbols("x y z")
MONOMIALS = [1, x, y, z, x * x, x * y, x * z, y * y, y * z, z * z]


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10**9))
def test_dense_quadrics_agree_with_msolve(seed):
    rng = random.Random(seed)
    eqs = [sum(rng.randint(-9, 9) * m for m in MONOMIALS) for _ in range(3)]
    system = System.from_sympy(eqs, [x, y, z])
    ours = solve(system)
    if not ours.complete:  # a random system is generic: this is a failure of ours
        pytest.fail(f"not complete: {ours.notes}")
    boxes, _ = real_solutions(system)
    assert len(ours.real) == len(boxes)
    for p in ours.real:
        # each of our certified points lies in exactly one of msolve's isolating boxes (slightly widened)
        inside = [all(lo - 1e-9 <= v <= hi + 1e-9 for v, (lo, hi) in zip(p.values, box)) for box in boxes]
        assert sum(inside) == 1


def test_rigid_body_agrees_with_msolve():
    from fractions import Fraction as F

    from mechanics.core.geometry.parameters import Inertia
    from mechanics.rigid_body import rigid_body_system

    system = rigid_body_system(Inertia(F(3), F(5), F(7)))
    boxes, _ = real_solutions(system)
    assert len(boxes) == 24 == len(solve(system).real)

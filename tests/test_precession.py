"""Seed 002 (cylindrical precession on an elliptic orbit): checks against the paper's own numbers."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mechanics.precession import analyse_linear, characteristic_coefficients, stability_margin
from mechanics.precession_circular import ALPHA, LAM, characteristic_polynomial, circular_frequencies, lower_stability_bound
from mechanics.precession_hamiltonian import PrecessionParameters, h2_matrix, h4_value
from mechanics.precession_monodromy import J4, fundamental_solution, monodromy_grid, symplectic_defect


def _hamiltonian_1():
    """The paper's Hamiltonian (1), typed in from the text, and its Taylor forms H2, H4 in (q1, q2, p1, p2)."""
    q1, q2, p1, p2, a, b, e, nu, t = sp.symbols("q1 q2 p1 p2 alpha beta e nu t")
    k = (1 - e**2) ** sp.Rational(3, 2)
    rho = 1 + e * sp.cos(nu)
    th, ps = sp.pi / 2 + t * q1, sp.pi + t * q2
    pt, pp = t * p1, t * p2
    H = (
        pp**2 / (2 * rho**2 * sp.sin(th) ** 2) + pt**2 / (2 * rho**2) - pp * sp.cot(th) * sp.cos(ps)
        - a * b * k / rho**2 * pp * sp.cos(th) / sp.sin(th) ** 2 - pt * sp.sin(ps) + a * b * k * sp.cos(ps) / sp.sin(th)
        + a**2 * b**2 * k**2 / (2 * rho**2) * sp.cot(th) ** 2 + sp.Rational(3, 2) * (a - 1) * rho * sp.cos(th) ** 2
    )
    series = sp.series(H, t, 0, 5).removeO()
    args = (a, e, b, nu, q1, q2, p1, p2)
    return [sp.lambdify(args, series.coeff(t, n)) for n in (1, 2, 3, 4)]


def test_h2_h4_are_the_taylor_forms_of_hamiltonian_1_for_any_beta():
    h1, h2, h3, h4 = _hamiltonian_1()
    rng = np.random.default_rng(2)
    for _ in range(20):
        a, e, b, nu = rng.uniform(0.1, 2), rng.uniform(0, 0.95), rng.uniform(-3, 3), rng.uniform(0, 2 * np.pi)
        x = rng.normal(size=4)
        rho = 1 + e * np.cos(nu)
        S = h2_matrix(PrecessionParameters(a, e, b), rho)
        assert h1(a, e, b, nu, *x) == pytest.approx(0, abs=1e-12)
        assert h3(a, e, b, nu, *x) == pytest.approx(0, abs=1e-12)
        assert x @ S @ x / 2 == pytest.approx(h2(a, e, b, nu, *x), rel=1e-12, abs=1e-12)
        assert h4_value(a, e, b, rho, *x) == pytest.approx(h4(a, e, b, nu, *x), rel=1e-12, abs=1e-12)


def test_characteristic_equation_3():
    b, c = characteristic_polynomial()
    assert sp.expand(b - (ALPHA**2 + 5 * ALPHA - 1)) == 0
    assert sp.expand(c + 2 * (ALPHA + 1) * (ALPHA - 2)) == 0


def test_circular_interval_of_purely_imaginary_roots():
    """Seed 002 after (3): only purely imaginary roots iff 0.8706225 < alpha <= 2."""
    assert lower_stability_bound() == pytest.approx(0.8706225, abs=5e-8)
    assert circular_frequencies(0.8706) is None
    assert circular_frequencies(0.8707) is not None
    assert circular_frequencies(2.0) == pytest.approx((np.sqrt(13), 0.0))


def test_e0_first_approximation_interval():
    """At e = 0 the monodromy test is stable on (0.8706225, 2) away from the Table 1 points, unstable below."""
    for alpha in (0.5, 0.8, 0.8706):
        assert not analyse_linear(PrecessionParameters(alpha, 0.0)).first_approximation.stable
    for alpha in (0.8707, 0.95, 1.1, 1.3, 1.5, 1.7, 1.85, 1.95, 1.999):
        assert analyse_linear(PrecessionParameters(alpha, 0.0)).first_approximation.stable, alpha
    # alpha = 2: omega_2 = 0, a double multiplier 1 (a Jordan block): the boundary, not strictly stable.
    edge = analyse_linear(PrecessionParameters(2.0, 0.0)).first_approximation
    assert edge.on_boundary and not edge.stable


def test_e0_lower_bound_by_bisection_on_the_monodromy():
    a = np.linspace(0.8, 0.95, 3001)
    X = monodromy_grid(a, np.zeros_like(a), steps=512)
    stable = stability_margin(*characteristic_coefficients(X)) > 1e-9
    first = a[np.argmax(stable)]
    assert first == pytest.approx(0.8706225, abs=1e-4)
    assert not stable[a < 0.8705].any()


def test_monodromy_at_e0_is_exp_of_constant_system():
    from scipy.linalg import expm

    p = PrecessionParameters(1.3, 0.0)
    X = fundamental_solution(p).monodromy
    assert np.max(np.abs(X - expm(2 * np.pi * J4 @ h2_matrix(p, 1.0)))) < 1e-9


def test_integration_error_is_controlled_between_tolerances():
    p = PrecessionParameters(1.7, 0.6)
    tight = fundamental_solution(p, rtol=1e-12, samples=4).monodromy
    loose = fundamental_solution(p, rtol=1e-9, samples=4).monodromy
    tighter = fundamental_solution(p, rtol=1e-13, samples=4).monodromy
    assert np.max(np.abs(tight - loose)) < 1e-6
    assert np.max(np.abs(tight - tighter)) < np.max(np.abs(tight - loose))
    grid = monodromy_grid(np.array([1.7]), np.array([0.6]), steps=512)[0]
    assert np.max(np.abs(grid - tight)) < 1e-5


@settings(max_examples=15, deadline=None)
@given(alpha=st.floats(0.05, 2.0), e=st.floats(0.0, 0.95))
def test_monodromy_symplectic_det_one(alpha, e):
    analysis = analyse_linear(PrecessionParameters(alpha, e))
    X = analysis.monodromy
    assert symplectic_defect(X) < 1e-10 * max(1.0, np.max(np.abs(X)) ** 2)
    assert np.linalg.det(X) == pytest.approx(1.0, rel=1e-8)
    # multipliers come in reciprocal pairs: the product of all four is 1
    assert np.prod(analysis.multipliers).real == pytest.approx(1.0, rel=1e-8)


@settings(max_examples=10, deadline=None)
@given(alpha=st.floats(0.05, 2.0), e=st.floats(0.0, 0.9))
def test_verdict_invariant_under_tighter_tolerance(alpha, e):
    p = PrecessionParameters(alpha, e)
    a = analyse_linear(p, rtol=1e-10).first_approximation
    b = analyse_linear(p, rtol=1e-12).first_approximation
    if abs(b.margin) > 1e-5:
        assert a.stable == b.stable

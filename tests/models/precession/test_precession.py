"""Seed 002 (cylindrical precession on an elliptic orbit): checks against the paper's own numbers."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mechanics.precession.circular import (
    ALPHA,
    characteristic_polynomial,
    circular_frequencies,
    lower_stability_bound,
)
from mechanics.precession.hamiltonian import PrecessionParameters, h2_matrix, h4_value
from mechanics.precession.monodromy import J4, fundamental_solution, monodromy_grid, symplectic_defect
from mechanics.precession.stability import analyse_linear, characteristic_coefficients, stability_margin


def _hamiltonian_1():
    """The paper's Hamiltonian (1), typed in from the text, and its Taylor forms H2, H4 in (q1, q2, p1, p2)."""
    q1, q2, p1, p2, a, b, e, nu, t = sp.symbols("q1 q2 p1 p2 alpha beta e nu t")
    k = (1 - e**2) ** sp.Rational(3, 2)
    rho = 1 + e * sp.cos(nu)
    th, ps = sp.pi / 2 + t * q1, sp.pi + t * q2
    pt, pp = t * p1, t * p2
    H = (
        pp**2 / (2 * rho**2 * sp.sin(th) ** 2)
        + pt**2 / (2 * rho**2)
        - pp * sp.cot(th) * sp.cos(ps)
        - a * b * k / rho**2 * pp * sp.cos(th) / sp.sin(th) ** 2
        - pt * sp.sin(ps)
        + a * b * k * sp.cos(ps) / sp.sin(th)
        + a**2 * b**2 * k**2 / (2 * rho**2) * sp.cot(th) ** 2
        + sp.Rational(3, 2) * (a - 1) * rho * sp.cos(th) ** 2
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
    scale = max(1.0, float(np.max(np.abs(X))))
    assert np.linalg.det(X) == pytest.approx(1.0, abs=1e-8 * scale**4)


@settings(max_examples=10, deadline=None)
@given(alpha=st.floats(0.05, 2.0), e=st.floats(0.0, 0.9))
def test_verdict_invariant_under_tighter_tolerance(alpha, e):
    p = PrecessionParameters(alpha, e)
    a = analyse_linear(p, rtol=1e-10).first_approximation
    b = analyse_linear(p, rtol=1e-12).first_approximation
    if not a.on_boundary and not b.on_boundary:  # both decided: the same verdict
        assert a.stable == b.stable
    if a.stable:  # proven with the looser integration's larger error bound: the tighter one agrees
        assert b.stable
    # (a margin of 1e-5 can still be within the looser integration's error bound: then `a` is undecided, not wrong)


# ---- Table 1: second-order resonances on e = 0 and the boundary series ----

TABLE_1 = [  # (n1, n2, N) in lambdas (lambda_1 = omega_1, lambda_2 = -omega_2), alpha_0, closed form
    ((1, 1, 0), 0.8706225, None),
    ((2, 0, 3), 0.872892, (3 * sp.sqrt(494) - 37) / 34),
    ((1, 1, 1), 1.0, sp.Integer(1)),
    ((2, 0, 4), 1.0, sp.Integer(1)),
    ((0, 2, -2), 1.0, sp.Integer(1)),
    ((2, 0, 5), 1.247179, (sp.sqrt(4414) - 39) / 22),
    ((1, 1, 2), 1.342021, None),
    ((0, 2, -1), 1.561100, (sp.sqrt(70) + 1) / 6),
    ((2, 0, 6), 1.561944, (3 * sp.sqrt(665) - 43) / 22),
    ((1, 1, 3), 1.790815, None),
    ((2, 0, 7), 1.920186, (3 * sp.sqrt(2566) - 79) / 38),
    ((0, 2, 0), 2.0, sp.Integer(2)),
]


def test_table1_generating_points_and_closed_forms():
    from mechanics.precession.resonance import table1

    points = table1()
    assert len(points) == len(TABLE_1)
    for p, (rel, value, closed) in zip(points, TABLE_1):
        assert (p.n1, p.n2, p.N) == rel
        assert p.alpha0 == pytest.approx(
            value, abs=1e-6
        )  # the paper truncates to 6 digits (1.5619446 -> 1.561944)
        if closed is not None:
            assert sp.simplify(sp.sympify(p.closed_form) - closed) == 0


# ---- Table 2: lambdas and regions ----


def test_table2_regions_follow_the_e0_intervals():
    from mechanics.precession.resonance import table1
    from mechanics.precession.stability import analyse_stability

    bounds = sorted({round(p.alpha0, 12) for p in table1()})  # 10 distinct points bound the 9 intervals I..IX
    names = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX"]
    assert len(bounds) == len(names) + 1
    for name, lo, hi in zip(names, bounds[:-1], bounds[1:]):
        for e in (0.0, 0.02 if name != "VI" else 0.002):
            # VI is narrow and the tongue 2 omega_2 = 1 opens linearly, alpha_8^+ = alpha_0 + 0.175856 e
            alpha = (lo + hi) / 2 if name != "VI" else (lo + 0.175856 * e + hi) / 2
            a = analyse_stability(PrecessionParameters(alpha, e))
            assert a.lambdas is not None, (name, e)
            assert a.lambdas.region == name, (name, alpha, e, a.lambdas)
            if e == 0.0:
                w = circular_frequencies(alpha)
                assert a.lambdas.lambda1 == pytest.approx(w[0], abs=1e-8)
                assert a.lambdas.lambda2 == pytest.approx(-w[1], abs=1e-8)


# ---- Table 3: fourth-order resonances ----

TABLE_3 = [
    (3, 1, 3, 0.871206),
    (3, -1, 6, 0.878839),
    (0, 4, -5, 0.890734),
    (1, 3, -2, 0.89728),
    (2, 2, 1, 0.903822),
    (3, 1, 4, 0.910103),
    (4, 0, 7, 0.915975),
    (4, 0, 9, 1.112892),
    (3, 1, 6, 1.128706),
    (2, 2, 3, 1.150128),
    (1, 3, 0, 1.181059),
    (3, -1, 8, 1.194643),
    (0, 4, -3, 1.230383),
    (3, 1, 7, 1.28661),
    (4, 0, 11, 1.397985),
    (1, 3, 1, 1.425415),
    (3, -1, 9, 1.431207),
    (3, 1, 8, 1.466094),
    (2, 2, 5, 1.561668),
    (2, -2, 7, 1.562747),
    (3, 1, 9, 1.660386),
    (1, 3, 2, 1.698657),
    (3, -1, 10, 1.701734),
    (4, 0, 13, 1.736623),
    (3, 1, 10, 1.8608),
    (0, 4, -1, 1.871605),
    (1, 3, 3, 1.936229),
    (1, -3, 4, 1.949989),
    (2, 2, 7, 1.984416),
]
TABLE_3_CLOSED = {
    (0, 4, -5): (3 * sp.sqrt(1869) - 62) / 76,
    (4, 0, 7): (sp.sqrt(58045) - 142) / 108,
    (4, 0, 9): (3 * sp.sqrt(173341) - 746) / 452,
    (0, 4, -3): (3 * sp.sqrt(5765) - 26) / 164,
    (4, 0, 11): (sp.sqrt(445141) - 382) / 204,
    (4, 0, 13): (3 * sp.sqrt(112765) - 542) / 268,
    (0, 4, -1): (sp.sqrt(4141) + 18) / 44,
}


def test_table3_generating_points():
    from mechanics.precession.resonance import table3

    points = table3()
    assert [(p.n1, p.n2, p.N) for p in points] == [row[:3] for row in TABLE_3]
    for p, row in zip(points, TABLE_3):
        assert p.alpha0 == pytest.approx(row[3], abs=1.5e-6)
        if row[:3] in TABLE_3_CLOSED:
            assert sp.simplify(sp.sympify(p.closed_form) - TABLE_3_CLOSED[row[:3]]) == 0


# ---- Section 3: normal form of H2 + H4 ----


def _coefficients(alpha, e):
    from mechanics.precession.lambdas import floquet_modes
    from mechanics.precession.normal_form import normal_form_coefficients

    p = PrecessionParameters(alpha, e)
    sol = analyse_linear(p).solution
    return normal_form_coefficients(p, sol, floquet_modes(sol, p))


def test_curve_D_zero_leaves_the_axis_at_0_96121():
    from scipy.optimize import brentq

    root = brentq(lambda a: _coefficients(a, 0.0).D, 0.95, 0.97, xtol=1e-9)
    assert root == pytest.approx(0.96121, abs=1e-5)
    # "the curve lies in the region of formal stability"
    assert _coefficients(root, 0.0).sign_definite()


def test_formal_stability_in_regions_I_and_II():
    from mechanics.precession.stability import analyse_stability

    for alpha, e in [(0.8715, 0.02), (0.9, 0.0), (0.93, 0.2), (0.985, 0.1)]:
        a = analyse_stability(PrecessionParameters(alpha, e))
        assert a.lambdas.region in ("I", "II")
        if a.nonlinear.resonance is None:
            assert a.nonlinear.verdict == "formally_stable", (alpha, e, a.nonlinear)

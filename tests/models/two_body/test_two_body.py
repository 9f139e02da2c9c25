"""The two-body model against facts we did not compute: SPEC.md's measured counts, seed 001's closed forms."""

from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, example, given, settings
from hypothesis import strategies as st
from interval_check import residual_contains_zero

from mechanics.core.geometry.parameters import TwoBodyCoefficients
from mechanics.two_body.equilibria import (
    SIGN_GENERATORS,
    solve_dimensionless,
    solve_two_body,
    two_body_system,
)

SPEC_POINT = (F(3, 10), F(-7, 10), F(1, 2), F(17, 10))


@pytest.fixture(scope="module")
def spec_point():
    return solve_dimensionless(*SPEC_POINT)


def vectors(result):
    return np.array([e.point.values for e in result.equilibria])


def test_spec_point_has_480_real_of_960(spec_point):
    assert spec_point.complete
    assert spec_point.degree == 960 and spec_point.complex_count == 960
    assert len(spec_point.equilibria) == 480


def test_spec_point_every_real_one_has_four_zeros(spec_point):
    """SPEC.md: each of the 480 real solutions has at least four zero coordinates (proven zeros here)."""
    assert min(len(e.point.zeros) for e in spec_point.equilibria) >= 4


def test_spec_point_boxes_contain_solutions(spec_point):
    system = two_body_system(spec_point.coefficients)
    for e in spec_point.equilibria:
        assert residual_contains_zero(system, e.point.values, e.point.radius)
        assert e.max_radius < 1e-6


def test_rotation_matrices(spec_point):
    for e in spec_point.equilibria[::7]:
        for R in (e.R1, e.R2):
            assert np.allclose(R @ R.T, np.eye(3), atol=1e-8)
            assert np.isclose(np.linalg.det(R), 1.0)


def test_sign_group_maps_answer_onto_itself(spec_point):
    X = vectors(spec_point)
    keys = {tuple(np.round(x, 8) + 0.0) for x in X}
    for g in SIGN_GENERATORS:
        assert {tuple(np.round(np.array(g) * x, 8) + 0.0) for x in X} == keys


def test_uncoupled_limit_has_576():
    """K = 0: two independent rigid bodies, 24 x 24 equilibria."""
    c = TwoBodyCoefficients(D1=(F(-1), F(-2)), D2=(F(3), F(5)), D3=(F(-2), F(-3)), K=F(0))
    r = solve_two_body(c)
    assert r.complete and len(r.equilibria) == 576


def _planar_case(result, col):
    """Equilibria with body axis `col` (1 = y, 2 = z) along the orbit normal Y for both bodies."""
    out = []
    for e in result.equilibria:
        if abs(abs(e.R1[1, col]) - 1) < 1e-9 and abs(abs(e.R2[1, col]) - 1) < 1e-9:
            out.append(e)
    return out


def _closed_form_case1(m1, m2):
    """Seed 001 (3.2): solutions 1.1-1.4 of (3.1), as (a31, a33, b31, b33) up to the signs of a22, b22."""
    m1, m2 = float(m1), float(m2)
    sols = set()
    for s in (1, -1):
        for t in (1, -1):
            sols.add((s, 0, t, 0))  # 1.1
            if abs(m2) < 1:
                sols.add((s, 0, -m2 * s, t * np.sqrt(1 - m2**2)))  # 1.2: b31 = -m2 a31
            if abs(m1) < 1:
                sols.add((-m1 * t, s * np.sqrt(1 - m1**2), t, 0))  # 1.3: a31 = -m1 b31
            sols.add((0, s, 0, t))  # 1.4
    return {tuple(round(float(v), 9) + 0.0 for v in x) for x in sols}


def _closed_form_case2(n1, n2):
    """Seed 001 (3.4): solutions 2.1-2.4 of (3.3), as (a31, a32, b31, b32)."""
    n1, n2 = float(n1), float(n2)
    sols = set()
    for s in (1, -1):
        for t in (1, -1):
            sols.add((s, 0, t, 0))
            if abs(n2) < 1:
                sols.add((s, 0, n2 * s, t * np.sqrt(1 - n2**2)))  # 2.2: b31 = n2 a31
            if abs(n1) < 1:
                sols.add((n1 * t, s * np.sqrt(1 - n1**2), t, 0))  # 2.3: a31 = n1 b31
            sols.add((0, s, 0, t))
    return {tuple(round(float(v), 9) + 0.0 for v in x) for x in sols}


def _case5_polynomial_roots(m1, m2):
    """Seed 001 (3.7): P2 = p0 a23^4 + p1 a23^2 + p2 (the paper's 'p1 a33^2' is a misprint for a23^2)."""
    p0 = 64 * (m1 * m2 - 4) * (m1 * m2 - 1)
    p1 = -32 * (m1**2 + 2) * (m1 * m2 - 4) * (m1 * m2 - 1)
    p2 = 9 * m1**2 * ((2 * m1 * m2 - 4) ** 2 - (m1 + m2) ** 2)
    roots = np.roots([float(p0), 0, float(p1), 0, float(p2)])
    # case 5 has a23 not in {0, +-1}: p2 = 0 (where (2 m1 m2 - 4)^2 = (m1 + m2)^2) makes a23 = 0 a root, not case 5's
    return sorted(r.real for r in roots if abs(r.imag) < 1e-9 and 1e-7 < abs(r.real) < 1 - 1e-7)


def _case5_closed_form(m1, m2):
    """Seed 001 (3.8): a23^2 = (m1^2+2)/4 +- (2 m1^3 m2 - 5 m1 (m1+m2) + 8) sqrt((m1m2-1)(m1m2-4)) / (8 (m1m2-1)(m1m2-4))."""
    m1, m2 = float(m1), float(m2)
    q = (m1 * m2 - 1) * (m1 * m2 - 4)
    if q <= 0:
        return []
    base = (m1**2 + 2) / 4
    d = (2 * m1**3 * m2 - 5 * m1 * (m1 + m2) + 8) * np.sqrt(q) / (8 * q)
    return sorted(v for v in (base + d, base - d) if 0 < v < 1)


params = st.fractions(min_value=F(-3), max_value=F(3), max_denominator=12).filter(lambda v: v != 0)


@settings(
    max_examples=4,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    phases=[Phase.explicit, Phase.generate],
)
@given(params, params, params, params)
@example(F(-1, 4), F(-5, 2), F(-5, 4), F(7, 4))  # p2 = 0: a23 = 0 a double root of (3.7)
def test_closed_forms_come_out_of_the_general_solver(m1, m2, n1, n2):
    """On random rational parameters: cases 1, 2 equal (3.2), (3.4); case 5's a23 solve (3.6)-(3.7) and match (3.8)."""
    # known bifurcation values, where solutions collide (seed 001: |m_i| = 1, |n_i| = 1 in (3.2), (3.4); (3.8))
    if {abs(m1), abs(m2), abs(n1), abs(n2)} & {1} or {m1 * m2, n1 * n2} & {1, 4} or {n1 * m2, m1 * n2} & {-1}:
        return  # families at n1 m2 = -1, m1 n2 = -1: test_mixed_families_at_n1_m2_equal_minus_1
    if m1 == -n1 or m2 == -n2:
        return  # D3_i = 0, an axisymmetric body: families on a gauge slice (test_axisymmetric_* below)
    r = solve_dimensionless(m1, m2, n1, n2)
    if r.families:
        # a family condition not listed above (this test found n1 m2 = -1 so): it must be reported as one
        assert not r.complete and r.notes
        return
    if not r.complete:
        # a bifurcation value we do not know in closed form (e.g. m = (-23/10, -5, -9/7, -1/3): 12 double roots);
        # the answer must then say so, and everything it lists must still be certified
        assert r.degree == 960 and r.complex_count < 960 and r.notes
    system = two_body_system(r.coefficients)
    for e in r.equilibria:
        assert residual_contains_zero(system, e.point.values, e.point.radius)
    if not r.complete:
        return
    got1 = {
        tuple(round(float(v), 9) + 0.0 for v in (e.R1[2, 0], e.R1[2, 2], e.R2[2, 0], e.R2[2, 2]))
        for e in _planar_case(r, 1)
    }
    assert got1 == _closed_form_case1(m1, m2)
    got2 = {
        tuple(round(float(v), 9) + 0.0 for v in (e.R1[2, 0], e.R1[2, 1], e.R2[2, 0], e.R2[2, 1]))
        for e in _planar_case(r, 2)
    }
    assert got2 == _closed_form_case2(n1, n2)
    # case 5: a12 = b12 = 1 with a23 not in {0, +-1}
    a23 = _distinct(
        float(e.R1[1, 2])
        for e in r.equilibria
        if abs(e.R1[0, 1] - 1) < 1e-9 and abs(e.R2[0, 1] - 1) < 1e-9 and 1e-7 < abs(e.R1[1, 2]) < 1 - 1e-7
    )
    roots = _distinct(_case5_polynomial_roots(m1, m2))
    assert len(a23) == len(roots) and np.allclose(a23, roots, atol=1e-9)
    squares = _distinct(v * v for v in a23)
    closed = _distinct(_case5_closed_form(m1, m2))
    assert len(squares) == len(closed) and np.allclose(squares, closed, atol=1e-9)


def _distinct(values, tol: float = 1e-9) -> list[float]:
    """Sorted values with those closer than tol merged (comparing rounded values fails at rounding edges)."""
    out: list[float] = []
    for v in sorted(values):
        if not out or v - out[-1] > tol:
            out.append(v)
    return out


def test_family_at_m1_m2_equal_one_is_reported():
    """m1 m2 = 1: case 1's (3.1) degenerates to the line a31 = -m1 b31 (a one-parameter family)."""
    r = solve_dimensionless(F(1, 2), F(2), F(1, 3), F(5, 7))
    assert not r.complete
    assert any(
        f.dimension == 1 and set(f.zero_variables) == {"a21", "a23", "a32", "b21", "b23", "b32"}
        for f in r.families
    )
    assert r.notes


def test_axisymmetric_body_gives_families_not_a_hang():
    """B = C for body 1 (D3 = 0): it turns freely about x; every equilibrium lies on a circle of them."""
    from mechanics.core.geometry.parameters import HingedBody, Inertia
    from mechanics.two_body.equilibria import solve_physical

    b1 = HingedBody(F(100), Inertia(F(30), F(40), F(40)), F(1))
    b2 = HingedBody(F(20), Inertia(F(3), F(4), F(6)), F(-1, 2))
    r = solve_physical(b1, b2)
    assert not r.complete and not r.equilibria
    members = [f for f in r.families if f.real_sample is not None]
    assert members and all(f.dimension == 1 for f in members)
    system = two_body_system(r.coefficients)
    for f in members[:20]:
        R1 = np.array(f.real_sample[:9]).reshape(3, 3)
        R2 = np.array(f.real_sample[9:]).reshape(3, 3)
        # turning body 1 about its x-axis keeps it an equilibrium
        c, s = np.cos(0.7), np.sin(0.7)
        R1t = R1 @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
        x = np.concatenate([R1t[1:].ravel(), R2[1:].ravel()])
        from groebner.evaluate import CompiledSystem

        assert np.max(np.abs(CompiledSystem.of(system).value(x))) < 1e-8


def test_mixed_families_at_n1_m2_equal_minus_1():
    """Not in seed 001, found by hypothesis on the general solver: at n1 m2 = -1 (D2_1 D1_2 = -K^2) the system has
    families (body 1's z-axis along the orbit normal, body 2's y-axis), like m1 m2 = 1; beside it, none."""
    r = solve_dimensionless(F(1, 2), F(-4, 11), F(11, 4), F(7, 5))
    assert not r.complete and len(r.families) == 2 and r.notes
    assert any("a23^2 - 1" in f.equations for f in r.families)
    assert any("a22^2 + a21^2 - 1" in f.equations for f in r.families)
    beside = solve_dimensionless(F(1, 2), F(-4, 11), F(5, 2), F(7, 5))
    assert beside.complete and not beside.families

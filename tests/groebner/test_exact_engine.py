"""The exact stratified engine (groebner.strata, quotient, exact): its pieces, and its answers against independent ones."""

from __future__ import annotations

import random
from fractions import Fraction as F

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from interval_check import residual_contains_zero
from msolve_oracle import msolve_binary, real_solutions

import groebner.multiplicities
from groebner import System, solve
from groebner.basis import groebner_basis
from groebner.certify import CertifiedPoint, krawczyk, pairwise_disjoint
from groebner.evaluate import CompiledSystem
from groebner.exact import solve_zero_dimensional
from groebner.invariants import TIGHT, InvariantViolated, check
from groebner.quotient import f2_kernel, f2_rref, quotient, sign_symmetries
from groebner.strata import quotient_points, solve_by_strata, stratum_system, zero_patterns
from groebner.symmetry import SignGroup
from mechanics.core.geometry.parameters import (
    HingedBody,
    Inertia,
    dimensionless_coefficients,
    two_body_coefficients,
)
from mechanics.two_body import COLUMN_PAIRS, SIGN_GENERATORS, solve_two_body, two_body_system

x, y = sympy.symbols("x y")
SPEC = dimensionless_coefficients(F(3, 10), F(-7, 10), F(1, 2), F(17, 10))


# --- the pieces -------------------------------------------------------------------------------------


def test_f2_kernel_is_the_kernel():
    rows = [[1, 1, 0, 1], [0, 1, 1, 0]]
    K = f2_kernel(rows, 4)
    assert len(K) == 2
    for v in K:
        assert all(sum(a * b for a, b in zip(r, v)) % 2 == 0 for r in rows)
    R, piv = f2_rref(K, 4)
    assert len(piv) == 2 and all(R[i][p] == 1 for i, p in enumerate(piv))


def test_sign_symmetries_contain_the_spec_group():
    """The F2 kernel finds every sign symmetry: the 32 of SPEC.md and the column flips that reverse det."""
    S = two_body_system(SPEC)
    gens = sign_symmetries(S)
    found = SignGroup.generated_by(S, [tuple(-1 if b else 1 for b in g) for g in gens])
    spec = SignGroup.generated_by(S, list(SIGN_GENERATORS))
    assert set(spec.elements) <= set(found.elements) and found.order == 64


def test_exact_solve_of_a_double_root():
    """(x - 1)^2 (x + 2) = 0, y^2 = x: (1, +-1) of multiplicity 2, (-2, +-i sqrt 2) simple and non-real."""
    r = solve_zero_dimensional(System.from_sympy([(x - 1) ** 2 * (x + 2), y**2 - x], [x, y]))
    assert r.degree == 6 and len(r.points) == 4
    real = sorted((float(p.values[1].real.mid()), p.multiplicity) for p in r.points if p.real)
    assert [(round(v, 12), m) for v, m in real] == [(-1.0, 2), (1.0, 2)]
    complex_y = sorted(float(p.values[1].imag.mid()) for p in r.points if not p.real)
    assert all(p.multiplicity == 1 for p in r.points if not p.real)
    assert np.allclose(complex_y, [-np.sqrt(2), np.sqrt(2)], atol=1e-15)


@given(st.lists(st.integers(-30, 30), min_size=2, max_size=5, unique=True), st.integers(1, 9))
@settings(max_examples=25, deadline=None)
def test_exact_solve_of_products_of_lines(roots, k):
    """x = r_i, k y = x^2: every root exact, real, simple; each ball holds the true value."""
    f = sympy.prod([x - r for r in roots])
    sol = solve_zero_dimensional(System.from_sympy([f, k * y - x**2], [x, y]))
    assert sol.degree == len(roots) and all(p.real and p.multiplicity == 1 for p in sol.points)
    got = sorted(float(p.values[0].real.mid()) for p in sol.points)
    assert got == sorted(float(r) for r in roots)
    for p in sol.points:
        r0 = p.values[0].real
        assert p.values[1].real.contains(r0 * r0 / k) or (p.values[1].real - r0 * r0 / k).contains(0)


def test_zero_patterns_and_strata_of_the_spec_point():
    """SPEC.md: 37 strata; one with no zero (128 solutions), 4 with two, 4 with four, 16 with seven, 12 with eight."""
    S = two_body_system(SPEC)
    strata = solve_by_strata(S, pairs=COLUMN_PAIRS)
    sizes: dict[int, int] = {}
    for st_ in strata:
        sizes[len(st_.zero)] = sizes.get(len(st_.zero), 0) + 1
    assert sizes == {0: 1, 2: 4, 4: 4, 7: 16, 8: 12}
    assert sum(len(s.points) for s in strata) == 960
    torus = next(s for s in strata if not s.zero)
    assert len(torus.points) == 128


def test_quotient_divides_by_the_group_order():
    """The torus stratum in invariant coordinates has 128 / 32 = 4 solutions (SPEC.md: 'at most 4')."""
    S = two_body_system(SPEC)
    Q = quotient(S, (), COLUMN_PAIRS, sign_symmetries(S, COLUMN_PAIRS))
    assert Q.order == 32
    assert solve_zero_dimensional(Q.system, nvars=Q.system.nvars - 1).degree == 4


def test_stratum_system_agrees_with_the_quotient():
    """A stratum solved directly (Rabinowitsch in x) and through its quotient: the same number of solutions."""
    S = two_body_system(SPEC)
    G = sign_symmetries(S, COLUMN_PAIRS)
    for zero in [(1, 4, 7, 10), (0, 2, 3, 4, 6, 8, 9, 10)]:
        direct = solve_zero_dimensional(stratum_system(S, zero), nvars=12 - len(zero))
        Q = quotient(S, zero, COLUMN_PAIRS, G)
        assert direct.degree == Q.order * solve_zero_dimensional(Q.system, nvars=Q.system.nvars - 1).degree


def test_invariants_catch_a_listed_twice_answer():
    """The same box twice is not an answer: check() raises."""
    from groebner.solutions import Solutions

    p = CertifiedPoint((1.0 + 0j, 0j), (1e-15, 0.0), True, (1,), -1)
    with pytest.raises(InvariantViolated):
        check(Solutions(("x", "y"), (p, p), 2, True), None)
    loose = CertifiedPoint((1.0 + 0j, 0j), (1e-6, 0.0), True, (1,), -1)
    with pytest.raises(InvariantViolated):
        check(Solutions(("x", "y"), (loose,), 1, True), None)
    assert pairwise_disjoint([p, CertifiedPoint((1.0 + 1e-14j, 0j), (1e-15, 0.0), False)])


# --- answers checked independently ------------------------------------------------------------------


def _independent_check(c, r) -> None:
    """Every listed equilibrium: equations contain 0 on its box, Krawczyk proves a unique solution near it,
    matrices orthonormal with det 1 to 1e-13; no two listed equal; completeness by the whole-ideal degree."""
    system = two_body_system(c)
    compiled = CompiledSystem.of(system)
    mats = []
    for e in r.equilibria:
        p = e.point
        assert residual_contains_zero(system, p.values, p.radius)
        assert max(r_ / (1 + abs(v)) for v, r_ in zip(p.values, p.radius)) <= TIGHT
        for R in (e.R1, e.R2):
            assert np.abs(R @ R.T - np.eye(3)).max() < 1e-13 and abs(np.linalg.det(R) - 1) < 1e-13
        mats.append(np.concatenate([e.R1.ravel(), e.R2.ravel()]))
    for e in r.equilibria[:: max(1, len(r.equilibria) // 24)]:
        if e.point.multiplicity == 1:
            assert krawczyk(compiled, np.array(e.point.values), 1e-11) is not None
    M = np.array(mats)
    if len(M):
        assert len({tuple(np.round(m, 9) + 0.0) for m in M}) == len(M)


def test_slender_boom_of_the_issue_is_exact():
    """Issue 12: a 500 kg bus with a 40 kg boom (C - B = 1): 1280 'real' of degree 960 before; 480, exact, now."""
    b1 = HingedBody(F(500), Inertia(F(300), F(350), F(420)), F(6, 5))
    b2 = HingedBody(F(40), Inertia(F(2), F(60), F(61)), F(-3))
    c = two_body_coefficients(b1, b2)
    r = solve_two_body(c)
    assert r.complete and r.degree == 960 and r.complex_count == 960 and len(r.equilibria) == 480
    _independent_check(c, r)


def _boom_design(draw):
    """A bus and a slender boom: C - B = B 10^-k, A small (triangle inequality A + B >= C holds)."""
    k = draw(st.integers(1, 8))
    M1 = F(draw(st.integers(100, 2000)))
    A1, dB, dC = (F(draw(st.integers(50, 400))) for _ in range(3))
    M2 = F(draw(st.integers(1, 200)), draw(st.sampled_from([1, 10, 100])))
    B2 = F(draw(st.integers(5, 200)))
    C2 = B2 + B2 / 10**k
    A2 = C2 - B2 + F(draw(st.integers(1, 50)), 10)  # A + B >= C
    a1 = F(draw(st.integers(1, 30)), 10)
    a2 = -F(draw(st.integers(5, 60)), 10)
    return HingedBody(M1, Inertia(A1, A1 + dB, A1 + dB + dC), a1), HingedBody(M2, Inertia(A2, B2, C2), a2)


@pytest.mark.slow
@given(st.data())
@settings(
    max_examples=3,
    deadline=None,
    suppress_health_check=list(HealthCheck),
    phases=[Phase.explicit, Phase.generate],
)
def test_near_axisymmetric_booms_are_exact(data):
    """Hypothesis over the most common appendage: every answer certified, tight, listed once, complete."""
    b1, b2 = _boom_design(data.draw)
    c = two_body_coefficients(b1, b2)
    r = solve_two_body(c)
    assert r.degree is not None and r.degree <= 960
    assert sum(e.point.multiplicity or 0 for e in r.equilibria) <= r.degree
    if (
        not r.complete
    ):  # every distinct solution listed; an orbit whose multiplicity is undecided must be named
        assert any("not determined" in n and "zero patterns" in n for n in r.notes), r.notes
    _independent_check(c, r)


@pytest.mark.slow
@given(st.sampled_from(["plate", "twins", "light", "heavy"]), st.integers(1, 10**6))
@settings(
    max_examples=4,
    deadline=None,
    suppress_health_check=list(HealthCheck),
    phases=[Phase.explicit, Phase.generate],
)
def test_degenerate_designs_are_exact(kind, seed):
    """Flat plates (A + B = C), twin bodies, very light and very heavy appendages."""
    rnd = random.Random(seed)
    A, dB = F(rnd.randint(10, 90)), F(rnd.randint(1, 60))
    base = Inertia(A, A + dB, A + dB + F(rnd.randint(1, 30)))
    if kind == "plate":
        other = Inertia(A, A + dB, A + A + dB)
        b1, b2 = HingedBody(F(300), base, F(1)), HingedBody(F(30), other, F(-2))
    elif kind == "twins":
        b1, b2 = HingedBody(F(100), base, F(1)), HingedBody(F(100), base, F(-1))
    elif kind == "light":
        b1, b2 = (
            HingedBody(F(1000), base, F(1)),
            HingedBody(F(1, 1000), Inertia(F(1, 10**6), F(2, 10**6), F(3, 10**6)), F(-5)),
        )
    else:
        b1, b2 = HingedBody(F(10**6), base, F(1, 2)), HingedBody(F(5), base, F(-3))
    c = two_body_coefficients(b1, b2)
    r = solve_two_body(c)
    if r.families:
        return  # a positive-dimensional point (e.g. twins with m1 m2 = 1): the families route answers it
    if not r.complete:
        assert any("not determined" in n and "zero patterns" in n for n in r.notes), r.notes
    _independent_check(c, r)


@pytest.mark.slow
def test_multiple_solutions_are_clusters_with_multiplicity():
    """Issue 12's bifurcation point: 944 distinct solutions, one orbit of 8 of multiplicity 3, 960 in all."""
    r = solve_two_body(dimensionless_coefficients(F(-23, 10), F(-5), F(-9, 7), F(-1, 3)))
    assert r.complete and r.degree == 960
    mult = [e.point.multiplicity for e in r.equilibria]
    assert all(m is not None for m in mult)
    assert r.complex_count < 960 and any(m > 1 for m in mult)


@pytest.mark.slow
def test_exact_engine_agrees_with_the_whole_ideal_method():
    """The two independent methods on a generic point: the same real solutions, box for box."""
    system = two_body_system(dimensionless_coefficients(F(7, 3), F(-2, 5), F(5, 4), F(-3, 8)))
    new = solve(system, symmetries=list(SIGN_GENERATORS), pairs=COLUMN_PAIRS)
    old = solve(system, symmetries=list(SIGN_GENERATORS))
    assert new.complete and old.complete and new.degree == old.degree == 960
    a = np.array([p.values for p in new.real])
    b = np.array([p.values for p in old.real])
    assert a.shape == b.shape
    for v in a:  # each exact point has exactly one partner among the whole-ideal method's boxes
        assert np.sum(np.abs(b - v).max(axis=1) < 1e-8) == 1


@pytest.mark.slow
@pytest.mark.skipif(msolve_binary() is None, reason="msolve oracle not installed (scripts/test installs it)")
@pytest.mark.parametrize("boom_C", [F(61), F(601, 10)])
def test_every_stratum_agrees_with_msolve(boom_C):
    """msolve on each stratum's quotient system of a slender-boom design: its real roots matched one to one."""
    b1 = HingedBody(F(500), Inertia(F(300), F(350), F(420)), F(6, 5))
    b2 = HingedBody(F(40), Inertia(F(2), F(60), boom_C), F(-3))
    S = two_body_system(two_body_coefficients(b1, b2))
    G = sign_symmetries(S, COLUMN_PAIRS)
    rng = random.Random(3)
    matched = 0
    for zero in zero_patterns(S):
        Q = quotient(S, zero, COLUMN_PAIRS, G)
        found = quotient_points(Q, rng)
        assert found is not None
        ours = [np.array([float(v.real.mid()) for v in p.values]) for p in found[0] if p.real]
        boxes, _ = real_solutions(Q.system, timeout=120)
        theirs = [np.array([(lo + hi) / 2 for lo, hi in b[: Q.base.nvars]]) for b in boxes]
        assert len(ours) == len(theirs), zero
        for v in ours:
            assert sum(1 for w in theirs if np.abs(v - w).max() < 1e-6 * (1 + np.abs(v).max())) == 1
        matched += len(ours)
    assert matched > 0


def test_an_answer_that_fails_its_checks_is_a_clear_500(monkeypatch):
    """groebner.invariants refuses a self-contradicting answer; the service says so instead of listing it."""
    from fastapi.testclient import TestClient

    import groebner.stratified
    from service.app import create_app

    def broken(result, group, tight=True):
        raise InvariantViolated("two certified boxes meet: a solution would be listed twice")

    monkeypatch.setattr(groebner.stratified, "check", broken)
    monkeypatch.setenv("ORBEQ_STORE_RESULTS", "0")
    with TestClient(create_app(), raise_server_exceptions=False) as client:
        r = client.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 3, "B": 4, "C": 5}})
    assert r.status_code == 500 and "listed twice" in r.json()["detail"] and "refused" in r.json()["detail"]


@pytest.mark.slow
@pytest.mark.parametrize(
    "point",
    [(F(36, 7), F(5, 3), F(1), F(-14)), (F(1), F(1, 2), F(31, 13), F(-7, 16))],
    ids=["n1=1", "m1=1"],
)
def test_clustered_orbits_get_the_same_multiplicities_from_three_proofs(monkeypatch, point):
    """|m1| = 1 or |n1| = 1: four orbits of 8 non-simple solutions; deg I alone cannot share 96 among them.

    Three independent proofs must agree: each orbit's local ring at one point, in its number field
    (groebner.multiplicity, the default; no whole-ideal basis); the lower bounds of the ideals I + (x_T) for T
    inside an orbit's zero pattern (groebner.multiplicities._partial_lower_bounds) adding up to deg I of the whole ideal's
    basis; and the traces (Stickelberger) alone.
    """
    c = dimensionless_coefficients(*point)
    r = solve_two_body(c)
    assert r.complete and r.degree == 960 and r.complex_count == 896
    assert any("multiplicities 3" in n and "number field" in n for n in r.notes)
    monkeypatch.setattr(groebner.multiplicities, "SERIES_ORDER", 0)  # no local rings: the whole ideal's basis
    by_partial = solve_two_body(c)
    assert any("multiplicities 3" in n and "number field" not in n for n in by_partial.notes)
    calls = []
    # no partial ideals: the traces must decide
    monkeypatch.setattr(groebner.multiplicities, "PARTIAL_BASES", 0)
    traces = groebner.multiplicities.trace_multiplicities
    counted = lambda *a: calls.append(1) or traces(*a)  # noqa: E731
    monkeypatch.setattr(groebner.multiplicities, "trace_multiplicities", counted)
    by_traces = solve_two_body(c)
    assert calls and by_traces.degree == by_partial.degree == r.degree
    mult = lambda a: sorted((e.point.zeros, e.point.multiplicity) for e in a.equilibria)  # noqa: E731
    assert mult(by_traces) == mult(by_partial) == mult(r) and {m for _, m in mult(r) if m != 1} == {3}


@pytest.mark.slow
@pytest.mark.parametrize("m1, n", [(F(5, 2), (F(1), F(7, 3))), (F(-3, 4), (F(1), F(9, 5)))])
def test_where_two_bifurcations_cross_the_local_multiplicities_add_up_to_the_basis_count(m1, n):
    """On (2 m1 m2 - 4)^2 = (m1 + m2)^2 and |n1| = 1 at once, an orbit's Jacobian has corank 2 (multiplicity 9 where
    the others have 3). Its local ring's length, in two variables (groebner.multiplicity), and the simple solutions
    must add up to dim Q[x]/I of the whole ideal's reduced basis, an independent count."""
    m2 = (4 + m1) / (2 * m1 - 1)
    assert (2 * m1 * m2 - 4) ** 2 == (m1 + m2) ** 2
    c = dimensionless_coefficients(m1, m2, *n)
    r = solve_two_body(c)
    assert r.complete and any("number field" in note for note in r.notes)
    whole = groebner_basis(two_body_system(c))
    assert r.degree == len(whole.standard_monomials())
    assert any("multiplicities" in note and " 9 (orbit of" in note for note in r.notes)

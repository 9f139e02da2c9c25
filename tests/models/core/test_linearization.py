"""The sympy linearisation M q'' + G q' + K q = 0 against the paper, the potential, and the classical rigid body."""

from __future__ import annotations

import itertools
from fractions import Fraction as F

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from linearization_cases import BODY1, BODY2, _inertia_from_k, coupled_equilibria
from rotations import quaternion_rotation, signed_permutation_rotations

from mechanics.core.derivation.linearization import linearize, potential_coefficients
from mechanics.core.derivation.potential import hessian, two_body_potential_coefficients
from mechanics.core.geometry.parameters import HingedBody, Inertia, two_body_coefficients
from mechanics.core.verdicts.stability import RULE_ENERGY, RULE_ODD, pencil_eigenvalues
from mechanics.rigid_body.verdicts import rigid_body_chain, rigid_body_verdict
from mechanics.two_body.verdicts import physical_verdict, two_body_chain


def _f(R):
    return np.array(R, dtype=float)


def test_stiffness_is_the_hessian_of_V():
    """K from T0 + U of seed 001 (1.2) equals the Hessian of the SPEC.md potential V, even off equilibrium."""
    chain = two_body_chain(BODY1, BODY2)
    assert potential_coefficients(chain) == two_body_potential_coefficients(
        two_body_coefficients(BODY1, BODY2)
    )
    for q1, q2 in [((1, 2, 3, 4), (2, 0, -1, 1)), ((3, -1, 0, 2), (1, 1, 1, 5))]:
        Rs = [_f(quaternion_rotation(*q1)), _f(quaternion_rotation(*q2))]
        p = linearize(chain, Rs)
        H = np.array(hessian(potential_coefficients(chain), Rs), dtype=float)
        assert np.allclose(p.K, (H + H.T) / 2, atol=1e-10)


def test_mass_matrix_matches_seed_001_equations_1_4():
    """Coefficients of q2', r2' in the q1, r1 equations of (1.4): -Ma1a2 (col z1 . col z2), +Ma1a2 (col z1 . col y2),
    +Ma1a2 (col y1 . col z2), -Ma1a2 (col y1 . col y2); own terms A1, B1 + M a1^2, C1 + M a1^2."""
    chain = two_body_chain(BODY1, BODY2)
    a, b = _f(quaternion_rotation(1, 2, 3, 4)), _f(quaternion_rotation(2, 0, -1, 1))
    M = linearize(chain, [a, b]).M
    Mr = float(BODY1.mass * BODY2.mass / (BODY1.mass + BODY2.mass))
    K = Mr * float(BODY1.hinge * BODY2.hinge)
    assert np.allclose(np.diag(M)[:3], [30, 40 + Mr, 50 + Mr])
    assert np.isclose(M[1, 4], -K * a[:, 2] @ b[:, 2])
    assert np.isclose(M[1, 5], K * a[:, 2] @ b[:, 1])
    assert np.isclose(M[2, 4], K * a[:, 1] @ b[:, 2])
    assert np.isclose(M[2, 5], -K * a[:, 1] @ b[:, 1])
    assert np.allclose(M[0, 3:], 0) and np.allclose(M[3:, 0], 0)  # the hinge on x: no coupling of spins p
    assert np.all(np.linalg.eigvalsh(M) > 0)


def classical_moments(inertia: Inertia, R) -> tuple[float, float, float]:
    """(I1, I2, I3): moments of the body axes along X (roll), Y (pitch, orbit normal), Z (yaw, radius vector)."""
    m = (inertia.A, inertia.B, inertia.C)
    return tuple(float(m[next(n for n in range(3) if R[ax][n] != 0)]) for ax in range(3))


def classical_conditions(I1, I2, I3) -> tuple[float, ...]:
    """Linear stability of a rigid body on a circular orbit (e.g. Hughes, Spacecraft Attitude Dynamics, ch. 9):
    k1 = (I2 - I3)/I1, k3 = (I2 - I1)/I3; pitch: I1 - I3 > 0; roll-yaw s^4 + (1 + 3k1 + k1k3) s^2 + 4k1k3 = 0 has
    imaginary roots iff k1 k3 > 0, 1 + 3k1 + k1k3 > 0, (1 + 3k1 + k1k3)^2 - 16 k1k3 > 0.  All positive: stable in
    the first approximation.  Lagrange region: k1 > k3 > 0 (I2 > I1 > I3); DeBra-Delp region: the rest (k1, k3 < 0)."""
    k1, k3 = (I2 - I3) / I1, (I2 - I1) / I3
    b = 1 + 3 * k1 + k1 * k3
    return ((I1 - I3) / I2, k1 * k3, b, b * b - 16 * k1 * k3)


def test_roll_yaw_characteristic_polynomial_is_classical():
    """The pencil at the identity has the roots of s^2 + 3(I1 - I3)/I2 and s^4 + (1 + 3k1 + k1k3) s^2 + 4 k1k3."""
    inertia = Inertia(F(3), F(4), F(5))
    lam = sorted(
        pencil_eigenvalues(linearize(rigid_body_chain(inertia), [np.eye(3)])),
        key=lambda z: (round(z.real, 6), round(z.imag, 6)),
    )
    I1, I2, I3 = 3.0, 4.0, 5.0
    k1, k3 = (I2 - I3) / I1, (I2 - I1) / I3
    roots = list(np.roots([1, 0, 3 * (I1 - I3) / I2])) + list(
        np.roots([1, 0, 1 + 3 * k1 + k1 * k3, 0, 4 * k1 * k3])
    )
    roots = sorted(roots, key=lambda z: (round(z.real, 6), round(z.imag, 6)))
    assert np.allclose(lam, roots, atol=1e-9)


def test_grid_reproduces_lagrange_and_debra_delp_regions():
    """On a grid over (k1, k3) in (-1, 1)^2 and for random equilibria among the 24, our verdicts are: stable exactly
    in the Lagrange region, linearly_stable exactly in the DeBra-Delp region, unstable elsewhere."""
    rng = np.random.default_rng(3)
    P = signed_permutation_rotations()
    seen = {"stable": 0, "linearly_stable": 0, "unstable": 0}
    grid = np.linspace(-0.975, 0.975, 40)
    for k1, k3 in itertools.product(grid, grid):
        if abs(k1 * k3 - 1) < 1e-3:
            continue
        inertia = _inertia_from_k(k1, k3)
        if min(inertia.A, inertia.C) <= 0:
            continue
        for R in [np.eye(3, dtype=int).tolist(), P[rng.integers(24)]]:
            I1, I2, I3 = classical_moments(inertia, R)
            cond = classical_conditions(I1, I2, I3)
            if min(abs(c) for c in cond) < 1e-6 or min(abs(I1 - I2), abs(I2 - I3), abs(I1 - I3)) < 1e-6:
                continue  # on a boundary: not a test of the region
            v = rigid_body_verdict(inertia, R)
            if all(c > 0 for c in cond):
                expected = "stable" if I2 > I1 > I3 else "linearly_stable"
            else:
                expected = "unstable"
            assert v.verdict == expected, (k1, k3, R, v.rule)
            seen[v.verdict] += 1
    assert min(seen.values()) >= 20, seen  # every region is hit


def test_debra_delp_point_is_linearly_stable_not_energy_stable():
    """A DeBra-Delp point (k1 = -0.05, k3 = -0.6): even negative count, pencil on the imaginary axis."""
    inertia = _inertia_from_k(-0.05, -0.6)
    assert all(
        c > 0 for c in classical_conditions(*classical_moments(inertia, np.eye(3, dtype=int).tolist()))
    )
    v = rigid_body_verdict(inertia, np.eye(3))
    assert v.verdict == "linearly_stable" and v.hessian.negative == 2
    assert max(abs(z.real) for z in v.pencil_eigenvalues) < 1e-9


def test_a_verdict_derives_nothing_after_the_first():
    """Symbolic derivation cached: after warm-up a two-body verdict at new rotations and new bodies derives nothing
    (no miss in the caches of the sympy derivations; the time it saves is measured in bench/, not here)."""
    from mechanics.core.derivation import lagrangian, linearization, potential

    caches = [
        lagrangian._body_symbolic,
        lagrangian._pair_symbolic,
        lagrangian.body_block,
        lagrangian.pair_block,
        linearization.certified_blocks,
        lagrangian.hamel_equations,
        potential.compiled_potential,
    ]
    physical_verdict(BODY1, BODY2, _f(quaternion_rotation(1, 2, 3, 4)), _f(quaternion_rotation(2, 0, -1, 1)))
    before = [c.cache_info().misses for c in caches]
    assert sum(c.cache_info().currsize for c in caches) > 0
    for q in ((3, 1, 4, 1), (5, -9, 2, 6), (0, 1, 1, 2)):
        physical_verdict(BODY2, BODY1, _f(quaternion_rotation(*q)), _f(quaternion_rotation(2, 7, 1, 8)))
    assert [c.cache_info().misses for c in caches] == before


pos = st.fractions(min_value=F(1, 2), max_value=20, max_denominator=8)
hinge = st.fractions(min_value=-3, max_value=3, max_denominator=4).filter(lambda x: x != 0)


unit = st.fractions(min_value=F(1, 20), max_value=F(19, 20), max_denominator=20)


def _body(mass, A, B, t, a):
    """A real body: C strictly between |A - B| and A + B (triangle inequalities)."""
    lo, hi = abs(A - B), A + B
    return HingedBody(mass, Inertia(A, B, lo + t * (hi - lo)), a)


@settings(max_examples=12, deadline=None)
@given(pos, pos, pos, pos, unit, pos, pos, unit, hinge, hinge)
def test_energy_stable_implies_linearly_stable_and_odd_implies_growth(M1, M2, A1, B1, t1, A2, B2, t2, a1, a2):
    """Theorems, on random physical two-body systems at their coupled equilibria among the signed permutations:
    positive definite K gives a pencil spectrum on the imaginary axis; an odd negative count gives a real lambda > 0."""
    b1, b2 = _body(M1, A1, B1, t1, a1), _body(M2, A2, B2, t2, a2)
    coeffs = two_body_potential_coefficients(two_body_coefficients(b1, b2))
    eqs = coupled_equilibria(coeffs)
    assert len(eqs) >= 16  # the planar cases 1.1 / 1.4 of seed 001 (3.2) at least
    for R1, R2 in eqs:
        v = physical_verdict(b1, b2, R1, R2)
        lam = v.pencil_eigenvalues
        scale = max(abs(z) for z in lam)
        if v.rule == RULE_ENERGY:
            assert max(abs(z.real) for z in lam) < 1e-7 * scale
        if v.rule == RULE_ODD:
            assert any(z.real > 1e-9 * scale and abs(z.imag) < 1e-9 * scale for z in lam)

"""V on SO(3)^k: its gradient is the multiplied-out system of SPEC.md, its Hessian is the second derivative of V."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from rotations import quaternion_rotation, signed_permutation_rotations
from scipy.linalg import expm

from mechanics.core.derivation.potential import (
    PotentialCoefficients,
    gradient,
    hessian,
    potential,
    rigid_body_coefficients,
    two_body_potential_coefficients,
)
from mechanics.core.geometry.parameters import Inertia, TwoBodyCoefficients

ints = st.integers(-9, 9)
quats = st.tuples(ints, ints, ints, ints).filter(lambda q: any(q))
rats = st.fractions(min_value=-5, max_value=5, max_denominator=20)


def spec_equations(D1, D2, D3, K, a, b):
    """The three multiplied-out equations of SPEC.md for the body with cosines a (partner b)."""
    return [
        D3 * (a[1][1] * a[1][2] - 3 * a[2][1] * a[2][2]),
        D1 * (a[1][0] * a[1][2] - 3 * a[2][0] * a[2][2]) + K * (b[1][0] * a[1][2] - 3 * b[2][0] * a[2][2]),
        D2 * (a[1][0] * a[1][1] - 3 * a[2][0] * a[2][1]) - K * (b[1][0] * a[1][1] - 3 * b[2][0] * a[2][1]),
    ]


@settings(max_examples=40, deadline=None)
@given(quats, quats, rats, rats, rats, rats, rats, rats, rats)
def test_gradient_is_the_multiplied_out_system(q1, q2, d11, d12, d21, d22, d31, d32, K):
    """dV along body-frame rotations about x, y, z = the SPEC.md equations, exactly, at arbitrary rotations."""
    d31, d32 = -(d11 + d21), -(d12 + d22)  # D1 + D2 + D3 = 0 per body, as in the model
    c = TwoBodyCoefficients(D1=(d11, d12), D2=(d21, d22), D3=(d31, d32), K=K)
    R1, R2 = quaternion_rotation(*q1), quaternion_rotation(*q2)
    g = gradient(two_body_potential_coefficients(c), [R1, R2])
    assert g[:3] == spec_equations(d11, d21, d31, K, R1, R2)
    assert g[3:] == spec_equations(d12, d22, d32, K, R2, R1)


def test_rigid_body_critical_points_are_the_24_rotations():
    """All 24 signed permutations are critical; a generic rotation is not."""
    c = rigid_body_coefficients(Inertia(F(3), F(4), F(5)))
    P = signed_permutation_rotations()
    assert len(P) == 24 and len({str(R) for R in P}) == 24
    assert all(all(x == 0 for x in gradient(c, [R])) for R in P)
    assert any(x != 0 for x in gradient(c, [quaternion_rotation(1, 2, 3, 4)]))


def _V_float(coeffs, Rs):
    return float(potential(coeffs, [np.asarray(R, dtype=float) for R in Rs]))


def _hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def test_hessian_matches_finite_differences_of_V_exp():
    """Hessian = d^2/dtheta^2 V(R_i expm(theta_i^)) at 0 (scipy expm, central differences), off equilibrium too."""
    coeffs = PotentialCoefficients(D1=(F(2), F(-3)), D3=(F(1, 2), F(5, 3)), N=(((0, 1), F(7, 4)),))
    Rs = [
        np.array(quaternion_rotation(1, 2, -1, 3), dtype=float),
        np.array(quaternion_rotation(2, 0, 1, -1), dtype=float),
    ]
    H = np.array(hessian(coeffs, Rs), dtype=float)
    h = 1e-4

    def f(theta):
        return _V_float(coeffs, [R @ expm(_hat(theta[3 * i : 3 * i + 3])) for i, R in enumerate(Rs)])

    num = np.zeros((6, 6))
    E = np.eye(6)
    for i in range(6):
        for j in range(6):
            num[i, j] = (
                f(h * E[i] + h * E[j])
                - f(h * E[i] - h * E[j])
                - f(-h * E[i] + h * E[j])
                + f(-h * E[i] - h * E[j])
            ) / (4 * h * h)
    assert np.allclose((H + H.T) / 2, num, atol=1e-6)
    # at a critical point the second-order coordinate choice cannot matter: H is symmetric there
    P = signed_permutation_rotations()
    Hc = hessian(coeffs, [P[5], P[17]])
    assert all(Hc[i][j] == Hc[j][i] for i in range(6) for j in range(6))


LEFT = {  # rotations acting on the orbital side (rows) that leave V invariant: SPEC.md sign group
    "rows 2 (and 1) of both bodies": np.diag([-1, -1, 1]),
    "rows 3 (and 1) of both bodies": np.diag([-1, 1, -1]),
}
RIGHT = {  # rotations acting on the body side (columns): (one body, both bodies)
    "columns y, z of body 1": (np.diag([1, -1, -1]), np.eye(3, dtype=int)),
    "columns y, z of body 2": (np.eye(3, dtype=int), np.diag([1, -1, -1])),
    "columns x, z of both bodies": (np.diag([-1, 1, -1]), np.diag([-1, 1, -1])),
}


@settings(max_examples=25, deadline=None)
@given(quats, quats, rats, rats, rats, rats, rats)
def test_hessian_transforms_under_the_sign_group(q1, q2, d11, d12, d31, d32, n):
    """V(P R) = V(R) gives H(P R) = H(R); V(R S) = V(R) gives H(R S) = S^T H(R) S (S acting on theta)."""
    coeffs = PotentialCoefficients(D1=(d11, d12), D3=(d31, d32), N=(((0, 1), n),))
    R1, R2 = (np.array(quaternion_rotation(*q), dtype=object) for q in (q1, q2))
    H = np.array(hessian(coeffs, [R1, R2]), dtype=object)
    for P in LEFT.values():
        Pm = P.astype(object)
        assert (np.array(hessian(coeffs, [Pm.dot(R1), Pm.dot(R2)]), dtype=object) == H).all()
    for S1, S2 in RIGHT.values():
        S = np.zeros((6, 6), dtype=int).astype(object)
        S[:3, :3], S[3:, 3:] = S1.astype(object), S2.astype(object)
        H2 = np.array(hessian(coeffs, [R1.dot(S1.astype(object)), R2.dot(S2.astype(object))]), dtype=object)
        assert (H2 == S.T.dot(H).dot(S)).all()

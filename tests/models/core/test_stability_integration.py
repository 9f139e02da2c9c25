"""Linear verdicts against direct integration of the full nonlinear equations (Hamel form of the same Lagrangian)."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from linearization_cases import BODY1, BODY2, _inertia_from_k, coupled_equilibria
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from mechanics.core.derivation.linearization import equations_of_motion, linearize, potential_coefficients
from mechanics.core.geometry.parameters import Inertia
from mechanics.core.verdicts.stability import pencil_eigenvalues
from mechanics.rigid_body.verdicts import rigid_body_chain, rigid_body_verdict
from mechanics.two_body.verdicts import physical_verdict, two_body_chain

EPS = 1e-5
T_END = 25.0


def _hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def max_deviation(chain, Rs, seed: int = 0) -> float:
    """Largest ||R_i(t) - R_i0|| over t in [0, T_END] after a kick of size EPS in orientation and rate."""
    rng = np.random.default_rng(seed)
    k = chain.k
    R0 = [np.array(R, dtype=float) for R in Rs]
    start = [R @ expm(_hat(EPS * rng.normal(size=3))) for R in R0]
    y0 = np.concatenate([R.ravel() for R in start] + [EPS * rng.normal(size=3 * k)])
    sol = solve_ivp(
        equations_of_motion(chain),
        (0, T_END),
        y0,
        method="DOP853",
        rtol=1e-10,
        atol=1e-13,
        dense_output=False,
        max_step=0.5,
    )
    dev = [
        max(np.abs(sol.y[9 * i : 9 * i + 9, j].reshape(3, 3) - R0[i]).max() for i in range(k))
        for j in range(sol.y.shape[1])
    ]
    return max(dev)


def test_equilibrium_is_at_rest_and_the_jacobian_matches_the_pencil():
    """f(y0) = 0 at an equilibrium; the finite-difference Jacobian of the nonlinear flow has the pencil's spectrum."""
    chain = rigid_body_chain(Inertia(F(3), F(4), F(5)))
    f = equations_of_motion(chain)
    R0 = np.eye(3)
    y0 = np.concatenate([R0.ravel(), np.zeros(3)])
    assert np.abs(f(0, y0)).max() < 1e-14

    def g(x):  # tangent coordinates (theta, Omega) -> (theta', Omega')
        R = R0 @ expm(_hat(x[:3]))
        dy = f(0, np.concatenate([R.ravel(), x[3:]]))
        dR = dy[:9].reshape(3, 3)
        W = R.T @ dR
        return np.concatenate([[W[2, 1], W[0, 2], W[1, 0]], dy[9:]])

    h = 1e-6
    J = np.column_stack([(g(h * e) - g(-h * e)) / (2 * h) for e in np.eye(6)])
    lam = sorted(np.linalg.eigvals(J), key=lambda z: (round(z.real, 5), round(z.imag, 5)))
    pen = sorted(
        pencil_eigenvalues(linearize(chain, [R0])), key=lambda z: (round(z.real, 5), round(z.imag, 5))
    )
    assert np.allclose(lam, pen, atol=1e-6)


RIGID_CASES = [
    ("stable", Inertia(F(4), F(5), F(3))),  # Lagrange region at the identity: I2 > I1 > I3
    ("linearly_stable", _inertia_from_k(-0.05, -0.6)),  # DeBra-Delp region
    ("unstable", Inertia(F(3), F(4), F(5))),  # odd negative count at the identity
    ("unstable", _inertia_from_k(-0.4, -0.5)),  # even negative count, the pencil has Re > 0
]


@pytest.mark.parametrize("expected,inertia", RIGID_CASES)
def test_rigid_body_linear_verdict_matches_nonlinear_flow(expected, inertia):
    """Stable / linearly stable: the kick stays small; unstable: it grows by orders of magnitude."""
    v = rigid_body_verdict(inertia, np.eye(3))
    assert v.verdict == expected, v.rule
    d = max_deviation(rigid_body_chain(inertia), [np.eye(3)])
    if expected == "unstable":
        assert d > 1e3 * EPS
    else:
        assert d < 30 * EPS


def test_two_body_linear_verdict_matches_nonlinear_flow():
    """Coupled two bodies (seed 001): one equilibrium of each verdict found among the signed permutations."""
    chain = two_body_chain(BODY1, BODY2)
    eqs = coupled_equilibria(potential_coefficients(chain))
    by = {}
    for R1, R2 in eqs:
        v = physical_verdict(BODY1, BODY2, R1, R2)
        by.setdefault(v.verdict, (R1, R2))
    assert "unstable" in by and ("stable" in by or "linearly_stable" in by), by.keys()
    for verdict, Rs in by.items():
        d = max_deviation(chain, list(Rs), seed=1)
        if verdict == "unstable":
            assert d > 1e3 * EPS
        elif verdict in ("stable", "linearly_stable"):
            assert d < 30 * EPS

"""The Hamiltonian (1) of seed 002 near the cylindrical precession: its quadratic part H2 (2) and quartic part H4.

Variables x = (q1, q2, p1, p2) with theta = pi/2 + q1, psi = pi + q2, p_theta = p1, p_psi = p2.
Write k = (1 - e^2)^(3/2) and rho = 1 + e cos(nu).  Expanding (1) for any beta gives

    H2 = (p1^2 + p2^2) / (2 rho^2) + (alpha beta k / rho^2 - 1) p2 q1 + p1 q2
         + (alpha^2 beta^2 k^2 / rho^2 - alpha beta k - 3 (1 - alpha) rho) q1^2 / 2 + alpha beta k q2^2 / 2,

which at beta = -1 is the paper's (2) term by term.  The quartic part for any beta is

    H4 = (5/6 alpha beta k / rho^2 - 1/3) p2 q1^3 + 1/2 p2 q1 q2^2 - 1/6 p1 q2^3 + p2^2 q1^2 / (2 rho^2)
         + (1/3 alpha^2 beta^2 k^2 / rho^2 - 5/24 alpha beta k + 1/2 (1 - alpha) rho) q1^4
         + alpha beta k / 4 q1^2 q2^2 - alpha beta k / 24 q2^4,

which at beta = -1 is the paper's H4 term by term (the tests re-derive both from (1) with sympy).
There is no cubic part for any beta, so third-order resonances are harmless (section 3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PrecessionParameters:
    """alpha = C/A, eccentricity e and beta = r0/omega0 of the Hamiltonian (1)."""

    alpha: float
    e: float
    beta: float = -1.0


def orbit_factor(e):
    """k = (1 - e^2)^(3/2), the factor of alpha beta in (1)."""
    return (1.0 - np.asarray(e) ** 2) ** 1.5


def h2_coefficients(alpha, e, beta, rho):
    """The five distinct coefficients (c_pp, c_p2q1, c_p1q2, c_q1q1, c_q2q2) of H2 (2) at rho = 1 + e cos nu.

    H2 = c_pp (p1^2 + p2^2)/2 + c_p2q1 p2 q1 + c_p1q2 p1 q2 + c_q1q1 q1^2/2 + c_q2q2 q2^2/2.
    All arguments broadcast against each other.
    """
    k = orbit_factor(e)
    ab = alpha * beta * k
    inv_rho2 = 1.0 / rho**2
    c_pp = inv_rho2
    c_p2q1 = ab * inv_rho2 - 1.0
    c_p1q2 = np.ones_like(c_pp)
    c_q1q1 = ab**2 * inv_rho2 - ab - 3.0 * (1.0 - alpha) * rho
    c_q2q2 = ab * np.ones_like(c_pp)
    return c_pp, c_p2q1, c_p1q2, c_q1q1, c_q2q2


def h2_matrix(params: PrecessionParameters, rho: float) -> np.ndarray:
    """The symmetric 4x4 matrix S with H2 = x^T S x / 2 at rho = 1 + e cos nu (2)."""
    c_pp, c_p2q1, c_p1q2, c_q1q1, c_q2q2 = (
        float(c) for c in h2_coefficients(params.alpha, params.e, params.beta, rho)
    )
    S = np.zeros((4, 4))
    S[0, 0] = c_q1q1
    S[1, 1] = c_q2q2
    S[2, 2] = S[3, 3] = c_pp
    S[0, 3] = S[3, 0] = c_p2q1
    S[1, 2] = S[2, 1] = c_p1q2
    return S


J4 = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.eye(2), np.zeros((2, 2))]])
"""The symplectic unit: x' = J grad H for x = (q1, q2, p1, p2)."""


def h4_value(alpha, e, beta, rho, q1, q2, p1, p2):
    """H4, the quartic part of (1) (section 2.1), evaluated elementwise (everything broadcasts)."""
    k = orbit_factor(e)
    ab = alpha * beta * k
    inv_rho2 = 1.0 / rho**2
    return (
        (5.0 / 6.0 * ab * inv_rho2 - 1.0 / 3.0) * p2 * q1**3
        + 0.5 * p2 * q1 * q2**2
        - p1 * q2**3 / 6.0
        + 0.5 * inv_rho2 * p2**2 * q1**2
        + (ab**2 * inv_rho2 / 3.0 - 5.0 / 24.0 * ab + 0.5 * (1.0 - alpha) * rho) * q1**4
        + 0.25 * ab * q1**2 * q2**2
        - ab / 24.0 * q2**4
    )

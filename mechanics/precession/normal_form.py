"""The normal form of H2 + H4 (8) and the nonlinear verdict of section 3.

With X(nu) the fundamental matrix of (2) and N the real symplectic matrix with X(2 pi) N = N exp(2 pi R),
R = J diag(lambda_1, lambda_2, lambda_1, lambda_2), the 2 pi-periodic canonical change
x = X(nu) N exp(-R nu) w brings H2 to lambda_1 r_1 + lambda_2 r_2 in w, with q_k = sqrt(2 r_k) sin phi_k,
p_k = sqrt(2 r_k) cos phi_k, and H4 to K4(w, nu) = H4(X(nu) N exp(-R nu) w, nu).  Without resonances up to
order four, G(r_1, r_2) = c20 r_1^2 + c11 r_1 r_2 + c02 r_2^2 is the mean of K4 over the torus (phi_1, phi_2, nu),
which equals the mean of H4(X(nu) N w, nu) (the rotation exp(-R nu) only shifts phi).  At a resonance
n1 lambda_1 + n2 lambda_2 = N the term r_1^(n1/2) r_2^(n2/2) (beta sin Phi + gamma cos Phi) of (8) has
sqrt(beta^2 + gamma^2) = 2 |coefficient of exp(i (n1 phi_1 + n2 phi_2 - N nu)) in K4| at r = (1, 1).

Two slips of the printed section 3, corrected here: the remainder of (8) is O((r_1 + r_2)^(5/2)) (the form
is exact through degree four, i.e. through r^2; (3/2) would swallow G), and the instability condition of
Markeev's criterion is the strict inequality |G(n1, n2)| < n1^(n1/2) n2^(n2/2) sqrt(beta^2 + gamma^2), where
the paper prints "=" (with "=" the "reverse inequality" of the next sentence would not make sense).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mechanics.precession.hamiltonian import PrecessionParameters, h4_value
from mechanics.precession.lambdas import FloquetModes
from mechanics.precession.monodromy import FundamentalSolution, dnu_dE, nu_of_E, rho_of_E
from mechanics.precession.resonance import Resonance

ANGLE_POINTS = 12
"""Points per angle: exact means of trigonometric polynomials of degree up to 4 times degree up to 4."""

ON_RESONANCE = 1e-6
"""|n1 lambda_1 + n2 lambda_2 - N| below which the point is taken to lie on the resonance curve."""


@dataclass(frozen=True)
class AngleFunction:
    """f(phi_1, phi_2, nu_j) = H4(X(nu_j) N w(r, phi), nu_j) on the angle grid, with the nu quadrature weights."""

    values: np.ndarray
    """shape (samples, ANGLE_POINTS, ANGLE_POINTS)"""
    nu: np.ndarray
    weights: np.ndarray
    """(1 / 2 pi) d nu/dE dE, summing to 1 over one orbit"""


def _angle_function(
    params: PrecessionParameters, solution: FundamentalSolution, N: np.ndarray, r1: float, r2: float
) -> AngleFunction:
    phi = 2 * np.pi * np.arange(ANGLE_POINTS) / ANGLE_POINTS
    P1, P2 = np.meshgrid(phi, phi, indexing="ij")
    w = np.stack(
        [
            np.sqrt(2 * r1) * np.sin(P1),
            np.sqrt(2 * r2) * np.sin(P2),
            np.sqrt(2 * r1) * np.cos(P1),
            np.sqrt(2 * r2) * np.cos(P2),
        ]
    )
    E = solution.E[:-1]
    X = solution.X[:-1]
    x = np.einsum("tij,jk,kab->itab", X, N, w)
    rho = rho_of_E(params.e, E)[:, None, None]
    values = h4_value(params.alpha, params.e, params.beta, rho, x[0], x[1], x[2], x[3])
    h = solution.E[1] - solution.E[0]
    weights = dnu_dE(params.e, E) * h / (2 * np.pi)
    return AngleFunction(values=values, nu=nu_of_E(params.e, E), weights=weights)


@dataclass(frozen=True)
class NormalFormCoefficients:
    """G(r1, r2) = c20 r1^2 + c11 r1 r2 + c02 r2^2 of (8)."""

    c20: float
    c11: float
    c02: float

    @property
    def D(self) -> float:
        """D = c11^2 - 4 c20 c02 (9)."""
        return self.c11**2 - 4 * self.c20 * self.c02

    def G(self, r1: float, r2: float) -> float:
        """G(r1, r2)."""
        return self.c20 * r1**2 + self.c11 * r1 * r2 + self.c02 * r2**2

    def sign_definite(self, tol: float = 0.0) -> bool:
        """G keeps one strict sign on r1, r2 >= 0, (r1, r2) != 0 (Glimm's condition, section 3)."""
        for s in (1.0, -1.0):
            a, b, c = s * self.c20, s * self.c11, s * self.c02
            if a > tol and c > tol and (b > -2 * np.sqrt(a * c) + tol):
                return True
        return False


def _mean(f: AngleFunction) -> float:
    return float(np.sum(f.values.mean(axis=(1, 2)) * f.weights))


def normal_form_coefficients(
    params: PrecessionParameters, solution: FundamentalSolution, modes: FloquetModes
) -> NormalFormCoefficients:
    """c20, c11, c02: the torus mean of K4 at r = (1, 0), (0, 1), (1, 1) (8)."""
    g10 = _mean(_angle_function(params, solution, modes.N, 1.0, 0.0))
    g01 = _mean(_angle_function(params, solution, modes.N, 0.0, 1.0))
    g11 = _mean(_angle_function(params, solution, modes.N, 1.0, 1.0))
    return NormalFormCoefficients(c20=g10, c11=g11 - g10 - g01, c02=g01)


def resonant_amplitude(
    params: PrecessionParameters, solution: FundamentalSolution, modes: FloquetModes, res: Resonance
) -> float:
    """sqrt(beta^2 + gamma^2) of (8) for n1 lambda_1 + n2 lambda_2 = N: twice the K4 Fourier coefficient at r = (1, 1)."""
    f = _angle_function(params, solution, modes.N, 1.0, 1.0)
    phi = 2 * np.pi * np.arange(ANGLE_POINTS) / ANGLE_POINTS
    P1, P2 = np.meshgrid(phi, phi, indexing="ij")
    fn = (f.values * np.exp(-1j * (res.n1 * P1 + res.n2 * P2))[None]).mean(axis=(1, 2))
    l1, l2 = modes.lambdas
    gn = fn * np.exp(-1j * (res.n1 * l1 + res.n2 * l2) * f.nu)
    coefficient = np.sum(gn * np.exp(1j * res.N * f.nu) * f.weights)
    return float(2 * abs(coefficient))


@dataclass(frozen=True)
class NonlinearVerdict:
    """Section 3's conclusion at one point with its evidence."""

    verdict: str
    c20: float
    c11: float
    c02: float
    D: float
    G_sign_definite: bool
    resonance: Resonance | None
    resonance_G: float | None
    resonance_bound: float | None
    explanation: str


def _power(n: int) -> float:
    """n^(n/2) with 0^0 = 1 (section 3)."""
    n = abs(n)
    return 1.0 if n == 0 else float(n) ** (n / 2)


def nonlinear_verdict(
    params: PrecessionParameters,
    solution: FundamentalSolution,
    modes: FloquetModes,
    resonances: list[Resonance],
) -> NonlinearVerdict:
    """Formal stability, stability for most initial conditions (D != 0), or the fourth-order resonance test (section 3)."""
    c = normal_form_coefficients(params, solution, modes)
    scale = max(abs(c.c20), abs(c.c11), abs(c.c02), 1e-300)
    definite = c.sign_definite(tol=1e-9 * scale)
    fourth = [r for r in resonances if r.order == 4]
    on = next((r for r in fourth if abs(r.detuning) < ON_RESONANCE), None)
    base: dict[str, Any] = dict(c20=c.c20, c11=c.c11, c02=c.c02, D=c.D, G_sign_definite=definite)
    if on is not None:
        if on.n1 * on.n2 < 0:
            return NonlinearVerdict(
                "formally_stable",
                **base,
                resonance=on,
                resonance_G=None,
                resonance_bound=None,
                explanation="fourth-order resonance with n1, n2 of opposite signs: formal stability [Moser]",
            )
        amplitude = resonant_amplitude(params, solution, modes, on)
        g = abs(c.G(abs(on.n1), abs(on.n2)))
        bound = _power(on.n1) * _power(on.n2) * amplitude
        unstable = g < bound
        return NonlinearVerdict(
            "unstable_fourth_order_resonance" if unstable else "stable_fourth_order_resonance",
            **base,
            resonance=on,
            resonance_G=g,
            resonance_bound=bound,
            explanation=(
                f"on the resonance {on.n1} lambda1 + {on.n2} lambda2 = {on.N}: |G(n1, n2)| = {g:.6g} "
                + ("<" if unstable else ">=")
                + f" n1^(n1/2) n2^(n2/2) sqrt(beta^2 + gamma^2) = {bound:.6g}: "
                + ("unstable (Markeev)" if unstable else "stable up to fourth-order terms")
            ),
        )
    if definite:
        return NonlinearVerdict(
            "formally_stable",
            **base,
            resonance=None,
            resonance_G=None,
            resonance_bound=None,
            explanation="no resonance up to order four and G sign-definite on r1, r2 >= 0: formal stability [Glimm]",
        )
    if abs(c.D) > 1e-9 * scale**2:
        return NonlinearVerdict(
            "stable_for_most_initial_conditions",
            **base,
            resonance=None,
            resonance_G=None,
            resonance_bound=None,
            explanation="no resonance up to order four and D = c11^2 - 4 c20 c02 != 0 (9): stable for most initial conditions",
        )
    return NonlinearVerdict(
        "undetermined",
        **base,
        resonance=None,
        resonance_G=None,
        resonance_bound=None,
        explanation="D = 0 within the numerical error: condition (9) fails, section 3 decides nothing",
    )

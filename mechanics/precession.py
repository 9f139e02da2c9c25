"""Stability in the first approximation of the cylindrical precession (seed 002, section 2.3).

The characteristic equation of the monodromy matrix X(2 pi) is rho^4 - a1 rho^3 + a2 rho^2 - a1 rho + 1 = 0
(the paper prints "rho_4 - alpha_1 rho_3 + alpha_2 rho_2" for rho^4 - a1 rho^3 + a2 rho^2: a typesetting slip),
a1 the trace of X(2 pi) and a2 the sum of its principal 2x2 minors.  It is stable in the first approximation
iff -2 < a2 < 6 and 4 (a2 - 2) < a1^2 < (a2 + 2)^2 / 4 [Lyapunov].  Since the inequalities are strict, a
point whose margin is within the integration error is reported as on a boundary and never called stable.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechanics.precession_hamiltonian import PrecessionParameters
from mechanics.precession_monodromy import FundamentalSolution, fundamental_solution, symplectic_defect


def characteristic_coefficients(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(a1, a2): the trace and the sum of principal 2x2 minors of X(2 pi) (section 2.3); X has shape (..., 4, 4)."""
    a1 = np.trace(X, axis1=-2, axis2=-1)
    a2 = np.zeros_like(a1)
    for i in range(4):
        for j in range(i + 1, 4):
            a2 = a2 + X[..., i, i] * X[..., j, j] - X[..., i, j] * X[..., j, i]
    return a1, a2


def stability_margin(a1, a2):
    """The smallest slack of the four strict inequalities of section 2.3; > 0 iff stable in the first approximation."""
    a1, a2 = np.asarray(a1), np.asarray(a2)
    return np.minimum.reduce([a2 + 2.0, 6.0 - a2, a1**2 - 4.0 * (a2 - 2.0), (a2 + 2.0) ** 2 / 4.0 - a1**2])


def z_values(a1, a2) -> tuple[np.ndarray, np.ndarray]:
    """z1, z2 = (a1 +- sqrt(a1^2 - 4 a2 + 8)) / 4 (before Table 2): the cosines of the multipliers' arguments."""
    root = np.sqrt(np.maximum(np.asarray(a1) ** 2 - 4.0 * np.asarray(a2) + 8.0, 0.0))
    return (a1 + root) / 4.0, (a1 - root) / 4.0


@dataclass(frozen=True)
class FirstApproximation:
    """The verdict of section 2.3 with its evidence."""

    stable: bool
    a1: float
    a2: float
    margin: float
    on_boundary: bool
    """True when |margin| is within the integration error: the strict test cannot be decided numerically."""


@dataclass(frozen=True)
class LinearAnalysis:
    """Monodromy matrix, its integration error and the first-approximation verdict."""

    params: PrecessionParameters
    solution: FundamentalSolution
    error_estimate: float
    """max |X_tight(2 pi) - X_loose(2 pi)| between tolerances rtol and 1000 rtol."""
    symplectic_defect: float
    first_approximation: FirstApproximation
    multipliers: np.ndarray

    @property
    def monodromy(self) -> np.ndarray:
        """X(2 pi)."""
        return self.solution.monodromy


def margin_tolerance(error_estimate: float, X: np.ndarray) -> float:
    """How far the margin can move under a matrix error `error_estimate` (first order in the error, with a floor)."""
    scale = max(1.0, float(np.max(np.abs(X)))) ** 3
    return max(1e-9, 100.0 * error_estimate * scale)


def first_approximation(X: np.ndarray, tolerance: float) -> FirstApproximation:
    """Section 2.3 test on X(2 pi), undecided (not stable) when the margin is within `tolerance`."""
    a1, a2 = (float(v) for v in characteristic_coefficients(X))
    margin = float(stability_margin(a1, a2))
    on_boundary = abs(margin) <= tolerance
    return FirstApproximation(stable=margin > tolerance, a1=a1, a2=a2, margin=margin, on_boundary=on_boundary)


def analyse_linear(params: PrecessionParameters, rtol: float = 1e-12, samples: int = 512) -> LinearAnalysis:
    """Monodromy X(2 pi) of (2), error controlled by a second integration at 1000 rtol, and its verdict."""
    tight = fundamental_solution(params, rtol=rtol, samples=samples)
    loose = fundamental_solution(params, rtol=rtol * 1e3, samples=8)
    error = float(np.max(np.abs(tight.monodromy - loose.monodromy)))
    X = tight.monodromy
    verdict = first_approximation(X, margin_tolerance(error, X))
    return LinearAnalysis(
        params=params,
        solution=tight,
        error_estimate=error,
        symplectic_defect=symplectic_defect(X),
        first_approximation=verdict,
        multipliers=np.linalg.eigvals(X),
    )


@dataclass(frozen=True)
class StabilityAnalysis:
    """Everything seed 002 computes at one point: the linear analysis, Table 2 lambdas, resonances, section 3."""

    linear: LinearAnalysis
    lambdas: object | None = None
    resonances: tuple = ()
    nonlinear: object | None = None


def analyse_stability(params: PrecessionParameters) -> StabilityAnalysis:
    """The full analysis of one point (alpha, e, beta) (sections 2.3 and 3)."""
    return StabilityAnalysis(linear=analyse_linear(params))

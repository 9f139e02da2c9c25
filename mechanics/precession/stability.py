"""Stability in the first approximation of the cylindrical precession (seed 002, section 2.3).

The characteristic equation of the monodromy matrix X(2 pi) is rho^4 - a1 rho^3 + a2 rho^2 - a1 rho + 1 = 0
(the paper prints "rho_4 - alpha_1 rho_3 + alpha_2 rho_2" for rho^4 - a1 rho^3 + a2 rho^2: a typesetting slip),
a1 the trace of X(2 pi) and a2 the sum of its principal 2x2 minors.  It is stable in the first approximation
iff -2 < a2 < 6 and 4 (a2 - 2) < a1^2 < (a2 + 2)^2 / 4 [Lyapunov].  Since the inequalities are strict, a
point whose slacks are within what the integration error can move them is reported as on a boundary
and never called stable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechanics.precession.hamiltonian import PrecessionParameters
from mechanics.precession.lambdas import Lambdas, floquet_modes
from mechanics.precession.monodromy import FundamentalSolution, fundamental_solution, symplectic_defect
from mechanics.precession.normal_form import nonlinear_verdict
from mechanics.precession.regions import figure1_region
from mechanics.precession.resonance import nearby_resonances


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
    """True when a slack is within its integration-error bound: the strict test cannot be decided numerically."""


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


def slacks(a1: float, a2: float) -> tuple[float, float, float, float]:
    """The four slacks of section 2.3: a2 + 2, 6 - a2, a1^2 - 4 (a2 - 2), (a2 + 2)^2 / 4 - a1^2."""
    return a2 + 2.0, 6.0 - a2, a1**2 - 4.0 * (a2 - 2.0), (a2 + 2.0) ** 2 / 4.0 - a1**2


def slack_tolerances(a1: float, a2: float, error: float, X: np.ndarray) -> tuple[float, float, float, float]:
    """How far each slack can move when every entry of X(2 pi) is off by at most `error` (gradient bound + square)."""
    scale = max(1.0, float(np.max(np.abs(X))))
    e1 = 4.0 * error  # a1 is a sum of 4 entries
    e2 = 12.0 * error * scale + 6.0 * error**2  # a2 is a sum of 6 minors of 2 products
    return (
        e2,
        e2,
        2 * abs(a1) * e1 + e1**2 + 4 * e2,
        abs(a2 + 2.0) / 2 * e2 + e2**2 / 4 + 2 * abs(a1) * e1 + e1**2,
    )


def first_approximation(X: np.ndarray, error: float) -> FirstApproximation:
    """Section 2.3 test on X(2 pi); a slack within what an entry error `error` can move it is undecided (not stable)."""
    a1, a2 = (float(v) for v in characteristic_coefficients(X))
    values = slacks(a1, a2)
    tols = slack_tolerances(a1, a2, error, X)
    margin = float(min(values))
    on_boundary = any(abs(v) <= t for v, t in zip(values, tols))
    stable = all(v > t for v, t in zip(values, tols))
    return FirstApproximation(stable=stable, a1=a1, a2=a2, margin=margin, on_boundary=on_boundary)


def analyse_linear(params: PrecessionParameters, rtol: float = 1e-12, samples: int = 512) -> LinearAnalysis:
    """Monodromy X(2 pi) of (2), error controlled by a second integration at 1000 rtol, and its verdict."""
    tight = fundamental_solution(params, rtol=rtol, samples=samples)
    loose = fundamental_solution(params, rtol=rtol * 1e3, samples=8)
    error = float(np.max(np.abs(tight.monodromy - loose.monodromy)))
    X = tight.monodromy
    verdict = first_approximation(X, max(error, 1e-13))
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


def lambdas_and_region(params: PrecessionParameters, linear: LinearAnalysis):
    """(Lambdas with the region I..X of Figure 1, FloquetModes) at a point stable in the first approximation, else None."""
    if not linear.first_approximation.stable:
        return None
    modes = floquet_modes(linear.solution, params)
    if modes is None:
        return None
    fa = linear.first_approximation
    z1, z2 = (float(z) for z in z_values(fa.a1, fa.a2))
    l1, l2 = modes.lambdas
    name: str | None
    note: str | None
    if params.beta == -1.0:
        region = figure1_region(l1, l2, params.e)
        if region is None:
            name, note = None, "no row of Table 2 fits the lambdas continued from e = 0"
        else:
            name, note = region.name, region.note
    else:
        name, note = None, "Table 2 and Figure 1 are for beta = -1"
    return Lambdas(lambda1=l1, lambda2=l2, z1=z1, z2=z2, region=name, region_note=note), modes


def analyse_stability(params: PrecessionParameters, window: float = 0.05) -> StabilityAnalysis:
    """The full analysis of one point (alpha, e, beta): sections 2.3 (Table 2) and 3.

    >>> a = analyse_stability(PrecessionParameters(alpha=1.2, e=0.1))
    >>> a.linear.first_approximation.stable, a.lambdas.region
    (True, 'III')
    """
    linear = analyse_linear(params)
    found = lambdas_and_region(params, linear)
    if found is None:
        return StabilityAnalysis(linear=linear)
    lambdas, modes = found
    resonances = nearby_resonances(lambdas.lambda1, lambdas.lambda2, window)
    return StabilityAnalysis(
        linear=linear,
        lambdas=lambdas,
        resonances=tuple(resonances),
        nonlinear=nonlinear_verdict(params, linear.solution, modes, resonances),
    )

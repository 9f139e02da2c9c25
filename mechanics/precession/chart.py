"""The stability chart in the (e, alpha) plane like Figures 1-3 of seed 002: the grid of verdicts, lambdas and regions.

Drawn by mechanics.drawing.precession_chart (unstable regions shaded, resonances drawn)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechanics.precession.hamiltonian import J4, PrecessionParameters
from mechanics.precession.lambdas import circular_modes
from mechanics.precession.monodromy import monodromy_grid
from mechanics.precession.regions import regions_from_fractions
from mechanics.precession.stability import characteristic_coefficients, stability_margin


@dataclass(frozen=True)
class ChartGrid:
    """The first-approximation verdict on a grid: stable[i, j] at alpha[i], e[j], and the fractional lambdas."""

    e: np.ndarray
    alpha: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    stable: np.ndarray
    frac_lambda: np.ndarray
    """shape (2, n_alpha, n_e): lambda_k mod 1 in (-1/2, 1/2], NaN where unstable or unassigned"""
    region: np.ndarray
    """shape (n_alpha, n_e): the region I..X of Figure 1 (object array), None where unstable or unassigned"""


def _fractional_lambdas(X: np.ndarray, alpha: np.ndarray, beta: float, stable: np.ndarray) -> np.ndarray:
    """lambda_k mod 1 from the Krein-positive eigenvectors of X(2 pi), mode k the dominant e = 0 mode at nu = 0."""
    n_a, n_e = stable.shape
    out = np.full((2, n_a, n_e), np.nan)
    values, vectors = np.linalg.eig(X)
    for i in range(n_a):
        base = circular_modes(PrecessionParameters(float(alpha[i]), 0.0, beta))
        if base is None:
            continue
        Ninv = np.linalg.inv(base.N)
        for j in np.nonzero(stable[i])[0]:
            vals, vecs = values[i, j], vectors[i, j]
            for idx in np.argsort(-vals.imag)[:2]:
                u, v = vecs[:, idx], vals[idx]
                if float(u.real @ J4 @ u.imag) < 0:
                    u, v = u.conj(), v.conjugate()
                y = Ninv @ u
                strength = [abs(y[m] - 1j * y[2 + m]) for m in range(2)]
                out[int(np.argmax(strength)), i, j] = np.angle(v) / (2 * np.pi)
    return out


def chart_grid(
    e_range: tuple[float, float],
    alpha_range: tuple[float, float],
    e_points: int,
    alpha_points: int,
    beta: float = -1.0,
    steps: int = 256,
    progress=None,
    lambdas: bool = True,
) -> ChartGrid:
    """Integrate every grid point at once (vectorised RK4) and apply the test of section 2.3."""
    e = np.linspace(*e_range, e_points)
    alpha = np.linspace(*alpha_range, alpha_points)
    A, E = np.meshgrid(alpha, e, indexing="ij")
    X = monodromy_grid(A, E, beta, steps=steps, progress=progress)
    a1, a2 = characteristic_coefficients(X)
    stable = stability_margin(a1, a2) > 0
    frac = _fractional_lambdas(X, alpha, beta, stable) if lambdas else np.full((2,) + stable.shape, np.nan)
    region = (
        regions_from_fractions(frac[0], frac[1], A, E)
        if beta == -1.0
        else np.full(stable.shape, None, dtype=object)
    )
    return ChartGrid(e=e, alpha=alpha, a1=a1, a2=a2, stable=stable, frac_lambda=frac, region=region)

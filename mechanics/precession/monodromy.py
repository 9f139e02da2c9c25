"""The fundamental matrix X of the linear system with Hamiltonian H2 (2) over one orbit, and its monodromy X(2 pi).

The independent variable of (2) is the true anomaly nu; we integrate in the eccentric anomaly E instead,
with d nu / d E = rho / sqrt(1 - e^2) and rho = 1 + e cos nu = (1 - e^2) / (1 - e cos E).  E = 2 pi at
nu = 2 pi, so X(2 pi) is the same matrix; the change balances the fast apogee (1/rho^2 terms of (2)) against
the perigee (the 3 (1 - alpha) rho term) and keeps the steps uniform up to e ~ 0.95.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from mechanics.precession.hamiltonian import J4, PrecessionParameters, h2_coefficients, h2_matrix

TWO_PI = 2.0 * np.pi


def rho_of_E(e, E):
    """rho = 1 + e cos nu = (1 - e^2) / (1 - e cos E) (Kepler orbit in eccentric anomaly)."""
    return (1.0 - e**2) / (1.0 - e * np.cos(E))


def nu_of_E(e, E):
    """True anomaly nu(E), continuous and increasing on the real line (nu = E at multiples of pi)."""
    half = np.arctan2(np.sqrt(1.0 + e) * np.sin(E / 2.0), np.sqrt(1.0 - e) * np.cos(E / 2.0))
    turns = np.round((E - 2.0 * half) / TWO_PI)
    return 2.0 * half + TWO_PI * turns


def dnu_dE(e, E):
    """d nu / d E = rho / sqrt(1 - e^2)."""
    return rho_of_E(e, E) / np.sqrt(1.0 - e**2)


def _scaled_coefficients(alpha, e, beta, E):
    """(d nu/d E) times the coefficients of H2 (2) at eccentric anomaly E, one array per coefficient."""
    rho = rho_of_E(e, E)
    g = rho / np.sqrt(1.0 - e**2)
    return tuple(g * c for c in h2_coefficients(alpha, e, beta, rho))


def _field(coefficients, X, out):
    """dX/dE = (d nu/dE) J S(nu) X into `out`, for states X of shape (4, 4, N) (rows q1, q2, p1, p2)."""
    c_pp, c_p2q1, c_p1q2, c_q1q1, c_q2q2 = (c[None, :] for c in coefficients)
    q1, q2, p1, p2 = X[0], X[1], X[2], X[3]
    np.multiply(c_pp, p1, out=out[0])
    out[0] += c_p1q2 * q2
    np.multiply(c_pp, p2, out=out[1])
    out[1] += c_p2q1 * q1
    np.multiply(c_q1q1, q1, out=out[2])
    out[2] += c_p2q1 * p2
    np.negative(out[2], out=out[2])
    np.multiply(c_q2q2, q2, out=out[3])
    out[3] += c_p1q2 * p1
    np.negative(out[3], out=out[3])
    return out


def monodromy_grid(
    alpha: np.ndarray,
    e: np.ndarray,
    beta: float | np.ndarray = -1.0,
    steps: int = 256,
    progress: Callable[[float], None] | None = None,
) -> np.ndarray:
    """X(2 pi) for many (alpha, e) at once: classical RK4 in E with `steps` uniform steps, vectorised over points.

    alpha, e (and beta) broadcast to one shape P; the answer has shape P + (4, 4).
    """
    alpha, e, beta = np.broadcast_arrays(
        np.asarray(alpha, float), np.asarray(e, float), np.asarray(beta, float)
    )
    shape = alpha.shape
    a, ee, b = alpha.ravel(), e.ravel(), beta.ravel()
    out = np.empty((a.size, 4, 4))
    chunks = range(0, a.size, CHUNK)
    for i, lo in enumerate(chunks):
        hi = min(lo + CHUNK, a.size)
        report = None if progress is None else (lambda f, i=i: progress((i + f) / len(chunks)))
        out[lo:hi] = _rk4_monodromy(a[lo:hi], ee[lo:hi], b[lo:hi], steps, report)
    return out.reshape(shape + (4, 4))


CHUNK = 16384
"""Points integrated together: small enough for the working arrays to stay in cache."""


def _rk4_monodromy(a, ee, b, steps, progress):
    """X(2 pi) by RK4 in E for 1-d arrays of parameters; the answer has shape (N, 4, 4)."""
    X0 = np.broadcast_to(np.eye(4)[:, :, None], (4, 4, a.size))
    return np.moveaxis(rk4_flow(a, ee, b, steps, X0, progress=progress), 2, 0)


def rk4_flow(a, ee, b, steps, X0, observer=None, progress=None):
    """X(2 pi) X0 by classical RK4 in E, for states X0 of shape (4, 4, N) and 1-d parameter arrays of size N.

    observer(n, X), if given, sees the state after step n (at E = 2 pi (n + 1) / steps); the answer is (4, 4, N).
    """
    X = np.array(X0, dtype=float, copy=True)
    k1, k2, k3, k4, Y = (np.empty_like(X) for _ in range(5))
    h = TWO_PI / steps
    start = _scaled_coefficients(a, ee, b, 0.0)
    for n in range(steps):
        E = n * h
        middle = _scaled_coefficients(a, ee, b, E + h / 2)
        end = _scaled_coefficients(a, ee, b, E + h)
        _field(start, X, k1)
        np.multiply(k1, h / 2, out=Y)
        Y += X
        _field(middle, Y, k2)
        np.multiply(k2, h / 2, out=Y)
        Y += X
        _field(middle, Y, k3)
        np.multiply(k3, h, out=Y)
        Y += X
        _field(end, Y, k4)
        k2 += k3
        k2 *= 2.0
        k1 += k2
        k1 += k4
        k1 *= h / 6.0
        X += k1
        start = end
        if observer is not None:
            observer(n, X)
        if progress is not None and (n % 32 == 31 or n == steps - 1):
            progress((n + 1) / steps)
    return X


@dataclass(frozen=True)
class FundamentalSolution:
    """X(E) sampled at uniform eccentric anomalies E_j = 2 pi j / samples, j = 0..samples, and X(2 pi)."""

    E: np.ndarray
    X: np.ndarray
    rtol: float

    @property
    def monodromy(self) -> np.ndarray:
        """X(2 pi), the monodromy matrix (section 2.3)."""
        return self.X[-1]


def fundamental_solution(
    params: PrecessionParameters, rtol: float = 1e-12, samples: int = 256
) -> FundamentalSolution:
    """X(E) on [0, 2 pi] by scipy DOP853 with relative and absolute tolerance `rtol` (section 2.3)."""
    e = params.e
    sq = np.sqrt(1.0 - e**2)

    def rhs(E, y):
        rho = (1.0 - e**2) / (1.0 - e * np.cos(E))
        A = (rho / sq) * (J4 @ h2_matrix(params, rho))
        return (A @ y.reshape(4, 4)).ravel()

    E = np.linspace(0.0, TWO_PI, samples + 1)
    sol = solve_ivp(rhs, (0.0, TWO_PI), np.eye(4).ravel(), method="DOP853", t_eval=E, rtol=rtol, atol=rtol)
    if not sol.success:  # pragma: no cover - DOP853 on a smooth linear system does not fail
        raise RuntimeError(f"integration failed: {sol.message}")
    return FundamentalSolution(E=E, X=sol.y.T.reshape(-1, 4, 4), rtol=rtol)


def symplectic_defect(X: np.ndarray) -> float:
    """max |X^T J X - J|: zero for an exact fundamental matrix of a Hamiltonian system."""
    return float(np.max(np.abs(X.T @ J4 @ X - J4)))

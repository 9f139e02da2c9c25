"""lambda_1, lambda_2 continued from e = 0 (Table 2) for many (alpha, e) at once, by the winding of det Z.

The rule of `precession.lambdas.floquet_modes`, vectorised over points: the Krein-positive eigenvectors u_1, u_2
of X(2 pi) give the Floquet solutions x_k(nu) = X(nu) u_k; in the e = 0 normal coordinates y = N0^-1 x of
(4)-(5) their components z_m = y_m - i y_(2+m) form a matrix Z(nu) that is never singular, and det Z winds
2 pi (lambda_1 + lambda_2) times over the orbit; with the band of lambda_1 - lambda_2 that fixes both
(`precession.lifts`).  One more RK4 pass integrates X(nu) U for the matrix U of the eigenvectors' real and
imaginary parts and accumulates the winding step by step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechanics.precession.circular import circular_frequencies
from mechanics.precession.hamiltonian import J4, PrecessionParameters
from mechanics.precession.lambdas import MAX_WINDING_STEP, circular_modes
from mechanics.precession.lifts import difference_band, lifted_lambdas
from mechanics.precession.monodromy import monodromy_grid, rk4_flow


@dataclass(frozen=True)
class LambdaGrid:
    """lambda_1 > lambda_2 at each point, NaN where the monodromy is not elliptic."""

    lambda1: np.ndarray
    lambda2: np.ndarray


def krein_positive_vectors(X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For X of shape (N, 4, 4): the two eigenvalues with Im > 0 and their eigenvectors scaled so Re u^T J Im u = 1.

    Returns (values (N, 2), vectors (N, 4, 2), elliptic (N,)): a value whose vector has Re u^T J Im u < 0 is
    replaced by its conjugate (and the vector by its conjugate), as in `lambdas._symplectic_pairs`.
    """
    finite = np.isfinite(X).all(axis=(1, 2))
    values, vectors = np.linalg.eig(np.where(finite[:, None, None], X, np.eye(4)))
    order = np.argsort(-values.imag, axis=1)[:, :2]
    v = np.take_along_axis(values, order, axis=1)
    u = np.take_along_axis(vectors, order[:, None, :], axis=2)
    kappa = np.einsum("nik,ij,njk->nk", u.real, J4, u.imag)
    flip = kappa < 0
    v = np.where(flip, v.conj(), v)
    u = np.where(flip[:, None, :], u.conj(), u)
    elliptic = (
        finite
        & (np.max(np.abs(np.abs(values) - 1.0), axis=1) < 1e-6)
        & (np.min(np.abs(values.imag), axis=1) > 1e-9)
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        u = u / np.sqrt(np.abs(kappa))[:, None, :]
    return v, u, elliptic


def circular_inverse_modes(alpha: np.ndarray, beta: float) -> tuple[np.ndarray, np.ndarray]:
    """N0^-1 of the e = 0 normal form (5) at each alpha (shape (N, 4, 4)) and whether it exists (alpha in the interval)."""
    out = np.full((alpha.size, 4, 4), np.nan)
    ok = np.zeros(alpha.size, bool)
    cache: dict[float, np.ndarray | None] = {}
    for i, a in enumerate(alpha):
        if not np.isfinite(a):
            continue
        if a not in cache:
            base = circular_modes(PrecessionParameters(float(a), 0.0, beta))
            cache[a] = None if base is None else np.linalg.inv(base.N)
        if cache[a] is not None:
            out[i], ok[i] = cache[a], True
    return out, ok


def lambda_grid(alpha, e, X: np.ndarray, beta: float = -1.0, steps: int = 256) -> LambdaGrid:
    """lambda_1, lambda_2 (continued from e = 0, as in Table 2) at points alpha, e (1-d) with monodromies X (N, 4, 4)."""
    alpha, e = np.asarray(alpha, float).ravel(), np.asarray(e, float).ravel()
    n = alpha.size
    lam = np.full((2, n), np.nan)
    values, vectors, elliptic = krein_positive_vectors(X)
    Ninv, has_base = circular_inverse_modes(alpha, beta)
    idx = np.nonzero(elliptic & has_base)[0]
    if idx.size == 0:
        return LambdaGrid(lam[0], lam[1])
    u = vectors[idx]  # (M, 4, 2)
    Ni = Ninv[idx]
    U = np.concatenate([u.real, u.imag], axis=2)  # columns Re u_1, Re u_2, Im u_1, Im u_2

    def det_z(Xs):
        x = Xs[:, :, :2] + 1j * Xs[:, :, 2:]  # (M, 4, 2): the two complex Floquet solutions
        y = np.einsum("nij,njk->nik", Ni, x)
        z = y[:, :2, :] - 1j * y[:, 2:, :]  # Z[n, m, k]: mode m of solution k
        return z[:, 0, 0] * z[:, 1, 1] - z[:, 0, 1] * z[:, 1, 0]

    state = {"det": det_z(U), "turn": np.zeros(idx.size), "step": np.zeros(idx.size)}

    def observe(_, Xt):
        d = det_z(np.moveaxis(Xt, 2, 0))
        with np.errstate(invalid="ignore", divide="ignore"):
            step = np.angle(d / state["det"])
        state["turn"] += step
        state["step"] = np.maximum(state["step"], np.abs(step))
        state["det"] = d

    rk4_flow(alpha[idx], e[idx], np.full(idx.size, beta), steps, np.moveaxis(U, 0, 2), observer=observe)
    total = np.where(state["step"] <= MAX_WINDING_STEP, state["turn"] / (2 * np.pi), np.nan)
    fractions = np.angle(values[idx]) / (2 * np.pi)  # (M, 2)
    whole, _ = lifted_lambdas(fractions, total, _bands(alpha[idx], beta))
    lam[0, idx] = whole[:, 0]
    lam[1, idx] = whole[:, 1]
    return LambdaGrid(lam[0], lam[1])


def _bands(alpha: np.ndarray, beta: float) -> np.ndarray:
    """floor(omega_1 + omega_2) at e = 0 for each alpha (`lifts.difference_band`); NaN off the e = 0 interval."""
    out = np.full(alpha.size, np.nan)
    for i, a in enumerate(alpha):
        w = circular_frequencies(float(a), beta)
        if w is not None:
            out[i] = difference_band(*w)
    return out


def lambdas_at(alpha, e, beta: float = -1.0, steps: int = 512) -> LambdaGrid:
    """lambda_1, lambda_2 continued from e = 0 at the points (alpha, e) (1-d arrays), all integrated at once."""
    alpha, e = np.broadcast_arrays(np.asarray(alpha, float).ravel(), np.asarray(e, float).ravel())
    X = monodromy_grid(alpha, e, beta, steps=steps)
    return lambda_grid(alpha, e, X, beta=beta, steps=steps)

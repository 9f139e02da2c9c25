"""lambda_1, lambda_2 of the normal form H2 = lambda_1 r_1 + lambda_2 r_2 (section 2.3, before Table 2).

The monodromy matrix fixes lambda_k only modulo 1.  The paper fixes the integers by continuity in e from
lambda_1 = omega_1, lambda_2 = -omega_2 at e = 0 (5).  Two invariants of the Floquet solutions do it at one point
(`precession.lifts`): the winding of det Z, Z the components q' - i p' of the two Krein-positive Floquet solutions
in the e = 0 normal coordinates of (4)-(5), is 2 pi (lambda_1 + lambda_2); lambda_1 - lambda_2 stays in the unit
interval omega_1 + omega_2 has at e = 0.  lambda_1 is the larger of the two.
Table 2 and the regions of Figure 1 are in `precession.regions`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechanics.precession.hamiltonian import J4, PrecessionParameters, h2_matrix
from mechanics.precession.lifts import difference_band, lifted_lambdas, winding
from mechanics.precession.monodromy import FundamentalSolution


@dataclass(frozen=True)
class NormalModes:
    """A real symplectic N with N^-1 (flow) N = rotation by lambda_k in the planes (q_k, p_k), columns q1, q2, p1, p2."""

    N: np.ndarray
    lambdas: tuple[float, float]


def _symplectic_pairs(vectors: np.ndarray, values: np.ndarray) -> list[tuple[complex, np.ndarray]]:
    """From eigenpairs of a real (infinitesimally) symplectic matrix, one vector per conjugate pair with Re u^T J Im u > 0."""
    chosen = []
    for idx in np.argsort(-values.imag)[:2]:
        u = vectors[:, idx]
        kappa = float(u.real @ J4 @ u.imag)
        if kappa < 0:
            u, val = u.conj(), values[idx].conjugate()
            kappa = -kappa
        else:
            val = values[idx]
        chosen.append((val, u / np.sqrt(kappa)))
    return chosen


def circular_modes(params: PrecessionParameters) -> NormalModes | None:
    """The e = 0 change (4) to H2 = 1/2 lambda_1 (q1'^2 + p1'^2) + 1/2 lambda_2 (q2'^2 + p2'^2) (5); None if not elliptic."""
    A = J4 @ h2_matrix(PrecessionParameters(params.alpha, 0.0, params.beta), 1.0)
    values, vectors = np.linalg.eig(A)
    if np.max(np.abs(values.real)) > 1e-9 or np.min(np.abs(values)) < 1e-9:
        return None
    pairs = _symplectic_pairs(vectors, values)
    # the flow q' = lam p, p' = -lam q has solution e^{i lam nu}(1, i): eigenvalue i lam on u = N_q + i N_p
    lams = [float(v.imag) for v, _ in pairs]
    order = sorted(range(2), key=lambda k: -lams[k])  # lambda_1 = omega_1 > 0 > lambda_2 = -omega_2
    N = np.empty((4, 4))
    for slot, k in enumerate(order):
        N[:, slot], N[:, 2 + slot] = pairs[k][1].real, pairs[k][1].imag
    return NormalModes(N=N, lambdas=(lams[order[0]], lams[order[1]]))


@dataclass(frozen=True)
class Lambdas:
    """lambda_1, lambda_2 (continued from e = 0), z1, z2, and the region I..X of Figure 1 (Table 2)."""

    lambda1: float
    lambda2: float
    z1: float
    z2: float
    region: str | None
    region_note: str | None


@dataclass(frozen=True)
class FloquetModes:
    """The real symplectic N with X(2 pi) = N R(2 pi lambda) N^-1, columns ordered as lambda_1, lambda_2."""

    N: np.ndarray
    lambdas: tuple[float, float]


MAX_WINDING_STEP = 1.0
"""The largest turn of det Z between two samples (radians) for its winding to be counted; pi would be ambiguous."""


def floquet_modes(solution: FundamentalSolution, params: PrecessionParameters) -> FloquetModes | None:
    """lambda_k from the winding of det Z and the band of lambda_1 - lambda_2 (`lifts`); None if not elliptic."""
    base = circular_modes(params)
    if base is None:
        return None
    M = solution.monodromy
    values, vectors = np.linalg.eig(M)
    if np.max(np.abs(np.abs(values) - 1.0)) > 1e-6 or np.min(np.abs(values.imag)) < 1e-9:
        return None
    pairs = _symplectic_pairs(vectors, values)
    U = np.stack([u for _, u in pairs], axis=1)  # (4, 2): the Krein-positive eigenvectors
    y = np.einsum("ij,tjk,kl->til", np.linalg.inv(base.N), solution.X, U)  # modal coordinates along the orbit
    Z = y[:, :2, :] - 1j * y[:, 2:, :]
    total, step = winding(np.linalg.det(Z))
    if step > MAX_WINDING_STEP:
        raise ValueError(f"det Z turns {step:.2f} rad between samples: sample the orbit more finely")
    fractions = np.array([np.angle(v) / (2 * np.pi) for v, _ in pairs])
    lam, first = lifted_lambdas(fractions, total, difference_band(base.lambdas[0], -base.lambdas[1]))
    N = np.empty((4, 4))
    for m, k in enumerate((int(first), 1 - int(first))):
        N[:, m], N[:, 2 + m] = U[:, k].real, U[:, k].imag
    return FloquetModes(N=N, lambdas=(float(lam[0]), float(lam[1])))

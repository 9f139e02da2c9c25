"""lambda_1, lambda_2 of the normal form H2 = lambda_1 r_1 + lambda_2 r_2 and the region of Figure 1 (Table 2).

The monodromy matrix fixes lambda_k only modulo 1.  The paper fixes the integers by continuity in e from
lambda_1 = omega_1, lambda_2 = -omega_2 at e = 0 (5).  We compute that continuation directly: the Floquet
solution x(nu) = X(nu) u of each multiplier, written in the e = 0 normal coordinates of (4)-(5), has a
rotating component q' - i p' whose winding over the orbit is 2 pi lambda (exactly lambda = omega at e = 0).
Table 2 is then used as the paper uses it: its row whose formulas reproduce these lambdas is the region.
Regions VII and X have the same formulas (the paper says so); they are told apart only by connectivity.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mechanics.precession_hamiltonian import J4, PrecessionParameters, h2_matrix
from mechanics.precession_monodromy import FundamentalSolution


@dataclass(frozen=True)
class Table2Row:
    """lambda_1 = n1 + s1 arccos(z_i1) / 2 pi, lambda_2 = n2 + s2 arccos(z_i2) / 2 pi in one region (Table 2)."""

    region: str
    n1: int
    s1: int
    i1: int
    n2: int
    s2: int
    i2: int

    def lambdas(self, z1: float, z2: float) -> tuple[float, float]:
        """The row's formulas at z1, z2."""
        z = {1: z1, 2: z2}
        acos = lambda v: float(np.arccos(np.clip(v, -1.0, 1.0))) / (2 * np.pi)  # noqa: E731
        return self.n1 + self.s1 * acos(z[self.i1]), self.n2 + self.s2 * acos(z[self.i2])


TABLE_2 = (
    Table2Row("I", 1, +1, 2, -1, -1, 1),
    Table2Row("II", 2, -1, 2, -1, -1, 1),
    Table2Row("III", 2, +1, 2, -1, +1, 1),
    Table2Row("IV", 3, -1, 2, -1, +1, 1),
    Table2Row("V", 3, -1, 1, -1, +1, 2),
    Table2Row("VI", 3, -1, 1, 0, -1, 2),
    Table2Row("VII", 3, +1, 1, 0, -1, 2),
    Table2Row("VIII", 3, +1, 2, 0, -1, 1),
    Table2Row("IX", 4, -1, 2, 0, -1, 1),
)
"""Table 2 of seed 002, transcribed (region X uses the formulas of VII)."""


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
    """lambda_1, lambda_2 (continued from e = 0), z1, z2, and the region of Table 2."""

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


def floquet_modes(solution: FundamentalSolution, params: PrecessionParameters) -> FloquetModes | None:
    """lambda_k by the winding of the Floquet solutions in the e = 0 normal coordinates; None if not elliptic."""
    base = circular_modes(params)
    if base is None:
        return None
    M = solution.monodromy
    values, vectors = np.linalg.eig(M)
    if np.max(np.abs(np.abs(values) - 1.0)) > 1e-6 or np.min(np.abs(values.imag)) < 1e-9:
        return None
    pairs = _symplectic_pairs(vectors, values)
    Ninv = np.linalg.inv(base.N)
    windings: dict[int, float] = {}
    columns: dict[int, np.ndarray] = {}
    for value, u in pairs:
        y = np.einsum("ij,tjk,k->ti", Ninv, solution.X, u)  # modal coordinates along the orbit
        best = None
        for m in range(2):
            z = y[:, m] - 1j * y[:, 2 + m]
            strength = float(np.min(np.abs(z)))
            if best is None or strength > best[0]:
                steps = np.angle(z[1:] / z[:-1])
                best = (strength, m, float(np.sum(steps)) / (2 * np.pi))
        _, m, winding = best
        fraction = float(np.angle(value)) / (2 * np.pi)
        windings[m] = fraction + round(winding - fraction)
        columns[m] = u
    if len(windings) != 2:
        return None
    N = np.empty((4, 4))
    for m in range(2):
        N[:, m], N[:, 2 + m] = columns[m].real, columns[m].imag
    return FloquetModes(N=N, lambdas=(windings[0], windings[1]))


def table2_region(lambda1: float, lambda2: float, z1: float, z2: float, tol: float = 1e-6) -> str | None:
    """The row of Table 2 whose formulas give (lambda1, lambda2), None if none does."""
    for row in TABLE_2:
        l1, l2 = row.lambdas(z1, z2)
        if abs(l1 - lambda1) < tol and abs(l2 - lambda2) < tol:
            return row.region
    return None

"""Square quadratic systems in floating point, evaluated over a batch of points: f(x) = c + L x + x^T H x / 2."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from groebner.system import System


@dataclass(frozen=True)
class Quadratic:
    """Equations f_e(x) = c_e + sum_j L_ej x_j + 1/2 sum_jk H_ejk x_j x_k, with H_e symmetric (complex doubles)."""

    c: np.ndarray  # (m,)
    L: np.ndarray  # (m, n)
    H: np.ndarray  # (m, n, n)

    @property
    def shape(self) -> tuple[int, int]:
        return self.L.shape

    @staticmethod
    def of(system: System) -> Quadratic:
        """The floating-point form of an exact system of degree at most 2 (coefficients rounded to doubles)."""
        m, n = len(system.equations), system.nvars
        c, L, H = np.zeros(m, complex), np.zeros((m, n), complex), np.zeros((m, n, n), complex)
        for e, f in enumerate(system.equations):
            for mono, coeff in f.terms:
                idx = [i for i, k in enumerate(mono) for _ in range(k)]
                if len(idx) > 2:
                    raise ValueError("the homotopy engine takes systems of degree at most 2")
                if not idx:
                    c[e] += float(coeff)
                elif len(idx) == 1:
                    L[e, idx[0]] += float(coeff)
                else:
                    j, k = idx
                    H[e, j, k] += float(coeff)
                    H[e, k, j] += float(coeff)
        return Quadratic(c, L, H)

    def scaled(self, factor: complex) -> Quadratic:
        return Quadratic(self.c * factor, self.L * factor, self.H * factor)

    def plus(self, other: Quadratic) -> Quadratic:
        return Quadratic(self.c + other.c, self.L + other.L, self.H + other.H)

    def value_jacobian(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """f and its Jacobian at each row of x (B, n): shapes (B, m), (B, m, n)."""
        m, n = self.L.shape
        Hx = (x @ self._H_rows).reshape(len(x), m, n)
        J = Hx + self.L
        f = self.c + x @ self.L.T + 0.5 * np.einsum("bej,bj->be", Hx, x)
        return f, J

    @cached_property
    def _H_rows(self) -> np.ndarray:
        """H as an (n, m n) matrix: x @ it is (H_e x)_j for every e, j in one product."""
        m, n = self.L.shape
        return np.ascontiguousarray(self.H.reshape(m * n, n).T)

    def value(self, x: np.ndarray) -> np.ndarray:
        return self.value_jacobian(x)[0]


def total_degree_start(n: int) -> Quadratic:
    """g_i(x) = x_i^2 - 1: the start system of a total-degree homotopy for n quadrics (2^n solutions, x_i = +-1)."""
    H = np.zeros((n, n, n), complex)
    for i in range(n):
        H[i, i, i] = 2.0
    return Quadratic(-np.ones(n, complex), np.zeros((n, n), complex), H)


def total_degree_solutions(n: int) -> np.ndarray:
    """All 2^n sign vectors: the solutions of `total_degree_start`."""
    k = np.arange(2**n)[:, None]
    return np.where((k >> np.arange(n)[None, :]) & 1, -1.0, 1.0).astype(complex)

"""Homotopies H(x, t) = sum_k t^k P_k(x), each P_k quadratic: t = 0 is the start, t = 1 the target.

Total degree (Sommese-Wampler 2005, sec. 8.4): H = (1 - t) gamma G + t F with G_i = x_i^2 - 1 and a random complex
gamma (the gamma trick): for all but finitely many arguments of gamma no path meets a singular point for t < 1, and
every isolated solution of F is the end of a path. A coefficient-parameter homotopy (ibid., ch. 7) whose
coefficients are polynomial in t along its parameter path has the same form, with more parts. `projective` puts a
homotopy on a random affine chart of projective space (ibid., sec. 3.7), where paths to large or infinite
solutions stay well conditioned.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from homotopy.quadratic import Quadratic, total_degree_start

Terms = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""(equation, a, b, coefficients in t): the terms c(t) x_a x_b, with -1 for an absent factor."""


@dataclass(frozen=True)
class Homotopy:
    """H(x, t) = sum_k t^k parts[k](x): the parts share their coefficients across paths, t is per path."""

    parts: tuple[Quadratic, ...]

    @cached_property
    def terms(self) -> Terms:
        """The nonzero terms of all parts, each with its polynomial in t (the compiled tracker's input)."""
        K = len(self.parts)
        m, n = self.parts[0].shape
        coef: dict[tuple[int, int, int], np.ndarray] = {}

        def put(key: tuple[int, int, int], k: int, v: complex) -> None:
            coef.setdefault(key, np.zeros(K, complex))[k] += v

        for k, P in enumerate(self.parts):
            for e in np.flatnonzero(P.c):
                put((int(e), -1, -1), k, P.c[e])
            for e, j in zip(*np.nonzero(P.L)):
                put((int(e), int(j), -1), k, P.L[e, j])
            for e, j, i in zip(*np.nonzero(P.H)):
                if j < i:
                    put((int(e), int(j), int(i)), k, P.H[e, j, i])
                elif j == i:
                    put((int(e), int(j), int(j)), k, P.H[e, j, j] / 2)
        keys = sorted(coef)
        return (
            np.array([e for e, _, _ in keys], np.int64),
            np.array([a for _, a, _ in keys], np.int64),
            np.array([b for _, _, b in keys], np.int64),
            np.array([coef[k] for k in keys], complex).reshape(len(keys), K),
        )

    def evaluate(self, x: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """H, dH/dx and dH/dt at rows of x (B, n) and times t (B,), in numpy (the compiled tracker's reference)."""
        H = Hx = Ht = None
        for k, part in enumerate(self.parts):
            f, J = part.value_jacobian(x)
            tk = t[:, None] ** k
            H = f * tk if H is None else H + f * tk
            Hx = J * tk[:, :, None] if Hx is None else Hx + J * tk[:, :, None]
            if k:
                d = f * (k * t[:, None] ** (k - 1))
                Ht = d if Ht is None else Ht + d
        assert H is not None and Hx is not None
        return H, Hx, (np.zeros_like(H) if Ht is None else Ht)


def between(P: Quadratic, Q: Quadratic) -> Homotopy:
    """(1 - t) P + t Q = P + t (Q - P): the straight line from the system P to the system Q."""
    return Homotopy((P, Q.plus(P.scaled(-1.0))))


def total_degree(target: Quadratic, gamma: complex) -> Homotopy:
    """(1 - t) gamma G + t F, G the x_i^2 - 1 start system."""
    return between(total_degree_start(target.shape[1]).scaled(gamma), target)


def random_gamma(rng: np.random.Generator) -> complex:
    """A point of the unit circle drawn at random: the gamma of the gamma trick."""
    return complex(np.exp(2j * np.pi * rng.random()))


def homogenized(P: Quadratic) -> Quadratic:
    """P's quadrics in X = (x0, x): c x0^2 + x0 L x + x^T H x / 2 (one more unknown, no new equation)."""
    m, n = P.shape
    H = np.zeros((m, n + 1, n + 1), complex)
    H[:, 0, 0] = 2 * P.c
    H[:, 0, 1:] = P.L
    H[:, 1:, 0] = P.L
    H[:, 1:, 1:] = P.H
    return Quadratic(np.zeros(m, complex), np.zeros((m, n + 1), complex), H)


@dataclass(frozen=True)
class Chart:
    """The affine chart a . X = 1 of projective space: lift x to X = (1, x) / (a . (1, x)), drop X to X[1:] / X[0]."""

    a: np.ndarray

    @staticmethod
    def random(n: int, rng: np.random.Generator) -> Chart:
        return Chart(rng.normal(size=n + 1) + 1j * rng.normal(size=n + 1))

    def lift(self, x: np.ndarray) -> np.ndarray:
        X = np.hstack([np.ones((len(x), 1), complex), x])
        return X / (X @ self.a)[:, None]

    @staticmethod
    def drop(X: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            return X[:, 1:] / X[:, :1]


def projective(h: Homotopy, chart: Chart) -> Homotopy:
    """h homogenized, with the chart's equation a . X - 1 = 0 (in the part of t^0) as its last row."""
    parts = []
    for k, P in enumerate(h.parts):
        Ph = homogenized(P)
        n1 = Ph.shape[1]
        row_c = np.array([-1.0 if k == 0 else 0.0], complex)
        row_L = (chart.a if k == 0 else np.zeros(n1, complex))[None, :]
        parts.append(
            Quadratic(
                np.concatenate([Ph.c, row_c]),
                np.vstack([Ph.L, row_L]),
                np.concatenate([Ph.H, np.zeros((1, n1, n1), complex)]),
            )
        )
    return Homotopy(tuple(parts))

"""Resonances n1 lambda_1 + n2 lambda_2 = N: generating points on the axis e = 0 (Tables 1 and 3) and nearby ones.

At e = 0, lambda_1 = omega_1 and lambda_2 = -omega_2 (5), so a resonance is n1 omega_1 - n2 omega_2 = N with the
frequencies of (3).  Second order: omega_1 - omega_2 = N, 2 omega_1 = N, 2 omega_2 = N (Table 1, theorem of
Krein-Gelfand-Lidskii); fourth order: |n1| + |n2| = 4 (Table 3).  Where one frequency alone is resonant,
m omega_k = N, substituting omega^2 = N^2/m^2 into (3) leaves a quadratic in alpha: the closed forms of the tables.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy.optimize import brentq

from mechanics.precession.circular import (
    ALPHA,
    characteristic_polynomial,
    circular_frequencies,
    lower_stability_bound,
)
from mechanics.precession.floquet_grid import lambdas_at


@dataclass(frozen=True)
class Resonance:
    """n1 lambda_1 + n2 lambda_2 = N (7), with its order |n1| + |n2| and the detuning at the point."""

    n1: int
    n2: int
    N: int
    order: int
    detuning: float


@dataclass(frozen=True)
class GeneratingPoint:
    """A point alpha_0 on the axis e = 0 where n1 lambda_1 + n2 lambda_2 = N holds (Tables 1, 3)."""

    n1: int
    n2: int
    N: int
    alpha0: float
    closed_form: str | None


def _detuning(n1: int, n2: int, N: int, beta: float):
    """alpha -> n1 omega_1 - n2 omega_2 - N at e = 0, NaN outside the interval of (3)."""

    def f(alpha: float) -> float:
        w = circular_frequencies(alpha, beta)
        return float("nan") if w is None else n1 * w[0] - n2 * w[1] - N

    return f


def _single_frequency_closed_forms(m: int, N: int, beta: float) -> list[sp.Expr]:
    """Real roots alpha of (3) with omega^2 = (N/m)^2, exactly (quadratics for beta = -1)."""
    b, c = characteristic_polynomial(sp.nsimplify(beta))
    w2 = sp.Rational(N, m) ** 2
    return [r for r in sp.solve(sp.expand(w2**2 - b * w2 + c), ALPHA) if r.is_real]


def generating_points(
    n1: int, n2: int, N: int, beta: float = -1.0, samples: int = 4000
) -> list[GeneratingPoint]:
    """All alpha_0 in the e = 0 interval of stability with n1 omega_1 - n2 omega_2 = N (Tables 1 and 3)."""
    low = lower_stability_bound(beta)
    f = _detuning(n1, n2, N, beta)
    points: list[GeneratingPoint] = []
    if n1 == 0 or n2 == 0:
        m, k = (n1, 0) if n2 == 0 else (-n2, 1)
        for root in _single_frequency_closed_forms(abs(m), abs(N), beta):
            value = float(root)
            w = circular_frequencies(value, beta) if low < value <= 2 + 1e-15 else None
            if w is not None and abs(m * w[k] - N) < 1e-9:
                points.append(GeneratingPoint(n1, n2, N, value, sp.sstr(sp.radsimp(root))))
        return sorted(points, key=lambda p: p.alpha0)
    grid = np.linspace(low + 1e-9, 2.0, samples)
    values = np.array([f(a) for a in grid])
    for i in range(samples - 1):
        if values[i] == 0.0:
            points.append(GeneratingPoint(n1, n2, N, float(grid[i]), None))
        elif values[i] * values[i + 1] < 0:
            points.append(GeneratingPoint(n1, n2, N, brentq(f, grid[i], grid[i + 1], xtol=1e-14), None))
    return _with_rational_forms(points)


def _with_rational_forms(points: list[GeneratingPoint]) -> list[GeneratingPoint]:
    """Name a root that is a small rational exactly (alpha_0 = 1 of Table 1)."""
    named = []
    for p in points:
        q = sp.nsimplify(p.alpha0, tolerance=1e-11, rational=True)
        exact = q.q <= 12 and abs(float(q) - p.alpha0) < 1e-11
        named.append(GeneratingPoint(p.n1, p.n2, p.N, p.alpha0, sp.sstr(q) if exact else None))
    return named


def second_order_relations(N_max: int = 8) -> list[tuple[int, int, int]]:
    """Table 1's relations as (n1, n2, N) in lambdas: omega_1 - omega_2 = N, 2 omega_1 = N, 2 omega_2 = N."""
    rel = [(1, 1, N) for N in range(N_max)]
    rel += [(2, 0, N) for N in range(N_max)]
    rel += [(0, 2, -N) for N in range(N_max)]
    return rel


def table1(beta: float = -1.0) -> list[GeneratingPoint]:
    """The generating points of parametric resonance on e = 0, in increasing alpha_0 (Table 1)."""
    low = lower_stability_bound(beta)
    points = [p for rel in second_order_relations() for p in generating_points(*rel, beta=beta)]
    points.append(GeneratingPoint(1, 1, 0, low, None))
    return sorted(points, key=lambda p: p.alpha0)


def fourth_order_relations(N_max: int = 16) -> list[tuple[int, int, int]]:
    """All (n1, n2, N) with |n1| + |n2| = 4, n1 >= 0 (n2 > 0 when n1 = 0)."""
    pairs = [(4, 0), (3, 1), (3, -1), (2, 2), (2, -2), (1, 3), (1, -3), (0, 4)]
    return [(n1, n2, N) for n1, n2 in pairs for N in range(-N_max, N_max + 1)]


def table3(beta: float = -1.0) -> list[GeneratingPoint]:
    """The generating points alpha^(0) of fourth-order resonance curves on e = 0 (Table 3), in increasing alpha.

    Left out, as in the paper: relations with n1, n2, N all even (twice a second-order relation of Table 1),
    and the points alpha = 1 (multiple second-order resonance) and alpha = 2 (omega_2 = 0, the boundary).
    The curves leave these points as alpha = alpha^(0) + alpha^(2) e^2 + ... (`resonance_curve`); all 29
    alpha^(2) of Table 3 come out to its 6 digits except row 11 (lambda_1 + 3 lambda_2 = 0), printed 0.010792,
    which is -0.107920: the sign and one decimal place are lost (tests/models/precession/test_precession_table3.py).
    """
    points = [
        p
        for rel in fourth_order_relations()
        if not all(v % 2 == 0 for v in rel)
        for p in generating_points(*rel, beta=beta, samples=1500)
    ]
    special = [1.0, 2.0]
    return sorted(
        (p for p in points if min(abs(p.alpha0 - s) for s in special) > 1e-9), key=lambda p: p.alpha0
    )


def nearby_resonances(lambda1: float, lambda2: float, window: float = 0.05) -> list[Resonance]:
    """Second- and fourth-order relations (7) with |n1 lambda_1 + n2 lambda_2 - N| < window, closest first."""
    pairs = [
        (2, 0),
        (1, 1),
        (1, -1),
        (0, 2),
        (4, 0),
        (3, 1),
        (3, -1),
        (2, 2),
        (2, -2),
        (1, 3),
        (1, -3),
        (0, 4),
    ]
    found = []
    for n1, n2 in pairs:
        value = n1 * lambda1 + n2 * lambda2
        N = int(round(value))
        if abs(value - N) < window:
            found.append(Resonance(n1, n2, N, abs(n1) + abs(n2), float(value - N)))
    return sorted(found, key=lambda r: abs(r.detuning))


def resonance_curve(
    n1, n2, N, alpha0, e, steps: int = 2048, iterations: int = 4, beta: float = -1.0
) -> np.ndarray:
    """alpha on the resonance curve n1 lambda_1 + n2 lambda_2 = N at eccentricity e, by Newton's method from alpha0.

    All arguments broadcast: many curves and eccentricities are integrated together (vectorised RK4 with `steps`
    steps, lambdas continued from e = 0); NaN where the curve leaves the stable region before Newton settles.
    """
    n1, n2, N, alpha, e = (np.array(v, dtype=float) for v in np.broadcast_arrays(n1, n2, N, alpha0, e))
    shape = alpha.shape
    n1, n2, N, alpha, e = (
        np.tile(v.ravel(), 2) for v in (n1, n2, N, alpha, e)
    )  # each point and a shifted copy
    h = np.repeat([0.0, 1e-6], int(np.prod(shape)))
    for _ in range(iterations):
        lam = lambdas_at(alpha + h, e, beta, steps)
        d = (n1 * lam.lambda1 + n2 * lam.lambda2 - N).reshape(2, -1)
        step = d[0] / ((d[1] - d[0]) / 1e-6)
        alpha = alpha - np.tile(step, 2)
    return alpha[: alpha.size // 2].reshape(shape)

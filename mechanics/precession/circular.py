"""The circular orbit e = 0: characteristic equation (3), frequencies omega_1 > omega_2 and its stability interval.

The polynomial is derived here from H2 (2) at e = 0 (det(J S - lambda I)) rather than copied; at beta = -1
it is (3), lambda^4 + (alpha^2 + 5 alpha - 1) lambda^2 - 2 (alpha + 1)(alpha - 2) (checked by the tests).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp
from scipy.optimize import brentq

ALPHA = sp.Symbol("alpha", positive=True)
LAM = sp.Symbol("lambda")


@lru_cache(maxsize=16)
def characteristic_polynomial(beta: sp.Rational = sp.Integer(-1)) -> tuple[sp.Expr, sp.Expr]:
    """(b, c) with det(J S - lambda I) = lambda^4 + b lambda^2 + c at e = 0, as polynomials in alpha (3)."""
    a, be = ALPHA, sp.nsimplify(beta)
    S = sp.zeros(4, 4)
    S[0, 0] = a**2 * be**2 - a * be - 3 * (1 - a)
    S[1, 1] = a * be
    S[2, 2] = S[3, 3] = 1
    S[0, 3] = S[3, 0] = a * be - 1
    S[1, 2] = S[2, 1] = 1
    J = sp.Matrix([[0, 0, 1, 0], [0, 0, 0, 1], [-1, 0, 0, 0], [0, -1, 0, 0]])
    poly = sp.Poly(sp.expand((J * S - LAM * sp.eye(4)).det()), LAM)
    assert poly.coeff_monomial(LAM**3) == 0 and poly.coeff_monomial(LAM) == 0
    return sp.expand(poly.coeff_monomial(LAM**2)), sp.expand(poly.coeff_monomial(1))


@lru_cache(maxsize=16)
def _numeric(beta: float):
    b, c = characteristic_polynomial(sp.nsimplify(beta))
    return sp.lambdify(ALPHA, b, "math"), sp.lambdify(ALPHA, c, "math")


def circular_frequencies(alpha: float, beta: float = -1.0) -> tuple[float, float] | None:
    """(omega_1, omega_2), omega_1 >= omega_2 >= 0, when (3) has only roots +- i omega_k; None otherwise."""
    fb, fc = _numeric(float(beta))
    b, c = fb(alpha), fc(alpha)
    disc = b * b - 4.0 * c
    if disc < 0 or c < 0 or b < 0:
        return None
    root = np.sqrt(disc)
    w1sq, w2sq = (b + root) / 2.0, max((b - root) / 2.0, 0.0)
    return float(np.sqrt(w1sq)), float(np.sqrt(w2sq))


def lower_stability_bound(beta: float = -1.0) -> float:
    """The alpha where the discriminant of (3) in lambda^2 vanishes: omega_1 = omega_2, the left end of stability at e = 0."""
    fb, fc = _numeric(float(beta))
    disc = lambda a: fb(a) ** 2 - 4.0 * fc(a)  # noqa: E731
    grid = np.linspace(1e-3, 2.0, 2001)
    values = [disc(a) for a in grid]
    roots = [
        brentq(disc, grid[i], grid[i + 1], xtol=1e-15)
        for i in range(len(grid) - 1)
        if values[i] * values[i + 1] < 0
    ]
    return float(max(roots))

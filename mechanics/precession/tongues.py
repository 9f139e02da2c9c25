"""The tongues of parametric resonance of Table 1 at a given e > 0: their edges in alpha, found on the monodromy.

On an edge of the tongue 2 omega_k = N two multipliers meet at (-1)^N, so the characteristic polynomial
P(rho) = rho^4 - a1 rho^3 + a2 rho^2 - a1 rho + 1 (section 2.3) vanishes there: P(1) = 2 - 2 a1 + a2,
P(-1) = 2 + 2 a1 + a2.  On an edge of omega_1 - omega_2 = N the two pairs meet on the unit circle and leave it
(Krein collision): z1 = z2, i.e. a1^2 - 4 a2 + 8 = 0.  Each function is positive on the stable side near the
tongue and negative inside it, so a tongue at fixed e is the interval where it is negative around its centre.
"""

from __future__ import annotations

from dataclasses import dataclass

from scipy.optimize import brentq, minimize_scalar

from mechanics.precession.hamiltonian import PrecessionParameters
from mechanics.precession.monodromy import fundamental_solution
from mechanics.precession.stability import characteristic_coefficients


def edge_function(n1: int, n2: int, N: int):
    """(a1, a2) -> the function vanishing on the edges of the tongue n1 lambda_1 + n2 lambda_2 = N of Table 1."""
    if (n1, n2) in ((2, 0), (0, 2)):
        sign = -1.0 if N % 2 else 1.0  # multipliers at (-1)^N
        return lambda a1, a2: 2.0 - 2.0 * sign * a1 + a2
    if (n1, n2) == (1, 1):
        return lambda a1, a2: a1 * a1 - 4.0 * a2 + 8.0
    raise ValueError(f"not a second-order relation of Table 1: {(n1, n2, N)}")


def edge_value(n1: int, n2: int, N: int, alpha: float, e: float, rtol: float = 1e-13) -> float:
    """The edge function of the tongue at (alpha, e), on X(2 pi) integrated at tolerance rtol."""
    X = fundamental_solution(PrecessionParameters(alpha, e), rtol=rtol, samples=2).monodromy
    a1, a2 = characteristic_coefficients(X)
    return float(edge_function(n1, n2, N)(a1, a2))


@dataclass(frozen=True)
class Tongue:
    """A tongue at fixed e: the alpha where its edge function is least, and its edges (None if closed)."""

    e: float
    centre: float
    depth: float
    """the least value of the edge function: negative iff the tongue is open at this e"""
    edges: tuple[float, float] | None

    @property
    def width(self) -> float:
        """alpha_+ - alpha_-, 0 when closed."""
        return 0.0 if self.edges is None else self.edges[1] - self.edges[0]


def tongue(n1: int, n2: int, N: int, e: float, lo: float, hi: float) -> Tongue:
    """The tongue n1 lambda_1 + n2 lambda_2 = N at eccentricity e, searched for in lo < alpha < hi.

    The window must hold the tongue and no other zero of its edge function (a few widths around the centre).
    """
    f = lambda a: edge_value(n1, n2, N, a, e)  # noqa: E731
    best = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-13})
    centre, depth = float(best.x), float(best.fun)
    if depth >= 0:
        return Tongue(e, centre, depth, None)
    left = brentq(f, lo, centre, xtol=1e-15)
    right = brentq(f, centre, hi, xtol=1e-15)
    return Tongue(e, (left + right) / 2, depth, (left, right))

"""The integer parts of lambda_1, lambda_2 (Table 2): from the multipliers, the winding of det Z and a band.

The monodromy gives lambda_k mod 1 only: the arguments f / 2 pi of its two Krein-positive multipliers, in
(-1/2, 1/2].  Two homotopy invariants fix the rest.

The sum.  Let x_1, x_2 be the Krein-positive Floquet solutions, scaled so Re x^T J Im x = 1, and Z(nu) the 2x2
matrix of their components z_m = y_m - i y_(2+m) in the e = 0 normal coordinates y of (4)-(5) (the +i eigenspace
of the symplectic unit; W the same with y_m + i y_(2+m)).  The Hermitian form y^* J x / 2i is (z_y^* z_x - w_y^* w_x)
/ 4 in these coordinates, the flow conserves it and x_1, x_2 are orthonormal for it (multipliers on the unit circle,
distinct), so Z^* Z = 4 I + W^* W: the singular values of Z(nu) are at least 2 at every nu and det Z never
vanishes.  Writing det Z(nu) = exp(i (lambda_1 + lambda_2) nu) det P(nu), P 2 pi-periodic and nonsingular, det P
winds an integer number of times, zero at e = 0 and constant wherever Z varies continuously: on every region
reached from the axis (X through its touching point with VII).  So det Z winds 2 pi (lambda_1 + lambda_2) times
over the orbit.  One entry of Z alone has no such guarantee: it passes through
zero as the parameters vary, and its winding then jumps by one (at (alpha, e) = (1.5, 0.898) the dominant entry
of x_1 has turned twice fewer times than at 1.4975, which read lambda_1 = 1.067 for 3.067).

The difference.  lambda_1 - lambda_2 is an integer only where the two Krein-positive multipliers coincide, which
cannot happen on a path inside a region (a collision of multipliers of one Krein sign is of codimension 3); so
it stays in the unit interval (B, B + 1) that omega_1 + omega_2 has at e = 0 (B = 2 for alpha < 1, B = 3 for
1 < alpha < 2 at beta = -1: the band of `regions`).

Given the sum and the band, exactly one of the two assignments of the multipliers to lambda_1, lambda_2 has
integers of the right parity: swapping them changes the integer part of the difference by an odd number.
"""

from __future__ import annotations

import numpy as np


def lifted_lambdas(fractions, total, band) -> tuple[np.ndarray, np.ndarray]:
    """(lambdas (..., 2), first (...)) with lambda_1 + lambda_2 = total and B < lambda_1 - lambda_2 < B + 1.

    fractions (..., 2) are lambda mod 1 of the two multipliers, total ~ their sum (the winding of det Z over 2 pi),
    band the integer B; first is the index (0 or 1) of the multiplier whose lambda is lambda_1.
    NaN (and first = 0) where an input is not finite.
    """
    f = np.asarray(fractions, float)
    total, band = np.broadcast_arrays(np.asarray(total, float), np.asarray(band, float))
    ok = np.isfinite(f).all(axis=-1) & np.isfinite(total) & np.isfinite(band)
    f = np.where(ok[..., None], f, 0.0)
    whole = np.rint(np.where(ok, total, 0.0) - f[..., 0] - f[..., 1])  # n_1 + n_2
    d = f[..., 0] - f[..., 1]
    k = np.where(ok, band, 0.0) - np.floor(d)  # n_1 - n_2 when multiplier 0 is lambda_1
    first = np.where(np.mod(whole - k, 2.0) == 0.0, 0, 1)
    k = np.where(first == 0, k, np.where(ok, band, 0.0) - np.floor(-d))
    own = np.take_along_axis(f, first[..., None], axis=-1)[..., 0]
    other = np.take_along_axis(f, 1 - first[..., None], axis=-1)[..., 0]
    lam = np.stack([own + (whole + k) / 2.0, other + (whole - k) / 2.0], axis=-1)
    return np.where(ok[..., None], lam, np.nan), np.where(ok, first, 0)


def difference_band(omega1, omega2) -> np.ndarray:
    """B = floor(omega_1 + omega_2) at e = 0: lambda_1 - lambda_2 stays in (B, B + 1) (see the module docstring)."""
    return np.floor(np.asarray(omega1, float) + np.asarray(omega2, float))


def winding(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(total turn / 2 pi, largest step in radians) of a nonvanishing complex function sampled along axis 0."""
    with np.errstate(invalid="ignore", divide="ignore"):
        steps = np.angle(values[1:] / values[:-1])
    return steps.sum(axis=0) / (2 * np.pi), np.abs(steps).max(axis=0)

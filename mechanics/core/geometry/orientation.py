"""Direction-cosine matrices and the pitch, yaw, roll angles of seed 001 (1.1)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


def pitch_matrix(s: Any, c: Any) -> list[list[Any]]:
    """Seed 001 (1.1) with beta = gamma = 0 (a turn by alpha about Y), sin alpha = s, cos alpha = c, in their number
    type (float, sympy, arb): rows X, Y, Z; columns x, y, z.

    >>> pitch_matrix(3, 4)
    [[4, 0, 3], [0, 1, 0], [-3, 0, 4]]
    """
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


Vector3 = Sequence[float] | np.ndarray
"""Three floats: a numpy row or a plain tuple (its entries are read with float())."""


def complete_rotation(row2: Vector3, row3: Vector3) -> np.ndarray:
    """The 3x3 matrix with rows (row2 x row3, row2, row3): rows X, Y, Z of the orbital frame, det +1."""
    (a, b, c), (d, e, f) = (float(x) for x in row2), (float(x) for x in row3)
    return np.array([[b * f - c * e, c * d - a * f, a * e - b * d], [a, b, c], [d, e, f]])


def ball_matrix(R: np.ndarray, radius: np.ndarray) -> list[list]:
    """A certified matrix as arb balls: each true entry lies in its ball."""
    import flint

    return [[flint.arb(float(v), float(r)) for v, r in zip(row, rrow)] for row, rrow in zip(R, radius)]


def cross_radius(row2: Vector3, row3: Vector3, r2: Vector3, r3: Vector3) -> np.ndarray:
    """A bound on the error of row 1 = row2 x row3 given coordinate radii r2, r3: first order, product term, and
    the rounding of the two products and their difference in double precision (3 ulp of each product, bounded)."""
    a, b = [abs(float(x)) for x in row2], [abs(float(x)) for x in row3]
    s2, s3 = [float(x) for x in r2], [float(x) for x in r3]
    ulp = 2.0**-52
    return np.array(
        [
            a[i] * s3[j]
            + b[j] * s2[i]
            + a[j] * s3[i]
            + b[i] * s2[j]
            + 2 * (s2[i] * s3[j] + s2[j] * s3[i])
            + 3 * ulp * (a[i] * b[j] + a[j] * b[i])
            for i, j in ((1, 2), (2, 0), (0, 1))
        ]
    )


@dataclass(frozen=True)
class Angles:
    """Pitch alpha, yaw beta, roll gamma (radians) with R = (1.1)."""

    pitch: float
    yaw: float
    roll: float


def angles(R: np.ndarray) -> Angles:
    """Invert (1.1): a21 = sin beta, a11 = cos alpha cos beta, a31 = -sin alpha cos beta, a22 = cos beta cos gamma, a23 = -cos beta sin gamma.

    At cos beta = 0 (gimbal lock) only alpha - gamma or alpha + gamma is fixed; we then take gamma = 0.
    """
    a11, a21, a31 = R[0, 0], R[1, 0], R[2, 0]
    beta = math.asin(max(-1.0, min(1.0, a21)))
    if math.hypot(a11, a31) > 1e-12:
        alpha = math.atan2(-a31, a11)
        gamma = math.atan2(-R[1, 2], R[1, 1])
    else:
        gamma = 0.0
        # with cos beta = 0: a32 = cos alpha * 0 + sin alpha sin beta => alpha from row 3, column 2 and 3
        alpha = math.atan2(R[2, 1] * a21, R[2, 2])
    return Angles(alpha, beta, gamma)

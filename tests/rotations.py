"""Exact rotations for the tests: the 24 signed permutation matrices and rotations from integer quaternions."""

from __future__ import annotations

import itertools
from fractions import Fraction as F

import numpy as np


def signed_permutation_rotations() -> list[list[list[int]]]:
    """The 24 signed permutation matrices with det +1 (equilibria of one body with distinct moments)."""
    out = []
    for p in itertools.permutations(range(3)):
        for s in itertools.product((1, -1), repeat=3):
            R = [[s[m] if n == p[m] else 0 for n in range(3)] for m in range(3)]
            if round(np.linalg.det(np.array(R, dtype=float))) == 1:
                out.append(R)
    return out


def quaternion_rotation(a: int, b: int, c: int, d: int) -> list[list[F]]:
    """The exact rational rotation of the (unnormalised) integer quaternion a + bi + cj + dk."""
    n = F(a * a + b * b + c * c + d * d)
    return [
        [(a * a + b * b - c * c - d * d) / n, 2 * (b * c - a * d) / n, 2 * (b * d + a * c) / n],
        [2 * (b * c + a * d) / n, (a * a - b * b + c * c - d * d) / n, 2 * (c * d - a * b) / n],
        [2 * (b * d - a * c) / n, 2 * (c * d + a * b) / n, (a * a - b * b - c * c + d * d) / n],
    ]

"""Bodies and equilibria shared by the linearisation tests: seed 001's two bodies, the classical (k1, k3) moments, exact coupled equilibria."""

from __future__ import annotations

import itertools
from fractions import Fraction as F

from rotations import signed_permutation_rotations

from mechanics.core.derivation.potential import gradient
from mechanics.core.geometry.parameters import HingedBody, Inertia

BODY1 = HingedBody(F(100), Inertia(F(30), F(40), F(50)), F(1))


BODY2 = HingedBody(F(20), Inertia(F(3), F(5), F(4)), F(-2))


def _inertia_from_k(k1: float, k3: float) -> Inertia:
    """Moments with I2 = 1 for given k1 = (I2 - I3)/I1, k3 = (I2 - I1)/I3 (identity: A = I1, B = I2, C = I3)."""
    C = (1 - k1) / (1 - k1 * k3)
    A = 1 - k3 * C
    return Inertia(F(A), F(1), F(C))


def coupled_equilibria(coeffs):
    """Signed-permutation pairs that are equilibria of the coupled model (zero gradient, exact)."""
    P = signed_permutation_rotations()
    return [(R1, R2) for R1, R2 in itertools.product(P, P) if all(g == 0 for g in gradient(coeffs, [R1, R2]))]

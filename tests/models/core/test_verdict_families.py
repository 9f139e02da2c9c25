"""Family verdicts: an axisymmetric body's spin Routh-reduced, the verdict on the family's normal space."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from mechanics.core.derivation.linearization import linearize
from mechanics.core.derivation.potential import gradient, rigid_body_coefficients
from mechanics.core.geometry.parameters import Inertia
from mechanics.core.verdicts.families import cyclic_coordinates, family_verdict
from mechanics.core.verdicts.stability import pencil_eigenvalues
from mechanics.rigid_body.verdicts import rigid_body_chain, rigid_body_verdict


def spin_about_x(R, t: F):
    """R exp(phi e1^) with the rational point (cos phi, sin phi) = ((1 - t^2), 2t) / (1 + t^2): exact."""
    c, s = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
    E = [[1, 0, 0], [0, c, -s], [0, s, c]]
    return [[sum(R[i][m] * E[m][j] for m in range(3)) for j in range(3)] for i in range(3)]


X_ALONG_Y = [[0, 0, 1], [1, 0, 0], [0, 1, 0]]  # body x along the orbit normal Y (det +1)
X_ALONG_Z = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]  # body x along the radius vector Z


@settings(max_examples=20, deadline=None)
@given(st.fractions(min_value=F(-3), max_value=F(3), max_denominator=9))
def test_every_member_of_the_family_gets_the_same_verdict(t):
    """Oblate body (A = 3/2 > B = C = 1), x along the orbit normal: each member R exp(phi e1^) is an exact
    equilibrium, and the family verdict is the same for all: stable (the classical axisymmetric result: roll and yaw
    stiffnesses 4(A - B), A - B > 0 with the spin conserved)."""
    inertia = Inertia(F(3, 2), F(1), F(1))
    chain = rigid_body_chain(inertia)
    assert cyclic_coordinates(chain) == (0,)
    R = spin_about_x(X_ALONG_Y, t)
    assert all(g == 0 for g in gradient(rigid_body_coefficients(inertia), [R]))
    assert rigid_body_verdict(inertia, R).verdict == "undetermined"  # the zero mode of the unreduced Hessian
    v = family_verdict(chain, [R])
    assert v.verdict == "stable" and v.exact_equilibrium
    assert v.removed == ("body1 about x (cyclic, Routh-reduced)",)
    assert len(v.hessian.eigenvalues) == 2


def test_reduced_spectrum_is_the_limit_of_the_isolated_one():
    """B = C + eps makes the equilibrium isolated: its spectrum is the Routh-reduced one plus a slow pair -> 0."""
    for R in (X_ALONG_Y, X_ALONG_Z):
        fam = family_verdict(rigid_body_chain(Inertia(F(3, 2), F(1), F(1))), [R])
        reduced = sorted(z.imag for z in fam.pencil_eigenvalues)
        eps = 1e-8
        full = pencil_eigenvalues(
            linearize(rigid_body_chain(Inertia(1.5, 1 + eps, 1.0)), [np.array(R, float)])
        )
        slow = sorted(full, key=abs)[:2]
        assert all(abs(z) < 1e-3 for z in slow)
        rest = sorted(z.imag for z in full if all(z != w for w in slow))
        assert np.allclose(reduced, rest, atol=1e-5), (reduced, rest)
        assert all(abs(z.real) < 1e-12 for z in fam.pencil_eigenvalues) == (fam.verdict != "unstable")

"""Verdict rules of SPEC.md and the energy test on classical cases (one body: 4 of 24; two uncoupled: 16 of 576)."""
from __future__ import annotations

import itertools
from fractions import Fraction as F

import numpy as np
import pytest
from flint import arb

from mechanics.parameters import Inertia, TwoBodyCoefficients
from mechanics.potential import rigid_body_coefficients, two_body_potential_coefficients
from mechanics.stability import (
    OUT_OF_REACH_DIMENSIONLESS,
    RULE_ENERGY,
    RULE_NO_KINETIC,
    RULE_ODD,
    RULE_PENCIL_CENTRE,
    RULE_PENCIL_UNSTABLE,
    RULE_ZERO,
    Pencil,
    exact_inertia,
    hessian_evidence,
    judge,
    potential_verdict,
)


def signed_permutation_rotations() -> list[list[list[int]]]:
    """The 24 signed permutation matrices with det +1."""
    out = []
    for p in itertools.permutations(range(3)):
        for s in itertools.product((1, -1), repeat=3):
            R = [[s[m] if n == p[m] else 0 for n in range(3)] for m in range(3)]
            if round(np.linalg.det(np.array(R, dtype=float))) == 1:
                out.append(R)
    return out


def moment_along(inertia: Inertia, R, axis: int):
    """The principal moment of the body axis that lies along orbital axis `axis` (0 = X, 1 = Y, 2 = Z)."""
    col = next(n for n in range(3) if R[axis][n] != 0)
    return (inertia.A, inertia.B, inertia.C)[col]


INERTIAS = [Inertia(F(3), F(4), F(5)), Inertia(F(50), F(30), F(40)), Inertia(F(7, 2), F(1), F(6)), Inertia(F(2), F(9), F(8))]


@pytest.mark.parametrize("inertia", INERTIAS)
def test_rigid_body_four_of_24_energy_stable(inertia):
    """Classical (Beletsky): exactly 4 of 24 pass the energy test, those with the largest moment along the orbit
    normal Y and the smallest along the radius vector Z."""
    c = rigid_body_coefficients(inertia)
    stable = []
    for R in signed_permutation_rotations():
        v = potential_verdict(c, [R])
        assert v.hessian.zero == 0 and v.hessian.negative is not None
        if v.verdict == "stable":
            assert v.rule == RULE_ENERGY and v.hessian.negative == 0
            stable.append(R)
        else:
            assert v.hessian.negative > 0
    assert len(stable) == 4
    I = sorted((inertia.A, inertia.B, inertia.C))
    for R in stable:
        assert moment_along(inertia, R, 1) == I[2] and moment_along(inertia, R, 2) == I[0]


def test_rigid_body_negative_counts_are_certified_by_both_methods():
    """Exact inertia (Descartes) and ball enclosures agree on all 24, also when R is given as floats or arb balls."""
    c = rigid_body_coefficients(INERTIAS[0])
    for R in signed_permutation_rotations():
        exact = potential_verdict(c, [R]).hessian
        flt = potential_verdict(c, [np.array(R, dtype=float)]).hessian
        ball = potential_verdict(c, [[[arb(x) + arb(0).union(arb(1e-12)) for x in row] for row in R]]).hessian
        assert exact.negative == flt.negative == ball.negative
        for e, f in zip(exact.eigenvalues, flt.eigenvalues):
            assert e.lo <= f.hi and f.lo <= e.hi


def test_two_uncoupled_bodies_16_of_576():
    """K = 0: V splits, the Hessian is block diagonal, 4 x 4 = 16 of the 24 x 24 = 576 pairs pass the energy test."""
    c = TwoBodyCoefficients(D1=(F(-2), F(3, 2)), D2=(F(5), F(-1, 3)), D3=(F(-3), F(-7, 6)), K=F(0))
    coeffs = two_body_potential_coefficients(c)
    P = signed_permutation_rotations()
    counts = {"stable": 0, "unstable": 0, "undetermined": 0}
    for R1, R2 in itertools.product(P, P):
        v = potential_verdict(coeffs, [R1, R2], dimensionless=True)
        counts[v.verdict] += 1
        if v.verdict == "undetermined":
            assert v.rule == RULE_NO_KINETIC and v.out_of_reach == (OUT_OF_REACH_DIMENSIONLESS,)
    assert counts["stable"] == 16
    assert sum(counts.values()) == 576


def test_exact_inertia_counts():
    """Descartes on the characteristic polynomial: known spectra, including zeros and repeated eigenvalues."""
    assert exact_inertia([[F(1), F(2)], [F(2), F(1)]]) == (1, 0, 1)
    assert exact_inertia([[0, 0, 0], [0, -1, 0], [0, 0, -1]]) == (2, 1, 0)
    assert exact_inertia([[2, 1, 0], [1, 2, 0], [0, 0, 0]]) == (0, 1, 2)
    rng = np.random.default_rng(1)
    for _ in range(20):
        A = rng.integers(-5, 6, size=(5, 5))
        S = (A + A.T).tolist()
        w = np.linalg.eigvalsh(np.array(S, dtype=float))
        if np.min(np.abs(w)) > 1e-6:
            assert exact_inertia(S) == (int((w < 0).sum()), 0, int((w > 0).sum()))


def test_enclosures_contain_the_eigenvalues():
    """Certified intervals contain numpy's eigenvalues and are narrow."""
    rng = np.random.default_rng(2)
    A = rng.normal(size=(6, 6))
    H = ((A + A.T) / 2).tolist()
    ev = hessian_evidence(H)
    for e, w in zip(ev.eigenvalues, np.linalg.eigvalsh(np.array(H))):
        assert e.lo <= w <= e.hi and e.hi - e.lo < 1e-10


def _pencil(M, G, K):
    return Pencil(np.array(M, float), np.array(G, float), np.array(K, float))


def test_rules_of_spec():
    """Each row of the SPEC.md table, on small pencils whose eigenvalues are known by hand."""
    I2 = np.eye(2)
    assert judge([[F(1), 0], [0, F(2)]]).verdict == "stable"
    v = judge([[F(-1), 0], [0, F(2)]])
    assert (v.verdict, v.rule) == ("unstable", RULE_ODD)
    # two negative stiffnesses, no gyroscopic coupling: lambda = +-1, unstable
    v = judge([[F(-1), 0], [0, F(-1)]], _pencil(I2, np.zeros((2, 2)), -I2))
    assert (v.verdict, v.rule) == ("unstable", RULE_PENCIL_UNSTABLE)
    # gyroscopic stabilisation: lambda^4 + (g^2 - 2) lambda^2 + 1 = 0 has imaginary roots for g^2 > 4
    g = 3.0
    v = judge([[F(-1), 0], [0, F(-1)]], _pencil(I2, [[0, g], [-g, 0]], -I2))
    assert (v.verdict, v.rule) == ("linearly_stable", RULE_PENCIL_CENTRE)
    assert all(abs(z.real) < 1e-9 for z in v.pencil_eigenvalues) and len(v.pencil_eigenvalues) == 4
    g = 1.0
    assert judge([[F(-1), 0], [0, F(-1)]], _pencil(I2, [[0, g], [-g, 0]], -I2)).verdict == "unstable"
    v = judge([[F(-1), 0], [0, F(-1)]], None, (OUT_OF_REACH_DIMENSIONLESS,))
    assert (v.verdict, v.rule, v.out_of_reach) == ("undetermined", RULE_NO_KINETIC, (OUT_OF_REACH_DIMENSIONLESS,))
    v = judge([[F(1), 0], [0, F(0)]])
    assert (v.verdict, v.rule) == ("undetermined", RULE_ZERO)
    d = v.to_dict()
    assert d["verdict"] == "undetermined" and d["negative_count"] == 0 and len(d["hessian"]["eigenvalues"]) == 2

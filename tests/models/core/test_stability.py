"""Verdict rules of SPEC.md and the energy test on classical cases (one body: 4 of 24; two uncoupled: 16 of 576)."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction as F

import numpy as np
import pytest
from flint import arb
from hypothesis import given, settings
from hypothesis import strategies as st
from rotations import signed_permutation_rotations

from mechanics.core.derivation.linearization import Pencil, potential_coefficients
from mechanics.core.derivation.potential import (
    gradient,
    hessian,
    rigid_body_coefficients,
    two_body_potential_coefficients,
)
from mechanics.core.geometry.parameters import Inertia, TwoBodyCoefficients
from mechanics.core.verdicts.stability import (
    OUT_OF_REACH_DIMENSIONLESS,
    RULE_ENERGY,
    RULE_NO_KINETIC,
    RULE_ODD,
    RULE_PENCIL_CENTRE,
    RULE_PENCIL_UNSTABLE,
    RULE_ZERO,
    exact_inertia,
    hessian_evidence,
    judge,
    potential_verdict,
)
from mechanics.three_body.verdicts import three_body_chain


def moment_along(inertia: Inertia, R, axis: int):
    """The principal moment of the body axis that lies along orbital axis `axis` (0 = X, 1 = Y, 2 = Z)."""
    col = next(n for n in range(3) if R[axis][n] != 0)
    return (inertia.A, inertia.B, inertia.C)[col]


INERTIAS = [
    Inertia(F(3), F(4), F(5)),
    Inertia(F(50), F(30), F(40)),
    Inertia(F(7, 2), F(1), F(6)),
    Inertia(F(2), F(9), F(8)),
]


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
    assert (v.verdict, v.rule, v.out_of_reach) == (
        "undetermined",
        RULE_NO_KINETIC,
        (OUT_OF_REACH_DIMENSIONLESS,),
    )
    v = judge([[F(1), 0], [0, F(0)]])
    assert (v.verdict, v.rule) == ("undetermined", RULE_ZERO)
    d = v.to_dict()
    assert (
        d["verdict"] == "undetermined" and d["negative_count"] == 0 and len(d["hessian"]["eigenvalues"]) == 2
    )


# ---- three-body chain (seed 000): the 9x9 matrix S and the sufficient conditions (24)


def planar(alpha: float) -> np.ndarray:
    """Seed 000 planar direction cosines: pitch alpha about Y, beta = gamma = 0."""
    c, s = math.cos(alpha), math.sin(alpha)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def planar_equilibria(chain) -> list[tuple[float, float, float]]:
    """All isolated solutions of (10): for each set Z with cos = 0, sines +-1 on Z and the linear brackets elsewhere."""
    P = [a - c - l for a, c, l in zip(chain.A, chain.C, chain.L)]
    N = dict(chain.N)
    N1, N2, N3 = float(N[(1, 2)]), float(N[(0, 2)]), float(N[(0, 1)])
    Kmat = np.array([[P[0], -N3, -N2], [-N3, P[1], -N1], [-N2, -N1, P[2]]], dtype=float)
    out = []
    for Z in itertools.chain.from_iterable(itertools.combinations(range(3), r) for r in range(4)):
        free = [j for j in range(3) if j not in Z]
        for signs in itertools.product((1.0, -1.0), repeat=len(Z)):
            s = np.zeros(3)
            s[list(Z)] = signs
            if free:
                A = Kmat[np.ix_(free, free)]
                if abs(np.linalg.det(A)) < 1e-12:
                    continue
                s[free] = np.linalg.solve(A, -Kmat[np.ix_(free, list(Z))] @ np.array(signs)) if Z else 0.0
            if any(abs(s[j]) >= 1 - 1e-12 for j in free):
                continue
            choices = [
                [math.copysign(math.pi / 2, s[i])] if i in Z else [math.asin(s[i]), math.pi - math.asin(s[i])]
                for i in range(3)
            ]
            out.extend(itertools.product(*choices))
    return out


def paper_S(chain, al, yaw_coupling: float = 1.0) -> np.ndarray:
    """The 9x9 matrix S of seed 000 (section "Достаточные условия устойчивости"), general formulas.

    yaw_coupling = 1 is the paper as printed; S44, S55, S66 need 3 (see the test below)."""
    A, B, C, L = ([float(x) for x in v] for v in (chain.A, chain.B, chain.C, chain.L))
    N = dict(chain.N)
    N1, N2, N3 = float(N[(1, 2)]), float(N[(0, 2)]), float(N[(0, 1)])
    s = [math.sin(a) for a in al]
    c = [math.cos(a) for a in al]
    P = [A[i] - C[i] - L[i] for i in range(3)]
    Q = [B[i] - A[i] + L[i] for i in range(3)]
    cross = [(N3 * s[1] + N2 * s[2]) * s[0], (N1 * s[2] + N3 * s[0]) * s[1], (N2 * s[0] + N1 * s[1]) * s[2]]
    S = np.zeros((9, 9))
    for i in range(3):
        S[i, i] = 3 * (P[i] * math.cos(2 * al[i]) + cross[i])
        S[3 + i, 3 + i] = Q[i] * (3 * s[i] ** 2 + 1) + yaw_coupling * cross[i]
        S[3 + i, 6 + i] = S[6 + i, 3 + i] = 3 * (B[i] - C[i]) * s[i] * c[i]
        S[6 + i, 6 + i] = (B[i] - C[i]) * (3 * c[i] ** 2 + 1)
    for (i, j), n in (((0, 1), N3), ((1, 2), N1), ((0, 2), N2)):
        S[i, j] = S[j, i] = -3 * n * c[i] * c[j]
        S[3 + i, 3 + j] = S[3 + j, 3 + i] = n
    return S


def conditions_24(S: np.ndarray) -> bool:
    """The paper's sufficient conditions (24), written out as in the paper (D1..D3, Delta_1..Delta_6 > 0)."""
    s = lambda i, j: S[i - 1, j - 1]  # noqa: E731
    N3, N2, N1 = s(4, 5), s(4, 6), s(5, 6)
    D1 = s(1, 1)
    D2 = s(1, 1) * s(2, 2) - s(1, 2) ** 2
    D3 = (
        s(1, 1) * s(2, 2) * s(3, 3)
        + 2 * s(1, 2) * s(2, 3) * s(3, 1)
        - s(1, 1) * s(2, 3) ** 2
        - s(2, 2) * s(3, 1) ** 2
        - s(3, 3) * s(1, 2) ** 2
    )
    d1 = s(4, 4)
    d2 = s(4, 4) * s(5, 5) - N3**2
    d3 = s(4, 4) * s(5, 5) * s(6, 6) + 2 * N1 * N2 * N3 - s(4, 4) * N1**2 - s(5, 5) * N2**2 - s(6, 6) * N3**2
    d4 = s(7, 7) * d3 - s(4, 7) ** 2 * (s(5, 5) * s(6, 6) - N1**2)
    d5 = s(8, 8) * d4 - s(5, 8) ** 2 * (s(7, 7) * (s(4, 4) * s(6, 6) - N2**2) - s(6, 6) * s(4, 7) ** 2)
    d6 = s(9, 9) * d5 - s(6, 9) ** 2 * (
        s(7, 7) * s(8, 8) * (s(4, 4) * s(5, 5) - N3**2)
        - s(5, 5) * s(8, 8) * s(4, 7) ** 2
        - s(5, 8) ** 2 * (s(4, 4) * s(7, 7) - s(4, 7) ** 2)
    )
    return min(D1, D2, D3, d1, d2, d3, d4, d5, d6) > 0


# paper order x = (alpha_1..3, beta_1..3, gamma_1..3); at beta = gamma = 0, (1.5) gives body-frame
# rotation theta = (gamma, alpha, beta) for each body: x-axis <- gamma, y-axis <- alpha, z-axis <- beta
PERM = np.zeros((9, 9))
for body in range(3):
    PERM[3 * body + 0, 6 + body] = 1
    PERM[3 * body + 1, body] = 1
    PERM[3 * body + 2, 3 + body] = 1


def random_chain(rng):
    """Random physical three-body chain (triangle inequalities hold for every body)."""
    inertias = []
    for _ in range(3):
        A, B = rng.uniform(1, 10, size=2)
        C = abs(A - B) + rng.uniform(0.05, 0.95) * (A + B - abs(A - B))
        inertias.append(Inertia(*(F(float(x)).limit_denominator(1000) for x in (A, B, C))))
    masses = [F(int(x)) for x in rng.integers(1, 20, size=3)]
    a1, a2, s1, s2 = (F(float(x)).limit_denominator(100) for x in rng.uniform(-2, 2, size=4))
    return three_body_chain(masses, inertias, a1, a2, s1, s2)


def test_hessian_equals_paper_S_and_verdict_matches_conditions_24():
    """On random parameters, at every planar equilibrium: grad V = 0, Hessian = S after the change of coordinates,
    and the energy verdict is 'stable' exactly when (24) holds.

    Paper erratum found here: S44, S55, S66 must read (B_i - A_i + L_i)(3 sin^2 a_i0 + 1) + 3 (N.. sin + N.. sin) sin a_i0
    (factor 3 on the coupling term; the paper prints 1).  Direct: turning body i about its z axis by psi moves
    x31 = -sin a cos psi, whose second derivative sin a enters -3 N_ij x31^(i) x31^(j).  All other entries agree."""
    rng = np.random.default_rng(7)
    n_eq = n_stable = 0
    for _ in range(25):
        chain = random_chain(rng)
        coeffs = potential_coefficients(chain)
        for al in planar_equilibria(chain):
            Rs = [planar(a) for a in al]
            assert np.abs(gradient(coeffs, Rs)).max() < 1e-9
            H = np.array(hessian(coeffs, Rs), dtype=float)
            S = paper_S(chain, al, yaw_coupling=3.0)
            assert np.allclose(PERM.T @ H @ PERM, S, atol=1e-8), al
            printed = paper_S(chain, al)
            off = np.abs(PERM.T @ H @ PERM - printed) > 1e-8
            assert not off[:3].any() and not off[6:].any() and not off[:, :3].any() and not off[:, 6:].any()
            v = potential_verdict(coeffs, Rs)
            assert (v.verdict == "stable") == conditions_24(S)
            n_eq += 1
            n_stable += v.verdict == "stable"
    assert n_eq > 25 * 24 and n_stable > 0


def test_three_rods_have_no_energy_stable_equilibrium():
    """Seed 000 example: three thin rods, m_i = m/3, a1 = -a2 = -s1 = s2 = a; 56 planar equilibria, none stable."""
    m, a = F(3), F(1)
    rod = Inertia(F(0), m * a * a / 9, m * a * a / 9)
    chain = three_body_chain([m / 3] * 3, [rod] * 3, a, -a, -a, a)
    assert chain.L == (F(2, 9) * m, F(2, 9) * m, F(2, 3) * m)
    N = dict(chain.N)
    assert (N[(1, 2)], N[(0, 2)], N[(0, 1)]) == (m / 3, m / 3, m / 9)
    eqs = planar_equilibria(chain)
    assert len(eqs) == 56
    coeffs = potential_coefficients(chain)
    assert all(potential_verdict(coeffs, [planar(x) for x in al]).verdict != "stable" for al in eqs)


@given(st.integers(300, 2000), st.integers(1, 9))
@settings(max_examples=20, deadline=None)
def test_zero_modes_of_huge_exact_kernels_are_unit_directions(digits, a):
    """An exact kernel vector (N, 1) with N of hundreds of digits (rationals of 60 digits near a bifurcation give
    such H) is a finite unit direction: its integers are scaled before they become doubles."""
    from fractions import Fraction

    from mechanics.core.verdicts.stability import zero_modes

    N = a * 10**digits + 1
    H = [[Fraction(1), Fraction(-N)], [Fraction(-N), Fraction(N * N)]]  # rank 1, kernel (N, 1)
    (mode,) = zero_modes(H, None, ("q1", "q2"))  # type: ignore[arg-type]
    assert mode["exact"] and mode["direction"] == {"q1": 1.0}

"""The fourth-order Birkhoff normal form (mechanics.core.verdicts.birkhoff) against things we did not write.

* H2 of the Hamiltonian reproduces the pencil lambda^2 M + lambda G + K of mechanics.core.derivation.linearization
  (Legendre transform back: M = S_pp^-1, F = -M S_ptheta, G = F - F^T, K = S_thetatheta - F^T M^-1 F).
* The planar pitch of one body, B phi'' + 3 (A - C) sin phi cos phi = 0 (body y along the orbit normal): the
  pendulum psi = 2 phi with mass B/4 has the normal form omega I - I^2 / (16 m) (the frequency 1 - I/8 of the
  unit pendulum), so c_pitch = -1/(4B) exactly; the pitch plane is invariant and H is even in roll and yaw, so no
  cubic term feeds it.
* An oscillator with a cubic and a quartic term, H = s omega (q^2 + p^2)/2 + a q^3 + b q^4: Landau & Lifshitz,
  Mechanics, section 28 give the frequency shift (3 beta / (8 omega0) - 5 alpha^2 / (12 omega0^3)) A^2 of
  x'' + omega0^2 x = -alpha x^2 - beta x^3, i.e. c = 3b/2 - 15 a^2 / (4 s omega).  Several of them, coupled by
  e_ij q_i^2 q_j^2 (mean e_ij I_i I_j), and hidden by a random rational symplectic matrix.
* DeBra-Delp: points of the gyroscopic region are linearly stable, get a normal form with mixed Krein signs and
  the pitch coefficient above; points of the Lagrange region have H2 definite (all signs +, as the energy test).
"""

from __future__ import annotations

import random
from fractions import Fraction as F

import pytest
from flint import arb
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from linearization_cases import _inertia_from_k, coupled_equilibria

from groebner.exact import precision
from mechanics.core.derivation.linearization import HingedChain, linearize_certified, potential_coefficients
from mechanics.core.geometry.parameters import Inertia
from mechanics.core.numbers import series
from mechanics.core.verdicts.birkhoff import (
    NormalFormError,
    chain_hamiltonian,
    chain_normal_form,
    criterion,
    normal_form,
    positive_on_cone,
    quadratic_matrix,
    resonances,
)
from mechanics.rigid_body.verdicts import rigid_body_chain, rigid_body_verdict

I3 = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
SETTINGS = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _ball(x) -> arb:
    return arb(x.numerator) / x.denominator if isinstance(x, F) else arb(x)


def _contains(ball: arb, x) -> bool:
    with precision(128):
        return (ball - _ball(F(x))).contains(0)


def _inv(X):
    """Inverse of a small matrix of arb balls (Gauss-Jordan)."""
    from flint import arb_mat

    Y = arb_mat(X).inv()
    return [[Y[i, j] for j in range(len(X))] for i in range(len(X))]


def _mm(X, Y):
    return [
        [sum((X[i][r] * Y[r][j] for r in range(len(Y))), arb(0)) for j in range(len(Y[0]))]
        for i in range(len(X))
    ]


def _pencil_of_h2(S, n):
    """M, G, K of the Lagrangian whose Legendre transform is H2 = x^T S x / 2 (x = (theta, p))."""
    Spp = [[S[n + i][n + j] for j in range(n)] for i in range(n)]
    Spt = [[S[n + i][j] for j in range(n)] for i in range(n)]
    Stt = [[S[i][j] for j in range(n)] for i in range(n)]
    M = _inv(Spp)
    Fm = [[-x for x in row] for row in _mm(M, Spt)]
    G = [[Fm[i][j] - Fm[j][i] for j in range(n)] for i in range(n)]
    FtMiF = _mm([[Fm[j][i] for j in range(n)] for i in range(n)], _mm(Spp, Fm))
    K = [[Stt[i][j] - FtMiF[i][j] for j in range(n)] for i in range(n)]
    return M, G, K


def _assert_pencil(chain, Rs):
    with precision(128):
        H = chain_hamiltonian(chain, Rs)
        n = 3 * chain.k
        M, G, K = _pencil_of_h2(quadratic_matrix(H, 2 * n), n)
    p = linearize_certified(chain, Rs)
    for X, Y in ((M, p.M), (G, p.G), (K, p.K)):
        for i in range(n):
            for j in range(n):
                assert _contains(X[i][j], Y[i][j]), (i, j, X[i][j], Y[i][j])
    for c in series.homogeneous(H, 1).values():
        assert c.contains(0)


# ---------------------------------------------------------------------------------------------------------------
# H2 = the pencil


SIGNED_PERMUTATIONS = [
    I3,
    [[0, 1, 0], [0, 0, 1], [1, 0, 0]],
    [[0, 0, -1], [0, -1, 0], [-1, 0, 0]],
    [[-1, 0, 0], [0, 0, 1], [0, 1, 0]],
]


@SETTINGS
@given(
    st.fractions(F(1, 20), 5, max_denominator=50),
    st.fractions(F(1, 20), 5, max_denominator=50),
    st.fractions(F(1, 20), 5, max_denominator=50),
    st.sampled_from(SIGNED_PERMUTATIONS),
)
def test_h2_of_one_body_is_the_pencil(x, y, z, R):
    """Moments from second moments of mass x, y, z > 0 (A = y + z, B = x + z, C = x + y): every strict triangle
    of moments, none filtered out (assume() on the triangle inequality failed hypothesis' health check in CI)."""
    _assert_pencil(rigid_body_chain(Inertia(y + z, x + z, x + y)), [R])


def test_h2_of_two_coupled_bodies_is_the_pencil():
    """Pair terms (N_12 != 0, L_i != 0) at two signed permutations: the mass matrix depends on theta."""
    chain = HingedChain(
        A=(F(30), F(3)), B=(F(40), F(5)), C=(F(50), F(4)), L=(F(100, 7), F(57, 7)), N=(((0, 1), F(-200, 7)),)
    )
    eqs = coupled_equilibria(potential_coefficients(chain))
    assert len(eqs) > 20
    for Rs in random.Random(0).sample(eqs, 4):
        _assert_pencil(chain, list(Rs))


# ---------------------------------------------------------------------------------------------------------------
# Constructed Hamiltonians with known normal forms


def _oscillators(omega, signs, a, b, e):
    """sum_j s_j omega_j (q_j^2 + p_j^2)/2 + a_j q_j^3 + b_j q_j^4 + sum_{i<j} e_ij q_i^2 q_j^2 (exact rationals)."""
    n = len(omega)
    nv = 2 * n
    H: dict = {}

    def mono(pairs):
        m = [0] * nv
        for v, d in pairs:
            m[v] += d
        return tuple(m)

    for j in range(n):
        H[mono([(j, 2)])] = signs[j] * omega[j] / 2
        H[mono([(j + n, 2)])] = signs[j] * omega[j] / 2
        H[mono([(j, 3)])] = a[j]
        H[mono([(j, 4)])] = b[j]
        for i in range(j):
            H[mono([(i, 2), (j, 2)])] = e[i][j]
    return {m: c for m, c in H.items() if c != 0}


def _expected(omega, signs, a, b, e):
    n = len(omega)
    return [
        [
            (F(3, 2) * b[i] - F(15, 4) * a[i] ** 2 / (signs[i] * omega[i]))
            if i == j
            else e[i][j]
            if j > i
            else None
            for j in range(n)
        ]
        for i in range(n)
    ]


def _random_symplectic(n, rng):
    """A rational symplectic matrix: shears [[I, S], [0, I]], [[I, 0], [S, I]] (S symmetric) and diag(A, A^-T)."""
    import sympy as sp

    def sym():
        S = sp.zeros(n, n)
        for i in range(n):
            for j in range(i, n):
                S[i, j] = S[j, i] = sp.Rational(rng.randint(-3, 3), rng.randint(1, 4))
        return S

    I, Z = sp.eye(n), sp.zeros(n, n)
    A = sp.eye(n) + sp.Matrix(n, n, lambda i, j: sp.Rational(rng.randint(-2, 2), 3) if i < j else 0)
    T = sp.BlockMatrix([[I, sym()], [Z, I]]).as_explicit()
    T = T * sp.BlockMatrix([[I, Z], [sym(), I]]).as_explicit()
    T = T * sp.BlockMatrix([[A, Z], [Z, A.inv().T]]).as_explicit()
    J = sp.BlockMatrix([[Z, I], [-I, Z]]).as_explicit()
    assert T.T * J * T == J
    return T


def _substitute(H0, T):
    """H(x) = H0(T^-1 x) as a ball polynomial in x (degree 4)."""
    nv = T.shape[0]
    Ti = T.inv()
    with precision(128):
        y = [
            series.add(
                *(
                    series.var(j, nv, _ball(F(int(Ti[i, j].p), int(Ti[i, j].q))))
                    for j in range(nv)
                    if Ti[i, j] != 0
                )
            )
            for i in range(nv)
        ]
        out: dict = {}
        for m, c in H0.items():
            term = series.const(_ball(F(c)), nv)
            for v, d in enumerate(m):
                for _ in range(d):
                    term = series.mul(term, y[v], 4)
            out = series.add(out, term)
    return out


def _check(nf, omega, signs, expected):
    order = sorted(range(len(omega)), key=lambda j: omega[j])
    for k, j in enumerate(order):
        assert _contains(nf.omega[k], omega[j])
        assert nf.signs[k] == signs[j]
    for k1, j1 in enumerate(order):
        for k2, j2 in enumerate(order):
            if k2 < k1:
                continue
            want = expected[min(j1, j2)][max(j1, j2)]
            assert _contains(nf.c[k1][k2], want), (k1, k2, nf.c[k1][k2], want)


@pytest.mark.parametrize("s", [1, -1])
def test_one_oscillator_with_cubic_and_quartic_terms(s):
    """Landau-Lifshitz section 28: c = 3b/2 - 15 a^2 / (4 s omega)."""
    omega, a, b = [F(7, 5)], [F(2, 3)], [F(-1, 4)]
    H = _substitute(_oscillators(omega, [s], a, b, [[0]]), _random_symplectic(1, random.Random(s)))
    nf = normal_form(H, 1)
    _check(nf, omega, [s], _expected(omega, [s], a, b, [[0]]))
    assert nf.verdict == "formally_stable_to_order_4"  # one degree of freedom: the cone is empty


@SETTINGS
@given(st.integers(0, 10**6), st.integers(2, 3))
def test_coupled_oscillators_under_a_random_symplectic_change(seed, n):
    rng = random.Random(seed)
    omega = [F(rng.randint(10, 99), rng.randint(10, 40)) for _ in range(n)]
    signs = [rng.choice([1, -1]) for _ in range(n)]
    a = [F(rng.randint(-5, 5), rng.randint(1, 5)) for _ in range(n)]
    b = [F(rng.randint(-5, 5), rng.randint(1, 5)) for _ in range(n)]
    e = [[F(rng.randint(-5, 5), rng.randint(1, 5)) if j > i else 0 for j in range(n)] for i in range(n)]
    with precision(128):
        res = resonances([_ball(w) for w in omega])
    assume(not res)  # exact rationals: a resonance would be exact
    H = _substitute(_oscillators(omega, signs, a, b, e), _random_symplectic(n, rng))
    _check(normal_form(H, n), omega, signs, _expected(omega, signs, a, b, e))


def test_a_third_order_resonance_is_reported_and_no_normal_form_claimed():
    """omega = (1, 2): 2 omega_1 - omega_2 = 0 (order 3)."""
    H = _oscillators([F(1), F(2)], [1, -1], [F(1), F(1)], [F(1), F(1)], [[0, 1], [0, 0]])
    with precision(128):
        H = {m: _ball(F(c)) for m, c in H.items()}
    nf = normal_form(H, 2)
    assert (2, -1) in nf.resonances and nf.c is None and nf.verdict == "resonance"


def test_not_an_equilibrium_is_refused():
    with precision(128):
        H = {(1, 0): arb(1), (2, 0): arb(1), (0, 2): arb(1)}
        with pytest.raises(NormalFormError):
            normal_form(H, 1)


# ---------------------------------------------------------------------------------------------------------------
# The criterion


def test_arnold_two_degrees_of_freedom():
    """H2 = w1 I1 - w2 I2, H4 = c11 I1^2 + c12 I1 I2 + c22 I2^2: D = c11 w2^2 + c12 w1 w2 + c22 w1^2."""
    with precision(128):
        w = [arb(1), arb(3)]
        assert criterion(w, [1, -1], [[arb(1), arb(0)], [arb(0), arb(1)]]).holds is True
        # D = 9 c11 + 3 c12 + c22 = 9 - 12 + 3 = 0 -> a ball around 0 cannot decide
        assert criterion(w, [1, -1], [[arb(1), arb(-4)], [arb(0), arb(3)]]).holds is None
        assert criterion(w, [1, 1], [[arb(-1), arb(5)], [arb(0), arb(-7)]]).holds is True  # definite H2


def test_cone_test_against_a_grid():
    """positive_on_cone agrees with the sign of I^T C I on a fine grid of the cone (3 frequencies, 2 rays)."""
    rng = random.Random(4)
    with precision(128):
        for _ in range(40):
            C = [[0.0] * 3 for _ in range(3)]
            for i in range(3):
                for j in range(i, 3):
                    C[i][j] = C[j][i] = rng.uniform(-1, 1)
            a = [rng.uniform(0.2, 2), rng.uniform(0.2, 2), -rng.uniform(0.2, 2)]
            got = positive_on_cone([[arb(x) for x in row] for row in C], [arb(x) for x in a])
            # cone points: t r1 + (1 - t) r2, r1 = (-a3, 0, a1), r2 = (0, -a3, a2)
            vals = []
            for k in range(2001):
                t = k / 2000
                v = [-a[2] * t, -a[2] * (1 - t), a[0] * t + a[1] * (1 - t)]
                vals.append(sum(v[p] * C[p][q] * v[q] for p in range(3) for q in range(3)))
            if got is True:
                assert min(vals) > 0
            elif got is False:
                assert min(vals) < 0


# ---------------------------------------------------------------------------------------------------------------
# DeBra-Delp: one rigid body at the identity (pitch about the orbit normal, moment B)


def _gyroscopic(k1: float, k3: float) -> bool:
    """DeBra-Delp: pitch k1 > k3, roll-yaw k1 k3 > 0 and 1 + 3 k1 + k1 k3 > 4 sqrt(k1 k3); gyroscopic part k1, k3 < 0."""
    return k1 < 0 and k3 < 0 and k1 > k3 and 1 + 3 * k1 + k1 * k3 > 4 * (k1 * k3) ** 0.5 + 1e-3


@settings(SETTINGS, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(st.floats(-0.3, -0.01), st.floats(-0.95, -0.05))
def test_gyroscopic_region_normal_form_and_the_pitch_pendulum(k1, k3):  # the region fills ~1/8 of the square
    assume(_gyroscopic(k1, k3))
    inertia = _inertia_from_k(k1, k3)
    v = rigid_body_verdict(inertia, I3)
    assert v.verdict == "linearly_stable"
    nf = v.normal_form
    assert nf is not None and nf["computed"], nf
    krein = sorted(m["krein"] for m in nf["modes"])
    assert krein == ["+", "+", "-"]
    _agrees_with_margin(nf, v.margin)
    omega_pitch = (3 * (inertia.A - inertia.C) / inertia.B) ** 0.5
    j = min(range(3), key=lambda k: abs(sum(nf["modes"][k]["omega"]) / 2 - float(omega_pitch)))
    assert "body1 about y" in nf["modes"][j]["direction"] and nf["modes"][j]["krein"] == "+"
    if nf["c"] is not None:
        lo, hi = nf["c"][j][j]
        want = -1 / (4 * float(inertia.B))
        assert lo <= want <= hi and hi - lo < 1e-9
        assert nf["verdict"] in ("formally_stable_to_order_4", "criterion_fails", "undetermined", "resonance")
    else:
        assert nf["verdict"] == "resonance" and any(r["order"] <= 3 for r in nf["resonances"])


def _agrees_with_margin(nf, margin):
    """Frequencies and Krein signs as mechanics.core.verdicts.margins finds them (inertia of K - s^2 M + i s G between the
    frequencies: another method on the pencil, not on the Hamiltonian)."""
    assert len(nf["modes"]) == len(margin["frequencies"])
    for mode, f in zip(nf["modes"], margin["frequencies"]):
        assert mode["krein"] == f["krein"]
        assert max(mode["omega"][0], f["omega"][0]) <= min(mode["omega"][1], f["omega"][1])


def test_same_body_turned_gives_the_same_normal_form():
    """A DeBra-Delp body with its axes relabelled and turned by the matching permutation: same frequencies and c."""
    inertia = _inertia_from_k(-0.05, -0.6)
    P = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]  # body y along X, body z along Y, body x along Z
    # orbital axis X carries the old A (body y), Y the old B (body z), Z the old C (body x)
    turned = Inertia(inertia.C, inertia.A, inertia.B)
    v0 = chain_normal_form(rigid_body_chain(inertia), [I3])
    v1 = chain_normal_form(rigid_body_chain(turned), [P])
    assert v0["computed"] and v1["computed"]
    for m0, m1 in zip(v0["modes"], v1["modes"]):
        assert m0["krein"] == m1["krein"]
        assert max(m0["omega"][0], m1["omega"][0]) <= min(m0["omega"][1], m1["omega"][1])
    for r0, r1 in zip(v0["c"], v1["c"]):
        for x, y in zip(r0, r1):
            assert (x is None) == (y is None)
            if x is not None:
                assert max(x[0], y[0]) <= min(x[1], y[1]) + 1e-12


@SETTINGS
@given(st.floats(0.05, 0.9), st.floats(0.05, 0.9))
def test_lagrange_region_h2_is_definite_as_the_energy_test(k1, k3):
    """Lagrange region (k1 > k3 > 0): the energy test holds, and the normal form's Krein signs are all +."""
    assume(k1 > k3 + 1e-3)
    inertia = _inertia_from_k(k1, k3)
    assert rigid_body_verdict(inertia, I3).verdict == "stable"
    with precision(128):
        H = chain_hamiltonian(rigid_body_chain(inertia), [I3])
    nf = normal_form(H, 3)
    assert nf.signs == (1, 1, 1)
    if nf.criterion is not None:
        assert nf.criterion.holds is True


def test_energy_stable_and_unstable_verdicts_carry_no_normal_form():
    assert "normal_form" not in rigid_body_verdict(Inertia(F(4), F(5), F(3)), I3).to_dict()
    assert "normal_form" not in rigid_body_verdict(Inertia(F(3), F(4), F(5)), I3).to_dict()


# ---------------------------------------------------------------------------------------------------------------
# Two bodies


def test_two_decoupled_bodies_are_two_rigid_bodies():
    """Body 1 hinged at its centre of mass (a1 = 0: N_12 = 0, L_1 = 0): body 2 is a rigid body with moments
    (A2, B2 + L2, C2 + L2); the 6-degree-of-freedom normal form is the two 3-degree ones, no cross terms."""
    b1 = _inertia_from_k(-0.05, -0.6)
    b2 = _inertia_from_k(-0.04, -0.8)
    L2 = F(1, 8)
    chain = HingedChain(A=(b1.A, b2.A), B=(b1.B, b2.B - L2), C=(b1.C, b2.C - L2), L=(0, L2))
    two = chain_normal_form(chain, [I3, I3])
    one = [chain_normal_form(rigid_body_chain(b), [I3]) for b in (b1, b2)]
    assert two["computed"] and all(o["computed"] for o in one)
    modes = [(m, 0, k) for k, m in enumerate(one[0]["modes"])] + [
        (m, 1, k) for k, m in enumerate(one[1]["modes"])
    ]
    modes.sort(key=lambda t: t[0]["omega"][0])
    for m2, (m1, _, _) in zip(two["modes"], modes):
        assert m2["krein"] == m1["krein"]
        assert max(m2["omega"][0], m1["omega"][0]) <= min(m2["omega"][1], m1["omega"][1])
    for a, (_, ba, ka) in enumerate(modes):
        for b, (_, bb, kb) in enumerate(modes):
            if b < a:
                continue
            got = two["c"][a][b]
            if ba != bb:
                assert got[0] <= 0 <= got[1] and got[1] - got[0] < 1e-9
            else:
                want = one[ba]["c"][min(ka, kb)][max(ka, kb)]
                assert max(got[0], want[0]) <= min(got[1], want[1]) + 1e-12


# ---------------------------------------------------------------------------------------------------------------
# The whole Taylor polynomial: H3 and H4 against the Lagrangian of mechanics.core.derivation.lagrangian, evaluated exactly


def _exact_hamiltonian(chain, Rs):
    """(theta, Omega) -> (x = (theta, p - p0), H(x) - H(0)) from the sympy T and U of mechanics.core.derivation.lagrangian,
    with R = R0 expm(theta^), p = Jr(theta)^T dT/dOmega and H = dT/dOmega . Omega - T - U (Legendre)."""
    import numpy as np
    import sympy as sp
    from scipy.linalg import expm

    from mechanics.core.derivation.lagrangian import force_function, kinetic_energy, parameter_symbols
    from mechanics.core.derivation.symbolic import rotation_symbols

    k = chain.k
    Rsym = rotation_symbols(k)
    Om = [sp.Matrix(sp.symbols(f"W{i + 1}_1:4")) for i in range(k)]
    ps = parameter_symbols(k)
    T = kinetic_energy(Rsym, Om, ps)
    U = force_function(Rsym, ps)
    W = [w for O in Om for w in O]
    args = [x for R in Rsym for x in R] + W + ps.flat()
    fT = sp.lambdify(args, T)
    fdT = sp.lambdify(args, [sp.diff(T, w) for w in W])
    fU = sp.lambdify(args, U)
    par = [float(v) for v in list(chain.A) + list(chain.B) + list(chain.C) + list(chain.L)]
    par += [float(chain.pair(i, j)) for i in range(k) for j in range(i + 1, k)]
    R0 = [np.array(R, dtype=float) for R in Rs]

    def hat(w):
        return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])

    def Jr(t):
        a = np.linalg.norm(t)
        if a == 0:
            return np.eye(3)
        X = hat(t)
        return np.eye(3) - (1 - np.cos(a)) / a**2 * X + (a - np.sin(a)) / a**3 * X @ X

    def at(theta, omega):
        R = [R0[i] @ expm(hat(theta[3 * i : 3 * i + 3])) for i in range(k)]
        a = [x for Ri in R for x in Ri.ravel()] + list(omega) + par
        dT = np.array(fdT(*a), dtype=float)
        p = np.concatenate([Jr(theta[3 * i : 3 * i + 3]).T @ dT[3 * i : 3 * i + 3] for i in range(k)])
        return p, float(dT @ omega - fT(*a) - fU(*a))

    p0, h0 = at(np.zeros(3 * k), np.zeros(3 * k))

    def H(theta, omega):
        p, h = at(theta, omega)
        return np.concatenate([theta, p - p0]), h - h0

    return H


def _evaluate(H, x):
    total = 0.0
    for m, c in H.items():
        term = float(c.mid())
        for v, d in enumerate(m):
            term *= x[v] ** d
        total += term
    return total


@pytest.mark.parametrize(
    "chain,Rs",
    [
        (rigid_body_chain(_inertia_from_k(-0.05, -0.6)), [I3]),
        (rigid_body_chain(Inertia(F(3), F(4), F(5))), [[[0, 1, 0], [0, 0, 1], [1, 0, 0]]]),
        (
            HingedChain(
                A=(F(30), F(3)),
                B=(F(40), F(5)),
                C=(F(50), F(4)),
                L=(F(100, 7), F(57, 7)),
                N=(((0, 1), F(-200, 7)),),
            ),
            [I3, I3],
        ),
    ],
)
def test_taylor_polynomial_matches_the_lagrangian_to_fifth_order(chain, Rs):
    """|H_4(x) - H(x)| shrinks like |x|^5 along random directions (so every coefficient through degree 4 is right).

    The two bodies carry a large sixth-order term: at |x| ~ 0.01 it can still mask the fifth, hence the small steps."""
    import numpy as np

    exact = _exact_hamiltonian(chain, Rs)
    with precision(128):
        poly = chain_hamiltonian(chain, Rs)
    rng = np.random.default_rng(5)
    n = 3 * chain.k
    for _ in range(3):
        d_theta, d_omega = rng.normal(size=n), rng.normal(size=n)
        errs = []
        for eps in (0.005, 0.00125):
            x, h = exact(eps * d_theta, eps * d_omega)
            errs.append(abs(_evaluate(poly, x) - h))
        assert errs[0] / errs[1] > 400, (
            errs
        )  # 4^5 = 1024 for a fifth-order error; 4^4 = 256 for a quartic one
        assert errs[1] < 1e-5 * abs(h)


# ---------------------------------------------------------------------------------------------------------------
# The normal form against the full nonlinear flow (Hamel equations of mechanics.core.derivation.lagrangian)


@pytest.mark.slow
@pytest.mark.parametrize("actions", [(5e-4, 5e-4, 5e-4), (2e-4, 1e-3, 4e-4)])
def test_frequency_shifts_of_the_nonlinear_flow(actions):
    """Start on the tori I = actions of the linear modes, integrate the full equations, and read each mode's
    frequency off the phase of xi_j(t): it is dN/dI_j = s_j omega_j + 2 c_jj I_j + sum_k c_jk I_k to O(I^2).

    DeBra-Delp point k1 = -0.01, k3 = -0.8: no resonance |k . omega| < 0.18 up to order 4 (near one the normal
    form holds only on much smaller tori)."""
    import numpy as np
    from scipy.integrate import solve_ivp
    from scipy.linalg import expm
    from scipy.spatial.transform import Rotation

    from mechanics.core.derivation.linearization import equations_of_motion

    inertia = _inertia_from_k(-0.01, -0.8)
    chain = rigid_body_chain(inertia)
    with precision(128):
        nf = normal_form(chain_hamiltonian(chain, [I3]), 3)
    T = np.array(
        [[complex(float(z.real.mid()), float(z.imag.mid())) for z in row] for row in nf.modes.T.tolist()]
    )
    Ti = np.linalg.inv(T)
    omega = [float(w.mid()) for w in nf.omega]
    C = np.array([[float(nf.c[min(i, j)][max(i, j)].mid()) for j in range(3)] for i in range(3)])
    MM = np.array([float(inertia.A), float(inertia.B), float(inertia.C)])
    eY = np.array([0.0, 1.0, 0.0])
    p0 = MM * eY

    def hat(w):
        return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])

    def Jr(t):
        a = np.linalg.norm(t)
        X = hat(t)
        return np.eye(3) - (1 - np.cos(a)) / a**2 * X + (a - np.sin(a)) / a**3 * X @ X

    z = np.concatenate([np.sqrt(actions), np.sqrt(actions)]).astype(complex)
    x0 = (T @ z).real
    theta, P = x0[:3], x0[3:]
    R = expm(hat(theta))
    Omega = np.linalg.solve(Jr(theta).T, p0 + P) / MM - R.T @ eY
    ts = np.linspace(0, 400.0, 8001)
    sol = solve_ivp(
        equations_of_motion(chain),
        (0, ts[-1]),
        np.concatenate([R.ravel(), Omega]),
        method="DOP853",
        rtol=1e-11,
        atol=1e-13,
        t_eval=ts,
    )
    xs = []
    for k in range(len(ts)):
        R, Om = sol.y[:9, k].reshape(3, 3), sol.y[9:, k]
        th = Rotation.from_matrix(R).as_rotvec()
        xs.append(np.concatenate([th, Jr(th).T @ (MM * (Om + R.T @ eY)) - p0]))
    zs = Ti @ np.array(xs).T
    I = np.mean(np.abs(zs[:3]) ** 2, axis=1)
    for j in range(3):
        measured = -np.polyfit(ts, np.unwrap(np.angle(zs[j])), 1)[0] - nf.signs[j] * omega[j]
        terms = [2 * C[j, j] * I[j]] + [C[j, k] * I[k] for k in range(3) if k != j]
        predicted = sum(terms)  # the terms can cancel: the tolerance is relative to their size
        assert abs(measured - predicted) < 0.03 * sum(abs(t) for t in terms) + 2e-6, (j, measured, terms)


@pytest.mark.slow
def test_two_coupled_gyroscopic_bodies():
    """Random pairs of DeBra-Delp bodies on a short hinge, at the identity pair, the first four that are linearly
    stable (about one draw in ten): the normal form is computed (6 degrees of freedom), its frequencies and Krein
    signs are the margin's, and the verdict is decided."""
    from mechanics.core.geometry.parameters import HingedBody
    from mechanics.two_body.verdicts import physical_verdict

    rng = random.Random(11)

    def body():
        return _inertia_from_k(-rng.uniform(0.005, 0.3), -rng.uniform(0.05, 0.95))

    seen = 0
    for _ in range(200):
        b1 = HingedBody(F(rng.randint(50, 200)), body(), F(1, 10))
        b2 = HingedBody(F(rng.randint(1, 5)), body(), F(rng.choice([1, 2, -1]), 10))
        v = physical_verdict(b1, b2, I3, I3)
        if v.verdict != "linearly_stable":
            continue
        nf = v.normal_form
        assert nf is not None and nf["computed"], nf
        _agrees_with_margin(nf, v.margin)
        assert nf["verdict"] in ("formally_stable_to_order_4", "criterion_fails", "resonance")
        if nf["verdict"] != "resonance":
            assert all(x[1] - x[0] < 1e-6 for row in nf["c"] for x in row if x is not None)
        seen += 1
        if seen == 4:
            break
    assert seen == 4

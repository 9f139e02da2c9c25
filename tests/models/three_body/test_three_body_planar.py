"""Planar equilibria of the three-body chain (seed 000) against the paper's own numbers and formulas."""

from __future__ import annotations

import math
from fractions import Fraction as F
from itertools import product

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from mechanics.core.geometry.parameters import Inertia
from mechanics.three_body.planar import (
    GROUPS,
    ChainCoefficients,
    EndBody,
    MiddleBody,
    ThreeBodyChain,
    brackets,
    chain_coefficients,
    direction_cosines,
    planar_equilibria,
)


def three_rods(m=F(3), a=F(1)) -> ThreeBodyChain:
    """The paper's example: three thin uniform rods of mass m/3, a1 = -a2 = -s1 = s2 = a (length 2a)."""
    mi = m / 3
    rod = Inertia(F(0), mi * (2 * a) ** 2 / 12, mi * (2 * a) ** 2 / 12)
    return ThreeBodyChain(EndBody(mi, rod, a), EndBody(mi, rod, -a), MiddleBody(mi, rod, (-a, a)))


def test_three_rods_coefficients_as_in_the_paper():
    m, a = F(3), F(2)
    c = chain_coefficients(three_rods(m, a))
    u = m * a * a
    assert c.L == (2 * u / 9, 2 * u / 9, 2 * u / 3)
    assert c.N == (u / 3, u / 3, u / 9)
    assert c.P == (-u / 3, -u / 3, -7 * u / 9)


def test_three_rods_56_equilibria_by_group():
    sol = planar_equilibria(chain_coefficients(three_rods()))
    assert sol.complete and sol.count == 56 and not sol.families
    assert sol.by_group() == {"11": 8, "12": 8, "13": 4, "14": 4, "15": 8, "16": 8, "17": 8, "18": 8}
    assert sol.whole_degree == 64 == sol.group_degree_sum
    got = {g: set() for g in GROUPS}
    for e in sol.equilibria:
        got[e.group].add(e.sin)
    one = F(1)
    # the paper's list, section "Пример"
    assert got["11"] == set(product((one, -one), repeat=3))
    assert got["18"] == {(0, 0, 0)}
    assert got["12"] == {(s, s, -F(6, 7) * s) for s in (one, -one)} | {(s, -s, 0) for s in (one, -one)}
    assert got["13"] == {(F(2, 3) * s, s, -s) for s in (one, -one)}
    assert got["14"] == {(s, F(2, 3) * s, -s) for s in (one, -one)}
    assert got["15"] == {(s, F(1, 6) * s, -F(1, 2) * s) for s in (one, -one)}
    assert got["16"] == {(F(1, 6) * s, s, -F(1, 2) * s) for s in (one, -one)}
    assert got["17"] == {(-F(3, 4) * s, -F(3, 4) * s, s) for s in (one, -one)}
    assert len({tuple(round(x, 9) for x in e.alpha) for e in sol.equilibria}) == 56


def test_direction_cosines_are_pitch_rotations():
    for e in planar_equilibria(chain_coefficients(three_rods())).equilibria:
        for a in e.alpha:
            R = direction_cosines(a)
            assert -math.pi <= a <= math.pi
            for i, j in product(range(3), repeat=2):
                dot = sum(R[i][k] * R[j][k] for k in range(3))
                assert abs(dot - (i == j)) < 1e-12
            assert abs(R[0][0] * R[2][2] - R[0][2] * R[2][0] - 1) < 1e-12


# ------------------------------------------------------------------ random physical parameters

small = st.fractions(min_value=-3, max_value=3, max_denominator=7)
positive = st.fractions(min_value=F(1, 2), max_value=10, max_denominator=5)


@st.composite
def inertias(draw):
    """Principal moments of a real body: A = y + z, B = x + z, C = x + y with x, y, z >= 0 second moments."""
    x, y, z = (draw(st.fractions(min_value=0, max_value=5, max_denominator=5)) for _ in range(3))
    return Inertia(y + z, x + z, x + y)


@st.composite
def chains(draw):
    return ThreeBodyChain(
        EndBody(draw(positive), draw(inertias()), draw(small)),
        EndBody(draw(positive), draw(inertias()), draw(small)),
        MiddleBody(draw(positive), draw(inertias()), (draw(small), draw(small))),
    )


def paper_coefficients(ch: ThreeBodyChain) -> ChainCoefficients:
    """L_i, N_i by the closed forms (5) of the paper."""
    m1, m2, m3 = ch.body1.mass, ch.body2.mass, ch.body3.mass
    a1, a2 = ch.body1.hinge, ch.body2.hinge
    s1, s2 = ch.body3.hinges
    m = m1 + m2 + m3
    L = (
        (1 - m1 / m) * m1 * a1**2,
        (1 - m2 / m) * m2 * a2**2,
        m1 * s1**2 + m2 * s2**2 - (m1 * s1 + m2 * s2) ** 2 / m,
    )
    N = (
        (m1 * s1 - (m1 + m3) * s2) * m2 / m * a2,
        (m2 * s2 - (m2 + m3) * s1) * m1 / m * a1,
        -m1 * m2 / m * a1 * a2,
    )
    P = tuple(b.inertia.A - b.inertia.C - l for b, l in zip(ch.bodies, L))
    return ChainCoefficients(L, N, P)


def expected_counts(c: ChainCoefficients) -> dict[str, int] | None:
    """Group sizes by the existence conditions (20)-(23) and their analogues for (13)-(18); None if degenerate."""
    P1, P2, P3 = c.P
    N1, N2, N3 = c.N
    counts = {"11": 8}

    def pairs(diag, u, v):  # group with one bracket: |u + v| < |diag| (20), |u - v| < |diag| (22)
        if diag == 0 or abs(u + v) == abs(diag) or abs(u - v) == abs(diag):
            return None
        return 4 * (abs(u + v) < abs(diag)) + 4 * (abs(u - v) < abs(diag))

    counts["12"] = pairs(P3, N2, N1)
    counts["13"] = pairs(P1, N3, N2)
    counts["14"] = pairs(P2, N3, N1)

    def two(Pa, Pb, Nab, ra, rb):  # Delta, Delta_2, Delta_3 of the analysis of (15)
        D = Pa * Pb - Nab**2
        D2 = ra * Pb + Nab * rb
        D3 = Pa * rb + Nab * ra
        if D == 0 or abs(D2) == abs(D) or abs(D3) == abs(D):
            return None
        return 8 if abs(D2) < abs(D) and abs(D3) < abs(D) else 0

    counts["15"] = two(P2, P3, N1, N3, N2)
    counts["16"] = two(P1, P3, N2, N3, N1)
    counts["17"] = two(P1, P2, N3, N2, N1)
    det = P1 * P2 * P3 - 2 * N1 * N2 * N3 - P1 * N1**2 - P2 * N2**2 - P3 * N3**2
    counts["18"] = 8 if det != 0 else None
    return None if None in counts.values() else counts


def wrap(x: float) -> float:
    return math.remainder(x, 2 * math.pi)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(chains())
def test_random_chains_match_conditions_20_23(ch):
    c = chain_coefficients(ch)
    assert c == paper_coefficients(ch)
    expected = expected_counts(c)
    assume(expected is not None)
    sol = planar_equilibria(c)
    assert sol.complete and not sol.families
    assert sol.by_group() == expected
    assert sol.whole_degree == sol.group_degree_sum == 64
    P1, P2, P3 = c.P
    N1, N2, N3 = c.N
    for e in sol.equilibria:
        # (10) exactly: each equation has a zero cosine or a zero bracket
        b = brackets(c, e.sin)
        for i in range(3):
            assert (e.cos2[i] == 0) or b[i] == 0
            assert (i in GROUPS[e.group]) == (e.cos2[i] == 0)
        # and in floating point at the reported angles, within the certified radius
        s = [math.sin(a) for a in e.alpha]
        co = [math.cos(a) for a in e.alpha]
        bf = brackets(c, s)
        scale = 1 + sum(abs(float(x)) for x in c.P + c.N)
        assert all(abs(co[i] * float(bf[i])) < 1e-9 * scale + 10 * e.radius * scale for i in range(3))
        if e.group == "12" and e.sin[0] == e.sin[1]:  # (21)
            x = float((N2 + N1) / P3)
            sg = float(e.sin[0])
            options = [sg * (math.pi / 2 + pm * (math.pi / 2 - math.asin(x))) for pm in (1, -1)]
            assert min(abs(wrap(e.alpha[2] - o)) for o in options) < 1e-9
        if e.group == "12" and e.sin[0] == -e.sin[1]:  # (23)
            x = float((N2 - N1) / P3)
            sg = float(e.sin[0])
            options = [sg * (math.pi / 2 + pm * (math.pi / 2 - math.asin(x))) for pm in (1, -1)]
            assert min(abs(wrap(e.alpha[2] - o)) for o in options) < 1e-9
        if (
            e.group == "15"
        ):  # sin alpha_2 = Delta_2 / Delta sin alpha_1, sin alpha_3 = Delta_3 / Delta sin alpha_1
            D = P2 * P3 - N1**2
            assert e.sin[1] == (N3 * P3 + N1 * N2) / D * e.sin[0]
            assert e.sin[2] == (P2 * N2 + N1 * N3) / D * e.sin[0]


# ------------------------------------------------------------------ two-body limit (seed 001 (3.2), (3.4))


def two_body_limit(b1: EndBody, b2: EndBody) -> ThreeBodyChain:
    """m3 = 0, A3 = B3 = C3 = 0, s1 = s2 = 0 (seed 000, end of "Решения (18)")."""
    zero = F(0)
    return ThreeBodyChain(b1, b2, MiddleBody(zero, Inertia(zero, zero, zero), (zero, zero)))


def seed001_case1(m1: F, m2: F) -> set:
    """(3.2) in sines of the pitch angles (a31 = -sin alpha_1, b31 = -sin alpha_2), with the cosine signs."""
    out = set()
    for e1, e2 in product((1, -1), repeat=2):
        out.add((F(e1), F(e2), 0, 0))  # 1.1
    for e, sg in product((1, -1), repeat=2):
        if abs(m2) < 1:
            out.add((F(e), -m2 * e, 0, sg))  # 1.2: a31 = -e, b31 = -/+ m2 with a31 = +-1
        if abs(m1) < 1:
            out.add((-m1 * e, F(e), sg, 0))  # 1.3
    for c1, c2 in product((1, -1), repeat=2):
        out.add((F(0), F(0), c1, c2))  # 1.4, m1 m2 != 1
    return out


@pytest.mark.parametrize(
    "b1,b2",
    [
        (
            EndBody(F(100), Inertia(F(30), F(40), F(50)), F(1)),
            EndBody(F(50), Inertia(F(20), F(25), F(30)), F(-2)),
        ),
        (
            EndBody(F(10), Inertia(F(60), F(40), F(30)), F(1, 2)),
            EndBody(F(7), Inertia(F(50), F(45), F(20)), F(3)),
        ),
    ],
)
def test_two_body_limit_matches_seed001_case1(b1, b2):
    ch = two_body_limit(b1, b2)
    c = chain_coefficients(ch)
    M = b1.mass * b2.mass / (b1.mass + b2.mass)
    K = M * b1.hinge * b2.hinge
    m1 = K / (b1.inertia.A - b1.inertia.C - M * b1.hinge**2)
    m2 = K / (b2.inertia.A - b2.inertia.C - M * b2.hinge**2)
    assert c.N[0] == c.N[1] == c.L[2] == 0 and c.N[2] == -K
    sol = planar_equilibria(c)
    # the massless middle point turns freely: every equilibrium is a family in alpha_3 alone
    assert sol.count == 0 and sol.complete
    assert all(f.dimension == 1 and f.varying == (2,) and f.t_range == (-1, 1) for f in sol.families)
    got = {(f.base[0], f.base[1], f.cos_sign[0], f.cos_sign[1]) for f in sol.families}
    assert len(got) == len(sol.families)
    assert got == seed001_case1(m1, m2)


def test_two_body_limit_z_normal_matches_seed001_case2():
    """(3.4): z-axes along the normal; in the chain's convention that is the body with B and C exchanged (m -> -n)."""
    b1 = EndBody(F(10), Inertia(F(60), F(40), F(30)), F(1, 2))
    b2 = EndBody(F(7), Inertia(F(50), F(45), F(20)), F(3))
    M = b1.mass * b2.mass / (b1.mass + b2.mass)
    K = M * b1.hinge * b2.hinge
    n = [K / (b.inertia.B - b.inertia.A + M * b.hinge**2) for b in (b1, b2)]
    swap = [EndBody(b.mass, Inertia(b.inertia.A, b.inertia.C, b.inertia.B), b.hinge) for b in (b1, b2)]
    sol = planar_equilibria(chain_coefficients(two_body_limit(*swap)))
    got = {(f.base[0], f.base[1], f.cos_sign[0], f.cos_sign[1]) for f in sol.families}
    assert got == seed001_case1(-n[0], -n[1])
    # 2.2 reads b31 = +-n2 with a31 = +-1: sin alpha_2 = n2 sin alpha_1
    assert any(f.group == "15" and f.base[1] == n[1] * f.base[0] for f in sol.families) == (abs(n[1]) < 1)


# ------------------------------------------------------------------ families (the paper's skipped Delta = 0)


def coefficients(P, N) -> ChainCoefficients:
    return ChainCoefficients(L=(F(0),) * 3, N=tuple(F(x) for x in N), P=tuple(F(x) for x in P))


def test_zero_delta_gives_a_family_of_group_15():
    # Delta = P2 P3 - N1^2 = 0 and the right-hand sides are consistent (N2 = N3): s2 + s3 = -sin(alpha_1)/2
    c = coefficients((-3, -1, -1), (1, F(1, 2), F(1, 2)))
    sol = planar_equilibria(c)
    assert sol.complete
    fam = [f for f in sol.families if f.group == "15"]
    assert len(fam) == 2 and all(f.dimension == 1 for f in fam)
    for f in fam:
        t0, t1 = f.t_range
        for k in range(7):
            t = t0 + (t1 - t0) * F(k, 6)
            s = f.sines([t])
            assert s[0] in (1, -1) and s[1] + s[2] == -s[0] / 2
            assert all(x == 0 for x in brackets(c, s)[1:])
        a = f.sample()
        b = brackets(c, [math.sin(x) for x in a])
        assert abs(math.cos(a[0])) < 1e-12 and abs(float(b[1])) < 1e-12 and abs(float(b[2])) < 1e-12
    # no isolated equilibrium lies on the family
    for e in sol.equilibria:
        assert not (e.cos2[0] == 0 and all(x == 0 for x in brackets(c, e.sin)[1:]))
    assert any("lie on families" in n for n in sol.notes)


def test_zero_delta_inconsistent_gives_nothing():
    c = coefficients((-3, -1, -1), (1, F(1, 3), F(1, 2)))  # Delta = 0 but N2 != N3: no solution of (15)
    sol = planar_equilibria(c)
    assert sol.complete and not sol.families
    assert sol.by_group()["15"] == 0
    report = {g.group: g for g in sol.groups}["15"]
    assert report.determinant == 0 and report.engine_dimension == 0


def test_zero_3x3_determinant_gives_a_family_of_group_18():
    # K singular with kernel (1, 1, 1): N = (1, 1, 1), P = (2, 2, 2)  (rows 2 - 1 - 1 = 0)
    c = coefficients((2, 2, 2), (1, 1, 1))
    sol = planar_equilibria(c)
    fam = [f for f in sol.families if f.group == "18"]
    assert len(fam) == 1 and fam[0].dimension == 1 and fam[0].t_range is not None
    assert not any(e.group == "18" for e in sol.equilibria)
    assert sol.complete


@settings(max_examples=30, deadline=None)
@given(st.lists(st.integers(-2, 2), min_size=6, max_size=6))
def test_degenerate_integer_coefficients_never_fail(xs):
    c = coefficients(xs[:3], xs[3:])
    sol = planar_equilibria(c)
    assert sol.complete
    for e in sol.equilibria:
        b = brackets(c, e.sin)
        assert all(e.cos2[i] == 0 or b[i] == 0 for i in range(3))
        assert not any(
            all(e.sin[i] == f.base[i] for i in GROUPS[f.group])
            and all(b[j] == 0 for j in range(3) if j not in GROUPS[f.group])
            and all(
                e.sin[j] == f.base[j] and e.cos_sign[j] == f.cos_sign[j] for j in range(3) if f.cos_sign[j]
            )
            for f in sol.families
        )
    for f in sol.families:
        a = f.sample()
        b = brackets(c, [math.sin(x) for x in a])
        assert all(abs(math.cos(a[i]) * float(b[i])) < 1e-9 for i in range(3))


# ------------------------------------------------------------------ the spatial potential -(T0 + U) on SO(3)^3

import sympy as sp  # noqa: E402

from mechanics.three_body import spatial as spatial  # noqa: E402


def cayley(v) -> sp.Matrix:
    """An exact rational rotation (I - S)^-1 (I + S), S = v^."""
    x, y, z = (sp.Rational(a) for a in v)
    S = sp.Matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return (sp.eye(3) - S).inv() * (sp.eye(3) + S)


def test_derived_potential_is_the_papers_final_expression_up_to_a_constant():
    p = spatial.parameter_symbols()
    diff = sp.expand(spatial.potential(p) - spatial.paper_final(p))
    values = []
    for vs in [
        ((1, 2, 3), (0, 1, -1), (2, -1, 1)),
        ((F(1, 2), 0, 1), (3, 1, 1), (0, 0, 0)),
        ((-1, 1, 2), (1, 1, 1), (F(1, 3), 2, -1)),
    ]:
        R = [cayley(v) for v in vs]
        for M in R:
            assert M * M.T == sp.eye(3) and M.det() == 1
        values.append(sp.expand(diff.xreplace(spatial.substitution(R))))
    assert values[0] == values[1] == values[2]
    # and it is not trivially so: the potential itself changes with the rotations
    W = spatial.potential(p)
    assert (
        sp.expand(
            W.xreplace(spatial.substitution([cayley(v) for v in ((1, 2, 3), (0, 1, -1), (2, -1, 1))]))
            - W.xreplace(spatial.substitution([cayley(v) for v in ((1, 0, 0), (0, 1, 0), (0, 0, 1))]))
        )
        != 0
    )


def rational_angle(t) -> tuple[sp.Rational, sp.Rational]:
    t = sp.Rational(t)
    return 2 * t / (1 + t * t), (1 - t * t) / (1 + t * t)


def test_in_plane_gradient_is_system_10_and_out_of_plane_vanishes_on_the_plane():
    ch = three_rods(F(3), F(1))
    c = chain_coefficients(ch)
    grad = spatial.gradient(spatial.potential(spatial.parameters_of(ch, c)))
    for ts in [(F(1, 3), F(2), F(-1, 5)), (F(3, 7), F(-2, 3), F(5))]:
        sc = [rational_angle(t) for t in ts]
        sub = spatial.substitution([spatial.pitch_matrix(s, co) for s, co in sc])
        g = [sp.expand(x.xreplace(sub)) for x in grad]
        s = [x[0] for x in sc]
        b = brackets(c, [sp.Rational(x) for x in s])
        for v in range(3):
            assert g[3 * v + 0] == 0 and g[3 * v + 2] == 0  # about body x and z: out of the plane
            assert (
                g[3 * v + 1] == 3 * sc[v][1] * b[v] != 0
            )  # about body y: 3 cos(alpha) times the bracket of (10)


def test_every_planar_equilibrium_is_a_spatial_equilibrium_three_rods():
    ch = three_rods()
    c = chain_coefficients(ch)
    grad = spatial.gradient(spatial.potential(spatial.parameters_of(ch, c)))
    sol = planar_equilibria(c)
    assert sol.count == 56
    for e in sol.equilibria:
        sub = spatial.substitution(
            [
                spatial.pitch_matrix(sp.Rational(s.numerator, s.denominator), co)
                for s, co in zip(e.sin, e.exact_cos())
            ]
        )
        assert all(sp.radsimp(sp.expand(x.xreplace(sub))) == 0 for x in grad)


@settings(max_examples=3, deadline=None)
@given(chains())
def test_every_planar_equilibrium_is_a_spatial_equilibrium_random(ch):
    c = chain_coefficients(ch)
    sol = planar_equilibria(c)
    for e in sol.equilibria[::3]:
        g = spatial.planar_gradient(
            ch, c, [sp.Rational(s.numerator, s.denominator) for s in e.sin], e.exact_cos()
        )
        assert all(x == 0 for x in g)


def test_engine_and_exact_linear_algebra_agree_and_bad_scaling_stays_complete():
    from mechanics.three_body.planar import _exact_group

    c = chain_coefficients(three_rods())
    sol = planar_equilibria(c)
    assert all(not g.notes for g in sol.groups)  # all 56 certified by the engine itself
    key = lambda e: (e.group, e.sin, e.cos_sign)
    assert {key(e) for e in sol.equilibria} == {key(e) for g in GROUPS for e in _exact_group(c, g)}
    big = F("12345678901234567890123456789/98765432109876543210987654321")
    ch = ThreeBodyChain(
        EndBody(big, Inertia(F(1, 7), big, big), F(-1234567890123456789, 7)),
        EndBody(F(1, 9999999999999999999), Inertia(F(1), F(2), F(2)), big),
        MiddleBody(F(5), Inertia(F(1), F(1), F(1)), (big, F(-3, 99999999999999999999999))),
    )
    c = chain_coefficients(ch)
    sol = planar_equilibria(c)
    assert sol.complete
    assert {key(e) for e in sol.equilibria} == {key(e) for g in GROUPS for e in _exact_group(c, g)}

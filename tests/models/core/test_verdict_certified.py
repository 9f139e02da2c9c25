"""Certified verdicts against what we did not write: the Lagrange and DeBra-Delp regions of one rigid body (exact,
boundaries included), a pencil with a known Jordan block, a Krein collision, balls against exact arithmetic."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
from flint import arb
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from rotations import signed_permutation_rotations

from mechanics.core.derivation.linearization import Pencil
from mechanics.core.geometry.parameters import Inertia
from mechanics.core.verdicts.margins import krein_frequencies
from mechanics.core.verdicts.pencil import ball_spectrum, exact_spectrum
from mechanics.core.verdicts.stability import (
    RULE_ENERGY,
    RULE_JORDAN,
    RULE_PENCIL_CENTRE,
    RULE_PENCIL_UNRESOLVED,
    judge,
)
from mechanics.rigid_body.verdicts import rigid_body_verdict

IDENTITY = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]


def inertia_from_k(k1: F, k3: F) -> Inertia:
    """Moments with I2 = B = 1 and k1 = (I2 - I3)/I1, k3 = (I2 - I1)/I3 at the identity (I1 = A, I3 = C), exactly."""
    C = (1 - k1) / (1 - k1 * k3)
    return Inertia(1 - k3 * C, F(1), C)


def expected_identity(k1: F, k3: F) -> str:
    """The classical answer (e.g. Hughes, Spacecraft Attitude Dynamics, ch. 9), decided exactly, boundaries included.

    pitch s^2 + 3 (I1 - I3)/I2; roll-yaw s^4 + b s^2 + 4 k1 k3, b = 1 + 3 k1 + k1 k3.  Energy-stable (Lagrange)
    iff I2 > I1 > I3.  On b^2 = 16 k1 k3 with b > 0 the roll-yaw frequencies coincide in a Jordan block."""
    inertia = inertia_from_k(k1, k3)
    I1, I2, I3 = inertia.A, inertia.B, inertia.C
    b, p, disc = 1 + 3 * k1 + k1 * k3, 4 * k1 * k3, (1 + 3 * k1 + k1 * k3) ** 2 - 16 * k1 * k3
    if I2 > I1 > I3:
        return "stable"
    if I1 - I3 < 0 or p < 0 or b <= 0 or disc < 0:
        return "unstable"
    if disc == 0:
        return "jordan"
    return "linearly_stable"


ks = st.fractions(min_value=F(-59, 60), max_value=F(59, 60), max_denominator=60)


def _physical(k1: F, k3: F) -> bool:
    if k1 * k3 == 1 or k1 == 0 or k3 == 0 or k1 == k3:  # equal moments: families, not isolated equilibria
        return False
    i = inertia_from_k(k1, k3)
    return i.A > 0 and i.C > 0 and i.A != i.C


@settings(max_examples=150, deadline=None)
@given(ks, ks)
def test_rigid_body_regions_exactly_at_random_rational_points(k1, k3):
    """Lagrange region -> stable, DeBra-Delp region -> linearly_stable, rest unstable: decided exactly, no grid, no
    tolerance, at every rational (k1, k3), also arbitrarily near the boundary curves."""
    assume(_physical(k1, k3))
    want = expected_identity(k1, k3)
    v = rigid_body_verdict(inertia_from_k(k1, k3), IDENTITY)
    assert v.exact_equilibrium and v.spectrum.exact
    if want == "jordan":
        assert (v.verdict, v.rule) == ("undetermined", RULE_JORDAN)
    else:
        assert v.verdict == want, (k1, k3, v.rule)
    if want == "linearly_stable":
        # DeBra-Delp: two negative Hessian eigenvalues, so exactly one frequency of negative energy (Krein '-')
        assert v.hessian.negative == 2
        signs = sorted(f["krein"] for f in v.margin["frequencies"])
        assert signs == ["+", "+", "-"]
        assert v.margin["opposite_signature_gap"][0] > 0


def boundary_point(t: F) -> tuple[F, F]:
    """A rational point of the gyroscopic boundary b = 4 sqrt(k1 k3) = 4 t, k1 k3 = t^2 (k1, k3 < 0 for small t)."""
    k1 = (4 * t - 1 - t * t) / 3
    return k1, t * t / k1


ts = st.fractions(min_value=F(1, 8), max_value=F(1, 4), max_denominator=40)


@settings(max_examples=25, deadline=None)
@given(ts, st.integers(min_value=6, max_value=30))
def test_gyroscopic_boundary_on_both_sides_and_on_it(t, digits):
    """On the curve b^2 = 16 k1 k3 (DeBra-Delp's gyroscopic boundary): a Jordan block, verdict undetermined; at
    distance 10^-digits on either side: linearly_stable inside, unstable outside, with the Krein gap -> 0 inside."""
    k1, k3 = boundary_point(t)
    assume(-1 < k3 < 0 and _physical(k1, k3) and expected_identity(k1, k3) == "jordan")  # pitch stable too
    v = rigid_body_verdict(inertia_from_k(k1, k3), IDENTITY)
    assert (v.verdict, v.rule) == ("undetermined", RULE_JORDAN)
    assert [e.jordan for e in v.spectrum.jordan_blocks()] == [2, 2]
    eps = F(1, 10**digits)
    sides = {}
    for d in (eps, -eps):
        k3d = k3 * (1 + d)
        assume(_physical(k1, k3d))
        sides[d] = rigid_body_verdict(inertia_from_k(k1, k3d), IDENTITY)
        assert sides[d].verdict == expected_identity(k1, k3d)
    assert {s.verdict for s in sides.values()} == {"linearly_stable", "unstable"}
    inside = next(s for s in sides.values() if s.verdict == "linearly_stable")
    gap = inside.margin["opposite_signature_gap"]
    if (
        gap is None
    ):  # 10^-digits from the collision the frequencies' balls may not separate: signatures then undecided
        assert any(f["krein"] is None for f in inside.margin["frequencies"]), inside.margin
    else:
        assert (
            0 <= gap[0] <= gap[1] < 1e-2
        )  # opposite signatures nearly meet (floats may round the lower end to 0)


def test_krein_collision_as_a_parameter_moves():
    """Approaching the gyroscopic boundary from inside the DeBra-Delp region, the roll-yaw frequencies carry opposite
    Krein signatures and their gap shrinks to 0; beyond it they have left the axis (growth rate > 0)."""
    t = F(1, 5)
    k1, k3 = boundary_point(t)  # (-2/25, -1/2)
    gaps, rates = [], []
    for d in (F(1, 10), F(1, 100), F(1, 1000), F(1, 10**6)):
        inside = rigid_body_verdict(inertia_from_k(k1, k3 * (1 - d)), IDENTITY)
        outside = rigid_body_verdict(inertia_from_k(k1, k3 * (1 + d)), IDENTITY)
        assert inside.verdict == "linearly_stable" and outside.verdict == "unstable", d
        gaps.append(inside.margin["opposite_signature_gap"][1])
        rates.append(outside.margin["growth_rate"][1])
        assert outside.margin["growth_rate"][0] > 0
    assert gaps == sorted(gaps, reverse=True) and gaps[-1] < 1e-2
    assert rates == sorted(rates, reverse=True) and rates[-1] < 1e-2


def test_a_known_jordan_block():
    """M = I, G = [[0, 2], [-2, 0]], K = -I: det = (lambda^2 + 1)^2 with a 2x2 Jordan block at +-i; g = 3 splits
    it into four simple imaginary eigenvalues, g = 1 pushes them off the axis."""
    I, K = [[1, 0], [0, 1]], [[-1, 0], [0, -1]]
    s = exact_spectrum(I, [[0, 2], [-2, 0]], K)
    assert [(e.multiplicity, e.jordan, e.location) for e in s.eigenvalues] == [(2, 2, "axis")] * 2
    v = judge(K, Pencil(I, [[0, 2], [-2, 0]], K))
    assert (v.verdict, v.rule) == ("undetermined", RULE_JORDAN)
    # the same pencil from balls: the double eigenvalue cannot be isolated, and the verdict says so
    ball = [[arb(x, 1e-12) if x else 0 for x in row] for row in K]
    v = judge(ball, Pencil(I, [[0, 2], [-2, 0]], ball))
    assert v.verdict == "undetermined" and v.rule == RULE_PENCIL_UNRESOLVED and v.spectrum.reason
    assert judge(K, Pencil(I, [[0, 3], [-3, 0]], K)).rule == RULE_PENCIL_CENTRE
    assert judge(K, Pencil(I, [[0, 1], [-1, 0]], K)).verdict == "unstable"


def test_semisimple_double_eigenvalue_is_not_a_jordan_block():
    """M = I, G = 0, K = diag(1, 1): +-i twice, semisimple (two independent oscillators)."""
    s = exact_spectrum([[1, 0], [0, 1]], [[0, 0], [0, 0]], [[1, 0], [0, 1]])
    assert [(e.multiplicity, e.jordan) for e in s.eigenvalues] == [(2, 1)] * 2
    v = judge([[F(1), 0], [0, F(1)]], Pencil([[1, 0], [0, 1]], [[0, 0], [0, 0]], [[1, 0], [0, 1]]))
    assert (
        v.rule == RULE_ENERGY
        and v.margin["smallest_hessian_eigenvalue"][0] <= 1 <= v.margin["smallest_hessian_eigenvalue"][1]
    )


small = st.integers(min_value=-6, max_value=6)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(small, min_size=9, max_size=9),
    st.lists(small, min_size=3, max_size=3),
    st.lists(small, min_size=6, max_size=6),
)
def test_ball_enclosures_agree_with_the_exact_decision(m, g, k):
    """Random integer gyroscopic pencils (n = 3): wherever the ball path decides a location, it is the exact one."""
    A = np.array(m, dtype=int).reshape(3, 3)
    M = (A @ A.T + np.eye(3, dtype=int)).tolist()
    G = [[0, g[0], g[1]], [-g[0], 0, g[2]], [-g[1], -g[2], 0]]
    K = [[k[0], k[1], k[2]], [k[1], k[3], k[4]], [k[2], k[4], k[5]]]
    M = [[int(x) for x in row] for row in M]
    ex = exact_spectrum(M, G, K)
    assume(all(e.location != "zero" for e in ex.eigenvalues))
    balls = ball_spectrum(*([[arb(x) for x in row] for row in X] for X in (M, G, K)))
    growing_exact = bool(ex.growing())
    if balls.eigenvalues:
        assert bool(balls.growing()) == growing_exact or any(
            e.location == "unresolved" for e in balls.eigenvalues
        )
        if balls.on_axis():
            assert ex.on_axis()
    if ex.on_axis() and not ex.jordan_blocks():
        f = krein_frequencies(M, G, K, ex)
        neg_K = sum(1 for w in np.linalg.eigvalsh(np.array(K, float)) if w < 0)
        assert (
            sum(x.negative for x in f) == neg_K // 2
        )  # Krein count: frequencies of negative energy = neg(K)/2


def test_energy_stable_rigid_body_margin_names_the_mode():
    """At a Lagrange point the margin is the smallest Hessian eigenvalue with its mode, by coordinate name."""
    inertia = Inertia(
        F(3), F(5), F(4)
    )  # I2 = 5 > I1 = 3 > I3 = 4? no: choose the equilibrium with Y <- y, Z <- x
    for R in signed_permutation_rotations():
        v = rigid_body_verdict(inertia, R)
        if v.verdict == "stable":
            m = v.margin
            lo, hi = m["smallest_hessian_eigenvalue"]
            assert (
                0 < lo <= hi and len(m["mode"]) >= 1 and all(k.startswith("body1 about ") for k in m["mode"])
            )
            return
    raise AssertionError("no stable equilibrium among the 24")


def test_resonances_up_to_order_four():
    """Enclosures exclude k . omega = 0 unless it holds: omega = (1, 2, 3 + 1/7) has 2 w1 - w2 = 0 only."""
    from mechanics.core.numbers.intervals import Interval
    from mechanics.core.verdicts.margins import Frequency, resonances

    def f(x):
        return Frequency(Interval(x - 1e-12, x + 1e-12), 1, 1, 0)

    assert resonances([f(1.0), f(2.0), f(3 + 1 / 7)]) == [[2, -1, 0]]
    assert resonances([f(1.0), f(2**0.5)]) == []
    v = rigid_body_verdict(inertia_from_k(F(-1, 20), F(-3, 5)), IDENTITY)  # a DeBra-Delp point
    assert v.verdict == "linearly_stable" and isinstance(v.margin["resonances_to_order_4"], list)


@settings(max_examples=30, deadline=None)
@given(
    st.fractions(min_value=F(1, 9), max_value=40, max_denominator=9),
    st.fractions(min_value=F(1, 9), max_value=40, max_denominator=9),
    st.lists(st.integers(-3, 3), min_size=16, max_size=16),
    st.sampled_from([0.0, 1e-12]),
)
def test_a_growing_mode_beside_a_jordan_block_is_proven_alone(c1, c2, t, radius):
    """Session 27: four free bodies left 48 families undetermined, three 8: the pencil had +-i twice (not isolable
    from balls) beside real eigenvalues +-1.68, and acb_mat.eig gave up on the whole. Here the Jordan block of
    `test_a_known_jordan_block` beside two unstable modes (K = -c1, -c2: +-sqrt(c)), coupled by a random congruence
    T^T (.) T (the same eigenvalues, no decoupled blocks), K in balls: the growing modes are proven one by one, each
    enclosure holds sqrt(c1) or sqrt(c2), and the verdict is unstable (K has 4 negative eigenvalues: the energy test
    alone decides nothing). A double real eigenvalue (c1 = c2) cannot be proven alone: then undetermined, never
    wrong."""
    T = np.array(t, dtype=object).reshape(4, 4)
    assume(abs(np.linalg.det(T.astype(float))) > 0.5)
    M, G, K = np.eye(4, dtype=int).astype(object), np.zeros((4, 4), dtype=int).astype(object), None
    G[0, 1], G[1, 0] = 2, -2
    K = np.diag([F(-1), F(-1), -c1, -c2]).astype(object)
    Mt, Gt, Kt = (T.T.dot(X).dot(T) for X in (M, G, K))
    exact = lambda X: [[arb(int(F(x).numerator)) / int(F(x).denominator) for x in row] for row in X]  # noqa: E731
    Kb = [[x + arb(0, radius) for x in row] for row in exact(Kt)]
    v = judge(Kb, Pencil(exact(Mt), exact(Gt), Kb))
    roots = [arb(int(c.numerator)).sqrt() / arb(int(c.denominator)).sqrt() for c in (c1, c2)]
    s = v.spectrum
    assert s is not None
    for e in s.eigenvalues:
        if e.location in ("right", "left"):
            sign = 1 if e.location == "right" else -1
            box = arb(e.re.lo).union(arb(e.re.hi))
            assert any(box.overlaps(sign * r) for r in roots), (e, roots)
            assert e.im.lo <= 0 <= e.im.hi
    if c1 != c2:
        assert v.verdict == "unstable"
        if not s.complete:  # the other eigenvalues not enclosed: the growth rate is only bounded below
            assert v.margin["growth_rate"] is None and v.margin["at_least"] > 0
    else:
        assert v.verdict in ("unstable", "undetermined")

"""Families in the answers carry a member and a verdict: checked against classical facts we did not write.

The oracle for one rigid body is the classical linear theory of a body with principal axes along the orbital axes
(Hughes, Spacecraft Attitude Dynamics, ch. 9; DeBra and Delp 1961): with I_r, I_p, I_y the moments about the body
axes along X (roll), Y (pitch, orbit normal), Z (yaw, radius), pitch is stable iff I_r > I_y, and roll-yaw is stable
iff k_R k_Y > 0 and 1 + 3 k_R + k_R k_Y > 4 sqrt(k_R k_Y), k_R = (I_p - I_y) / I_r, k_Y = (I_p - I_r) / I_y.
An axisymmetric body's family (symmetry axis along one orbital axis, free spin about it) is the limit of the
nearby body whose equal pair is split by +-delta; its two aligned members there are isolated. Stability modulo the
spin (the family verdict) must agree with the nearby bodies in the normal directions: a family `unstable` has every
nearby member unstable; a family `stable` / `linearly_stable` has, for either sign of delta, a nearby member that is
linearly stable (the other may be unstable only along the family, by the slow mode the splitting creates).
"""

from __future__ import annotations

import itertools
from collections import Counter
from fractions import Fraction as F

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from mechanics.core.derivation.potential import gradient, rigid_body_coefficients
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.geometry.parameters import HingedBody, Inertia, two_body_coefficients
from mechanics.core.numbers.intervals import to_arb
from mechanics.core.verdicts.families import NOT_A_SYMMETRY_FAMILY, family_verdict
from mechanics.core.verdicts.members import satisfies, turn, values_of
from mechanics.rigid_body.equilibria import VARIABLES, solve_rigid_body
from mechanics.rigid_body.families import rigid_body_family_judgements
from mechanics.two_body.equilibria import solve_dimensionless, solve_two_body
from mechanics.two_body.family_verdicts import two_body_family_judgements
from mechanics.two_body.verdicts import two_body_chain


def classically_stable(I_r: F, I_p: F, I_y: F) -> bool:
    """Pitch and roll-yaw linear stability of a body with principal axes along X, Y, Z (module docstring), exact."""
    if not I_r > I_y:
        return False
    kR, kY = (I_p - I_y) / I_r, (I_p - I_r) / I_y
    a = 1 + 3 * kR + kR * kY
    return kR * kY > 0 and a > 0 and a * a > 16 * kR * kY


def nearby_members_stable(moments: tuple[F, F, F], sym: int, along: int, delta: F) -> list[bool]:
    """The two aligned members of the family (body axis `sym` along orbital axis `along`) for the body whose two equal
    moments are split by delta: classically stable or not, each."""
    others = [a for a in range(3) if a != sym]
    split = list(moments)
    split[others[0]] += delta
    out = []
    for first, second in (others, others[::-1]):
        on = {along: sym}
        rest = [m for m in range(3) if m != along]
        on[rest[0]], on[rest[1]] = first, second
        out.append(classically_stable(*(split[on[m]] for m in range(3))))
    return out


def symmetry_axis(moments: tuple[F, F, F]) -> int:
    return next(a for a in range(3) if moments[(a + 1) % 3] == moments[(a + 2) % 3])


@settings(max_examples=30, deadline=None)
@given(
    st.fractions(min_value=F(1, 10), max_value=F(19, 10), max_denominator=50),
    st.integers(min_value=0, max_value=2),
)
def test_rigid_body_family_verdicts_agree_with_nearby_bodies(ratio, sym):
    """Random axisymmetric bodies (I_sym / I_eq = ratio, the symmetry along x, y or z): three families, each with an
    exact member on its equations, and its verdict as the classical theory of the nearby split bodies says."""
    assume(ratio != 1 and abs(ratio - 1) > F(1, 50))
    moments = [F(1)] * 3
    moments[sym] = ratio
    inertia = Inertia(*moments)
    answer = solve_rigid_body(inertia)
    judgements = rigid_body_family_judgements(inertia, answer)
    assert len(judgements) == len(answer.families) == 3
    delta = F(1, 10**6)
    for c, j in zip(answer.families, judgements):
        (R,) = j.member
        assert all(isinstance(x, F) for row in R for x in row)
        assert satisfies(c, values_of(VARIABLES, [R]))
        assert all(g == 0 for g in gradient(rigid_body_coefficients(inertia), [R]))
        along = next(m for m in range(3) if abs(R[m][sym]) == 1)
        assert j.verdict.removed == (f"body1 about {'xyz'[sym]} (cyclic, Routh-reduced)",)
        near = [nearby_members_stable(tuple(moments), sym, along, d) for d in (delta, -delta)]
        if j.verdict.verdict == "unstable":
            assert not any(itertools.chain(*near)), (moments, along, near)
        else:
            assert j.verdict.verdict in ("stable", "linearly_stable"), j.verdict.rule
            assert all(any(pair) for pair in near), (moments, along, near)


@pytest.mark.parametrize(
    "moments, stable_axis",
    [((F(3, 10), F(4, 10), F(4, 10)), 2), ((F(6, 10), F(3, 10), F(3, 10)), 1)],
)
def test_axisymmetric_gravity_gradient_facts(moments, stable_axis):
    """The classical energy facts: a prolate body (A < B = C) is energy-stable with its axis along the radius Z only;
    an oblate one (A > B = C) with its axis along the orbit normal Y (energy) and along X (Routh's amended potential)."""
    inertia = Inertia(*moments)
    judged = rigid_body_family_judgements(inertia, solve_rigid_body(inertia))
    by_axis = {next(m for m in range(3) if abs(j.member[0][m][0]) == 1): j.verdict.verdict for j in judged}
    assert by_axis[stable_axis] == "stable"
    if moments[0] < moments[1]:
        assert by_axis == {0: "unstable", 1: "unstable", 2: "stable"}
    else:
        assert by_axis == {0: "stable", 1: "stable", 2: "unstable"}


BOOM = (
    HingedBody(F(100), Inertia(F(30), F(40), F(50)), F(1)),
    HingedBody(F(10), Inertia(F(1), F(12), F(12)), F(-2)),
)


@pytest.fixture(scope="module")
def boom():
    answer = solve_two_body(two_body_coefficients(*BOOM))
    return answer, two_body_family_judgements(answer, BOOM)


def test_every_boom_family_has_a_member_and_a_verdict(boom):
    """Body 2 axisymmetric (B = C): every gauge listing is judged at its certified member; the spin families the gauge
    slice does not cut (body 2's x along Y) are judged at an exact member, or say why not."""
    answer, judged = boom
    assert len(judged) == len(answer.families) and len(answer.family_members) > 100
    for e, j in zip(answer.family_members, judged):
        assert j.member == (e.R1, e.R2)
        assert j.verdict.removed == ("body2 about x (cyclic, Routh-reduced)",)
    rest = judged[len(answer.family_members) :]
    assert rest and all(
        j.verdict.verdict != "undetermined" or "gauge slice" in j.verdict.reason for j in rest
    )
    counts = Counter(j.verdict.verdict for j in judged)
    assert counts["stable"] > 0 and counts["unstable"] > 0


def test_a_family_verdict_is_the_same_at_another_member_and_per_orbit(boom):
    """Turning body 2 about its axis (a rational turn of the certified balls) gives another member with the same
    verdict; and judging every listing alone gives what the per-orbit judgement gave."""
    answer, judged = boom
    chain = two_body_chain(*BOOM)
    first, checked = set(), 0
    for e, j in zip(answer.family_members, judged):
        if e.point.orbit not in first:  # the member the orbit's verdict was judged at
            first.add(e.point.orbit)
            continue
        if checked >= 8:
            break
        checked += 1
        R1, R2 = ball_matrix(e.R1, e.radius1), ball_matrix(e.R2, e.radius2)
        T = [[to_arb(x) for x in row] for row in turn(0)]
        R2t = [[sum(R2[i][m] * T[m][k] for m in range(3)) for k in range(3)] for i in range(3)]
        assert family_verdict(chain, [R1, R2]).verdict == j.verdict.verdict
        assert family_verdict(chain, [R1, R2t]).verdict == j.verdict.verdict
    assert checked == 8


def test_answers_list_each_family_with_labelled_member_and_stability():
    """The rigid-body answer (pipeline, as the route runs it): every family has `stability` and a member as labelled
    matrices, the flattened `member` the same numbers; three-body and chain answers have `stability` too."""
    from schemas.rigid_body import RigidBodyRequest
    from service.pipelines.rigid_body import answer

    out = answer(RigidBodyRequest(inertia={"A": 30, "B": 40, "C": 40})).model_dump()
    assert len(out["families"]) == 3
    for f in out["families"]:
        R = f["member_direction_cosines"]["body1"]
        assert f["member"] == [v for row in R for v in row]
        assert f["stability"]["verdict"] in ("stable", "unstable") and f["stability"]["margin"] is not None
        assert f["stability"]["evidence"]["removed_coordinates"] == ["body1 about x (cyclic, Routh-reduced)"]


def test_dimensionless_families_are_never_called_unstable_without_kinetic_energy():
    """m1 + n1 = 0 (body 1 axisymmetric), no kinetic energy: the energy test on the normal space only, so `stable` or
    `undetermined`, never `unstable`; the stable ones have a positive definite normal Hessian."""
    answer = solve_dimensionless(F(3, 10), F(-7, 10), F(-3, 10), F(17, 10))
    judged = two_body_family_judgements(answer)
    counts = Counter(j.verdict.verdict for j in judged)
    assert set(counts) <= {"stable", "undetermined"} and counts["stable"] > 0
    for j in judged:
        if j.verdict.verdict == "stable":
            assert (
                all(e.lo > 0 for e in j.verdict.hessian.eigenvalues)
                and len(j.verdict.hessian.eigenvalues) == 5
            )


def test_bifurcation_families_are_not_judged_and_say_why():
    """n1 m2 = -1: families no symmetry generates (the Hessian singular along them): undetermined, reason named."""
    answer = solve_dimensionless(F(3, 10), F(-2), F(1, 2), F(17, 10))
    judged = two_body_family_judgements(answer)
    assert answer.families and len(judged) == len(answer.families)
    assert all(
        j.verdict.verdict == "undetermined" and j.verdict.reason == NOT_A_SYMMETRY_FAMILY for j in judged
    )


def test_component_judgement_serves_any_chain_of_hinged_bodies():
    """The generic entry (for models that list families by their equations only, e.g. the chain): on the rigid
    body's components with its one-body chain it gives the rigid body's own family verdicts; without a symmetric body
    it judges nothing."""
    from mechanics.core.verdicts.families import component_judgement
    from mechanics.rigid_body.verdicts import rigid_body_chain

    inertia = Inertia(F(2), F(3), F(3))
    answer = solve_rigid_body(inertia)
    chain, coeffs = rigid_body_chain(inertia), rigid_body_coefficients(inertia)
    own = rigid_body_family_judgements(inertia, answer)
    generic = [component_judgement(c, VARIABLES, chain, coeffs) for c in answer.families]
    assert [j.verdict.verdict for j in generic] == [j.verdict.verdict for j in own]
    assert all(j.member is not None for j in generic)
    lopsided = rigid_body_chain(Inertia(F(2), F(3), F(4)))
    j = component_judgement(
        answer.families[0], VARIABLES, lopsided, rigid_body_coefficients(Inertia(F(2), F(3), F(4)))
    )
    assert j.verdict.verdict == "undetermined" and j.verdict.reason == NOT_A_SYMMETRY_FAMILY


@settings(max_examples=4, deadline=None)
@given(
    st.fractions(min_value=F(1, 2), max_value=F(8), max_denominator=4),
    st.fractions(min_value=F(1, 10), max_value=F(1), max_denominator=10),
    st.sampled_from([F(-3), F(-2), F(-1, 2), F(3, 2)]),
)
def test_routh_is_never_weaker_than_the_energy_test_on_the_normal_space(B2, ratio, hinge):
    """Random axisymmetric second bodies (B = C, A = ratio B): the Routh-reduced stiffness is K_rr + G_rx W G_rx^T >=
    K_rr, so wherever V alone proves a family stable on its normal space, the physical verdict is stable too, and a
    family the linearisation proves unstable is never energy-stable."""
    body2 = HingedBody(F(10), Inertia(ratio * B2, B2, B2), hinge)
    bodies = (BOOM[0], body2)
    answer = solve_two_body(two_body_coefficients(*bodies))
    physical = two_body_family_judgements(answer, bodies)
    energy = two_body_family_judgements(answer, None)
    assert len(physical) == len(energy) == len(answer.families) > 0
    for p, e in zip(physical, energy):
        if e.verdict.verdict == "stable":
            assert p.verdict.verdict == "stable"
        if p.verdict.verdict == "unstable":
            assert e.verdict.verdict == "undetermined"

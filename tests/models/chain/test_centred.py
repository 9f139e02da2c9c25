"""A body hinged at its centre of mass (mechanics.chain.centred): the chain splits into the body alone (a rigid body
with its own tensor) and the chain without it, the body's mass a point at its hinge. Checked against what we did not
write: the classical rigid body (24 equilibria, its principal axes along the orbital axes, 4 of them energy-stable)
for each factor, SPEC.md's V derived separately with sympy (test_general.assert_critical: every equilibrium of the
whole chain a critical point, every family member too, and the family's turn), and msolve's real roots of each
factor's system.

Before (session 24): a body with products of inertia hinged at its centre on a bus in general position went to the
homotopy engine of two general bodies, where the coupling vanishes: 576 of N = 960 certified, `complete: false`; a
tilted axisymmetric body hinged at its centre was refused (413)."""

from __future__ import annotations

from collections import Counter
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st
from msolve_oracle import msolve_binary, real_solutions
from scipy.spatial.transform import Rotation
from test_general import FEW, assert_critical, tensors, vectors

import mechanics.chain.centred as centred
from mechanics.chain.centred import alone, centred_body, without_body
from mechanics.chain.cost import chain_cost
from mechanics.chain.engines import engine_for
from mechanics.chain.families import chain_family_judgements
from mechanics.chain.model import ChainBody, ChainModel, chain_system, principal, tilted_axis
from mechanics.chain.solve import solve_chain
from mechanics.chain.stability import chain_verdicts

O = (F(0), F(0), F(0))
masses = st.fractions(min_value=F(1, 2), max_value=200, max_denominator=3)


def carried_tensor(J, mass: F, other: F, a) -> np.ndarray:
    """The hinged body's tensor with the reduced mass M = m1 m2 / (m1 + m2) at its hinge a: J + M (|a|^2 I - a a^T)
    (written here from the two-body reduction, not from mechanics.chain.centred)."""
    M = float(mass * other / (mass + other))
    v = np.array(a, float)
    return np.array(J, float) + M * (v @ v * np.eye(3) - np.outer(v, v))


def assert_principal_axes_on_orbital_axes(J: np.ndarray, matrices) -> None:
    """R's rows are the orbital axes in the body's frame: R times the principal axes is a signed permutation."""
    _, axes = np.linalg.eigh(J)
    for R in matrices:
        assert np.allclose(np.sort(np.abs(R @ axes), axis=1), [[0, 0, 1]] * 3, atol=1e-8)


def distinct(J: np.ndarray) -> bool:
    w = np.linalg.eigvalsh(J)
    return bool(np.min(np.diff(w)) > 1e-3 * np.max(np.abs(w)))


@FEW
@given(masses, tensors(), vectors, masses, tensors(), st.booleans())
@example(
    F(100),
    ((F(30), F(2), F(-1)), (F(2), F(40), F(1, 2)), (F(-1), F(1, 2), F(50))),
    (F(1), F(2, 5), F(-1)),
    F(10),
    ((F(20), F(3), F(1)), (F(3), F(31), F(-2)), (F(1), F(-2), F(44))),
    True,
)
def test_a_body_hinged_at_its_centre_is_two_rigid_bodies(m1, J1, a, m2, J2, first):
    """24 x 24 = 576 equilibria, proven by the degree (each rigid body's 24 are simple), each body's principal axes
    on the orbital axes (body 1 with the reduced mass at its hinge), 4 x 4 = 16 energy-stable."""
    hinged = ChainBody(m1, J1, None, a) if first else ChainBody(m1, J1, a, None)
    centre = ChainBody(m2, J2, O, None) if first else ChainBody(m2, J2, None, O)
    model = ChainModel((hinged, centre) if first else (centre, hinged))
    k, j = (0, 1) if first else (1, 0)
    carried = carried_tensor(J1, m1, m2, a)
    assume(distinct(carried) and distinct(np.array(J2, float)))
    assert engine_for(model) == "split" and centred_body(model) == j
    assert chain_cost(model).seconds < 1
    r = solve_chain(model)
    assert r.complete and r.degree == r.complex_count == len(r.equilibria) == 576 and not r.families
    assert_principal_axes_on_orbital_axes(carried, [e.matrices[k] for e in r.equilibria])
    assert_principal_axes_on_orbital_axes(np.array(J2, float), [e.matrices[j] for e in r.equilibria])
    assert_critical(model, [e.matrices for e in r.equilibria])
    assert (
        len({tuple(np.round(np.concatenate([m.ravel() for m in e.matrices]), 6)) for e in r.equilibria})
        == 576
    )
    assert Counter(v.verdict for v in chain_verdicts(r))["stable"] == 16


def arm() -> ChainModel:
    """A bus in general position with an appendage (products of inertia) hinged at its centre."""
    J1 = ((F(300), F(7), F(-5)), (F(7), F(420), F(11)), (F(-5), F(11), F(510)))
    J2 = ((F(20), F(3), F(1)), (F(3), F(31), F(-2)), (F(1), F(-2), F(44)))
    return ChainModel((ChainBody(F(100), J1, None, (F(1), F(2, 5), F(-1, 3))), ChainBody(F(10), J2, O, None)))


@pytest.mark.skipif(msolve_binary() is None, reason="msolve not installed")
def test_each_factor_has_msolves_real_roots():
    """msolve's real roots of the body alone and of the chain without it (24 each); the chain's equilibria are
    exactly their pairs. (msolve on the whole chain's system: the same 576 in about 100 s here.)"""
    model = arm()
    r = solve_chain(model)
    j = centred_body(model)
    factors = [(without_body(model, j), [0]), (alone(model.bodies[j]), [1])]
    roots = []
    for factor, at in factors:
        boxes, _ = real_solutions(chain_system(factor))
        mids = np.array([[(lo + hi) / 2 for lo, hi in b] for b in boxes])
        assert len(mids) == 24
        roots.append((mids, at[0]))
    for e in r.equilibria:
        for mids, body in roots:
            v = np.concatenate([e.matrices[body][1], e.matrices[body][2]])
            assert np.sum(np.max(np.abs(mids - v), axis=1) < 1e-8) == 1
    assert len(r.equilibria) == 24 * 24


def test_the_middle_body_hinged_at_its_centre_joins_the_other_two():
    """Bus, an appendage with products of inertia hinged at its centre to both, a tip body: the chain without it is
    seed 001's two bodies (on their x axes), solved exactly; every equilibrium is a pair, complete by the degree."""
    J2 = ((F(20), F(3), F(1)), (F(3), F(31), F(-2)), (F(1), F(-2), F(44)))
    model = ChainModel(
        (
            ChainBody(F(100), principal(30, 40, 50), None, (F(1), F(0), F(0))),
            ChainBody(F(10), J2, O, O),
            ChainBody(F(5), principal(2, 12, 13), (F(-2), F(0), F(0)), None),
        )
    )
    assert engine_for(model) == "split" and engine_for(without_body(model, 1)) == "strata"
    r = solve_chain(model)
    rest = solve_chain(without_body(model, 1))
    assert r.complete and r.degree == 24 * rest.degree and len(r.equilibria) == 24 * len(rest.equilibria)
    assert_principal_axes_on_orbital_axes(np.array(J2, float), [e.matrices[1] for e in r.equilibria])
    rng = np.random.default_rng(0)
    assert_critical(
        model, [r.equilibria[i].matrices for i in rng.choice(len(r.equilibria), 300, replace=False)]
    )


def tilted_boom() -> ChainBody:
    """An axisymmetric body (moments 20, 20, 8) about the tilted axis (1, 1, 0), hinged at its centre."""
    u = np.array([1, 1, 0])
    J = tuple(tuple(F(20) * (a == b) + F(-12) * F(int(u[a] * u[b]), 2) for b in range(3)) for a in range(3))
    return ChainBody(F(10), J, O, None)  # type: ignore[arg-type]


def test_a_tilted_symmetric_body_hinged_at_its_centre_turns_on_families():
    """Its axis read from its tensor (J - mu I of rank one): every equilibrium lies on a circle of its turns about
    (1, 1, 0); each member and each turn of it is a critical point of V; the bus's 24 times the body's own."""
    bus = arm().bodies[0]
    model = ChainModel((bus, tilted_boom()))
    assert tilted_axis(model.bodies[1]) == (1, 1, 0) and engine_for(model) == "split"
    r = solve_chain(model)
    own = solve_chain(alone(model.bodies[1]))
    assert not r.equilibria and len(r.families) == 24 * len(own.families) and r.isolated_complete
    assert len(r.family_members) == 24 * len(own.family_members) > 0
    turned = r.families[: len(r.family_members)]  # the others lie in the slice: listed by their equations
    assert all("turns of body 2 about its axis (1, 1, 0)" in " ".join(f.equations) for f in turned)
    turn = Rotation.from_rotvec(0.7 * np.array([1, 1, 0]) / np.sqrt(2)).as_matrix()
    members = [e.matrices for e in r.family_members]
    assert_critical(model, members)
    assert_critical(model, [(R1, R2 @ turn.T) for R1, R2 in members])  # R -> R exp(theta u^): V unchanged
    judged = Counter(getattr(f.verdict, "verdict", "not judged") for f in chain_family_judgements(r))
    assert judged["stable"] >= 1 and judged["unstable"] >= 1
    # decoupled, the pencil is block diagonal: unstable when either factor is, stable (energy) when both are
    rest = solve_chain(without_body(model, 1))
    bus_verdicts = [(e.matrices[0], v.verdict) for e, v in zip(rest.equilibria, chain_verdicts(rest))]
    own_verdicts = [
        (e.matrices[0], f.verdict) for e, f in zip(own.family_members, chain_family_judgements(own))
    ]
    checked = 0
    for e, f in zip(r.family_members, chain_family_judgements(r)):
        (v1,) = [v for R, v in bus_verdicts if np.allclose(R, e.matrices[0], atol=1e-9)]
        (v2,) = [v.verdict for R, v in own_verdicts if np.allclose(R, e.matrices[1], atol=1e-9)]
        if "unstable" in (v1, v2):
            assert f.verdict.verdict == "unstable"
            checked += 1
        elif v1 == v2 == "stable":
            assert f.verdict.verdict == "stable"
            checked += 1
    assert checked == len(r.family_members)


def test_a_box_at_its_centre_with_a_sphere_off_its_centre():
    """Session 24's fuzz seed 217 in kind: a box hinged at its centre, a sphere hinged off its centre: the chain
    without the box is the sphere carrying the box's mass at its hinge, symmetric about the line through it; 192 of
    352 certified by the homotopy engine before, now every family of the pairs, isolated solutions complete."""
    bus = ChainBody(F(100), arm().bodies[0].inertia, None, O)
    sphere = ChainBody(F(10), principal(5, 5, 5), (F(1), F(2), F(0)), None)
    model = ChainModel((bus, sphere))
    assert engine_for(model) == "split"
    r = solve_chain(model)
    assert r.method == "basis" and r.isolated_complete and r.families
    members = [e.matrices for e in r.family_members]
    assert len(members) == 24 * len(solve_chain(without_body(model, 0)).family_members)
    assert_critical(model, members)


def test_a_chain_whose_equations_do_not_split_goes_whole(monkeypatch):
    """solve_split declines when the chain's system is not exactly the two systems' (checked before solving): the
    chain is then solved as a whole, by the engine after 'split'."""
    monkeypatch.setattr(centred, "same_equations", lambda ours, theirs: False)
    r = solve_chain(arm())
    assert r.method == "homotopy" and not any("hinged at its centre of mass" in n for n in r.notes)

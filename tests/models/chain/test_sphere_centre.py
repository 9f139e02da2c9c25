"""A sphere hinged at its centre (mechanics.chain.sphere): the chain one body shorter, the sphere's mass a point at its
hinge. Checked against what we did not write: SPEC.md's V derived separately with sympy (every member a critical
point of the whole chain's V, the sphere in any orientation: test_general.assert_critical), and the classical count
for one rigid body (24 equilibria, 4 energy-stable) when the sphere hangs on a single body.

Before: 413, "turns freely about several axes (a sphere hinged at its centre turns about every axis)"."""

from __future__ import annotations

from collections import Counter
from fractions import Fraction as F

import numpy as np
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from test_general import FEW, assert_critical, tensors, vectors

from mechanics.chain.centred import carrying, without_body
from mechanics.chain.cost import chain_cost
from mechanics.chain.engines import engine_for
from mechanics.chain.families import chain_family_judgements
from mechanics.chain.family import reversed_chain
from mechanics.chain.model import ChainBody, ChainModel, principal
from mechanics.chain.solve import solve_chain
from mechanics.chain.sphere import centre_sphere

O = (F(0), F(0), F(0))

masses = st.fractions(min_value=F(1, 2), max_value=20, max_denominator=3)
radii = st.fractions(min_value=F(1, 7), max_value=5, max_denominator=7)


def sphere(mass: F, moment: F, prev: bool, nxt: bool) -> ChainBody:
    return ChainBody(mass, principal(moment, moment, moment), O if prev else None, O if nxt else None)


def distinct_moments(J) -> bool:
    """The tensor's principal moments are distinct: its characteristic polynomial's discriminant is not 0."""
    lam = sp.Symbol("lam")
    return sp.discriminant(sp.Matrix(J).charpoly(lam).as_expr(), lam) != 0


def assert_critical_whatever_the_sphere(model: ChainModel, members, j: int, seed: int = 0) -> None:
    """Each member, and each with the sphere turned by a random rotation, a critical point of the chain's V."""
    rng = np.random.default_rng(seed)
    assert_critical(model, members)
    for R in members[:12]:
        moved = list(R)
        moved[j] = Rotation.random(random_state=rng).as_matrix()
        assert_critical(model, [tuple(moved)])


@FEW
@given(masses, tensors(), vectors, masses, radii)
def test_a_sphere_on_one_body_gives_the_rigid_bodys_24_families_4_stable(m1, J1, hinge, m2, a):
    """A body in general position (products of inertia, the hinge off its axes) with a sphere hinged at its centre at
    the hinge: the body with a point mass there is one rigid body, 24 equilibria of which 4 stable, each now a family
    of the sphere's orientations; every member critical for the whole chain's V, whatever the sphere's orientation."""
    model = ChainModel((ChainBody(m1, J1, None, hinge), sphere(m2, a, True, False)))
    assume(distinct_moments(without_body(model, 1).bodies[0].inertia))  # else the rigid body's own families
    assert centre_sphere(model) == 1 and engine_for(model) == "sphere"
    assert chain_cost(model).seconds < 10 and "sphere hinged at its centre" in chain_cost(model).case
    r = solve_chain(model)
    assert r.equilibria == () and r.isolated_complete and not r.complete
    assert len(r.families) == len(r.family_members) == 24
    assert all(f.dimension == 3 for f in r.families)
    assert Counter(j.verdict.verdict for j in chain_family_judgements(r))["stable"] == 4
    members = [e.matrices for e in r.family_members]
    assert all(np.allclose(R[1], np.eye(3)) for R in members)  # the sphere's axes along the orbital frame's
    assert_critical_whatever_the_sphere(model, members, 1)
    assert "sphere hinged at its centre" in r.notes[0]


def test_the_point_mass_is_carried_by_huygens_steiner():
    """The carried body's mass, centre and inertia are those of the body and the point mass summed about their common
    centre, computed here point by point from a cloud with the body's inertia."""
    J = ((F(5), F(1, 2), F(0)), (F(1, 2), F(6), F(1, 3)), (F(0), F(1, 3), F(7)))
    body = ChainBody(F(3), J, (F(-1), F(1, 2), F(0)), (F(1), F(1, 3), F(-1, 2)))
    carried, c = carrying(body, body.next, F(2))  # type: ignore[arg-type]
    assert carried.mass == 5 and c == tuple(F(2, 5) * x for x in body.next)  # type: ignore[union-attr]
    assert carried.prev == tuple(x - y for x, y in zip(body.prev, c))  # type: ignore[arg-type]
    assert carried.next == tuple(x - y for x, y in zip(body.next, c))  # type: ignore[arg-type]
    # the inertia about c of the body (J about its centre, mass 3 there) and of 2 at h: sum of m (|r|^2 I - r r^T)
    h = np.array([float(x) for x in body.next])  # type: ignore[union-attr]
    cc = np.array([float(x) for x in c])

    def point(m, r):
        return m * (r @ r * np.eye(3) - np.outer(r, r))

    expected = np.array(J, float) + point(3, -cc) + point(2, h - cc)
    assert np.allclose(np.array(carried.inertia, float), expected, atol=1e-12)


def _panel() -> ChainBody:
    return ChainBody(
        F(3),
        ((F(4), F(1, 7), F(0)), (F(1, 7), F(5), F(-1, 3)), (F(0), F(-1, 3), F(6))),
        None,
        (F(1, 2), F(-1), F(1, 5)),
    )


def _bus(prev=True, nxt=True) -> ChainBody:
    J = ((F(30), F(1, 3), F(-1, 2)), (F(1, 3), F(40), F(1, 5)), (F(-1, 2), F(1, 5), F(50)))
    return ChainBody(
        F(9), J, (F(-1), F(1, 3), F(1, 2)) if prev else None, (F(1), F(1, 2), F(-1)) if nxt else None
    )


def test_a_sphere_last_first_or_between_on_spatial_bodies():
    """A panel, a bus and a sphere hinged at its centre, the sphere last, first (the chain read the other way) or
    between them: the two-body chain without it by continuation (N = 960), each of its real equilibria a family of the
    sphere's orientations, every member critical for the whole chain's V."""
    tip = sphere(F(2), F(1, 3), True, False)
    last = ChainModel((_panel(), _bus(nxt=True), tip))
    first = reversed_chain(last)  # the sphere first: the same satellite read from its other end
    between = ChainModel(
        (_panel(), sphere(F(2), F(1, 3), True, True), ChainBody(F(9), _bus().inertia, _bus().prev, None))
    )
    for model, j in ((last, 2), (first, 0), (between, 1)):
        assert centre_sphere(model) == j and engine_for(model) == "sphere"
        assert without_body(model, j).n == 2
        r = solve_chain(model)
        assert r.method == "homotopy" and r.equilibria == () and r.families
        assert r.completeness is not None and r.completeness.certified == r.completeness.bound == 960, r.notes
        members = [e.matrices for e in r.family_members]
        assert len(members) == len(r.families)
        assert_critical_whatever_the_sphere(model, members, j, seed=j)


def test_a_body_hinged_off_its_centre_or_not_isotropic_is_no_centre_sphere():
    off = ChainBody(F(2), principal(1, 1, 1), (F(1, 2), F(0), F(0)), None)
    flat = ChainBody(F(2), principal(1, 1, 2), O, None)
    for tip in (off, flat):
        assert centre_sphere(ChainModel((_bus(prev=False), tip))) is None


def test_a_sphere_first_on_a_bus_with_a_boom_gives_families_of_dimension_four():
    """The chain without the sphere has a free body of its own (a boom symmetric about its x axis, hinged on it): each
    of its families (the boom's turns) is one more dimension with the sphere's orientations, every member critical
    for the whole chain's V, whatever the sphere's orientation; the notes say how the bodies are renumbered."""
    boom = ChainBody(F(2), principal(F(1, 2), 7, 7), (F(-2), F(0), F(0)), None)
    model = ChainModel((sphere(F(2), F(1), False, True), _bus(), boom))
    r = solve_chain(model)
    assert r.families and all(f.dimension == 4 for f in r.families)
    assert len(r.family_members) == len(r.families)
    assert "its body k is this chain's body k + 1 from body 1 on" in r.notes[0]
    assert_critical_whatever_the_sphere(model, [e.matrices for e in r.family_members], 0)

"""Chains whose every body turns freely about its own axis (mechanics.chain.directions): the equilibria are the
critical points of V in the axes' directions e_i = R_i u_i. Checked against what we did not write: msolve's real
roots of the chain's own torques on an oblique slice (built here, not by the engine), the exact two-body engine in
seed 001's geometry, and SPEC.md's V derived separately with sympy (every member a critical point of the whole
chain's V, and every turn of it about each axis too).

Before (session 24): two such bodies hinged off their frames' axes (two cubes hinged at an edge, a cube bus with a
boom on its axis) were refused, 413."""

from __future__ import annotations

from collections import Counter
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from msolve_oracle import msolve_binary, real_solutions
from scipy.spatial.transform import Rotation
from test_general import FEW, assert_critical

from groebner.system import Polynomial, System
from mechanics.chain.cost import chain_cost
from mechanics.chain.directions import axes_of, direction_system, solve_directions, turns_are_symmetries
from mechanics.chain.engines import engine_for
from mechanics.chain.families import chain_family_judgements, chain_family_verdict
from mechanics.chain.model import (
    ChainBody,
    ChainModel,
    principal,
    slice_normals,
    torque_polynomials,
    variables,
)
from mechanics.chain.solve import solve_chain
from mechanics.chain.velocity_split import solve_by_velocity

CUBE = principal(F(400), F(400), F(400))


def symmetric_about(u, lam, mu):
    """mu I + (lam - mu) u u^T / |u|^2: moment lam about u, mu across."""
    uu = sum(F(x) ** 2 for x in u)
    return tuple(
        tuple(F(mu) * (a == b) + (F(lam) - F(mu)) * F(u[a]) * F(u[b]) / uu for b in range(3))
        for a in range(3)
    )


def cube_and_boom() -> ChainModel:
    """A cube bus (isotropic) hinged off its centre, a boom hinged at its end on its axis."""
    return ChainModel(
        (
            ChainBody(F(1000), CUBE, None, (F(1, 2), F(1, 3), F(1, 2))),
            ChainBody(F(10), principal(F(1, 2), F(40), F(40)), (F(-2), F(0), F(0)), None),
        )
    )


def axis_directions(model: ChainModel, members) -> set[tuple]:
    axes = [np.array(u, float) for u in axes_of(model)]
    return {tuple(np.round(np.concatenate([R[i] @ axes[i] for i in range(model.n)]), 6)) for R in members}


def assert_families_critical(model: ChainModel, answer) -> None:
    """Each member, and each member turned about every body's axis, is a critical point of SPEC.md's V."""
    members = [e.matrices for e in answer.family_members]
    assert_critical(model, members)
    turns = [
        Rotation.from_rotvec(0.9 * np.array(u, float) / np.linalg.norm(np.array(u, float))).as_matrix()
        for u in axes_of(model)
    ]
    assert_critical(model, [tuple(R @ T.T for R, T in zip(Rs, turns)) for Rs in members])


def oblique_slice(model: ChainModel) -> System:
    """The chain's torques about w1_i and w2_i (normal to each axis u_i; about u_i it vanishes identically), the
    slice (y_i + z_i) . w1_i = 0 and the unit rows: written here from torque_polynomials, not by the engine. A
    family meets the slice at isolated points unless y_i + z_i lies along u_i."""
    T = torque_polynomials(model)
    nv = 6 * model.n

    def mono(*idx: int) -> tuple[int, ...]:
        e = [0] * nv
        for k in idx:
            e[k] += 1
        return tuple(e)

    def along(polys, w) -> Polynomial:
        terms: dict = {}
        for f, c in zip(polys, w):
            for m, a in f.terms:
                terms[m] = terms.get(m, F(0)) + F(c) * a
        return Polynomial.from_terms(terms)

    eqs = []
    for i, u in enumerate(axes_of(model)):
        w1, w2 = slice_normals(u)
        eqs += [along(T[3 * i : 3 * i + 3], w1), along(T[3 * i : 3 * i + 3], w2)]
        y, z = range(6 * i, 6 * i + 3), range(6 * i + 3, 6 * i + 6)
        eqs.append(
            Polynomial.from_terms(
                {mono(k): F(w1[c]) for c, k in enumerate(y)} | {mono(k): F(w1[c]) for c, k in enumerate(z)}
            )
        )
        eqs += [
            Polynomial.from_terms({**{mono(k, k): F(1) for k in y}, mono(): F(-1)}),
            Polynomial.from_terms({**{mono(k, k): F(1) for k in z}, mono(): F(-1)}),
            Polynomial.from_terms({mono(a, b): F(1) for a, b in zip(y, z)}),
        ]
    return System(variables(model.n, False), tuple(eqs))


@pytest.mark.skipif(msolve_binary() is None, reason="msolve not installed")
def test_a_cube_bus_with_a_boom_is_msolves():
    """msolve's real roots of the oblique slice (96, four meetings per family) give the same 24 axis directions as
    the engine's 24 families; each member and its turns are critical points of V."""
    model = cube_and_boom()
    assert engine_for(model) == "directions" and chain_cost(model).seconds <= 1
    r = solve_chain(model)
    assert len(r.families) == len(r.family_members) == 24 and not r.equilibria and r.isolated_complete
    boxes, _ = real_solutions(oblique_slice(model))
    mids = [np.array([(lo + hi) / 2 for lo, hi in b]) for b in boxes]
    theirs = [
        [
            np.vstack(
                [
                    np.cross(v[6 * i : 6 * i + 3], v[6 * i + 3 : 6 * i + 6]),
                    v[6 * i : 6 * i + 3],
                    v[6 * i + 3 : 6 * i + 6],
                ]
            )
            for i in range(2)
        ]
        for v in mids
    ]
    assert axis_directions(model, [e.matrices for e in r.family_members]) == axis_directions(model, theirs)
    assert_families_critical(model, r)


def test_in_seed_geometry_the_exact_two_body_engine_agrees():
    """A cube hinged at a face's centre and a boom on its axis: seed 001's geometry, both bodies free. The exact
    two-body engine's members lie on the engine's families (it lists the families that lie in its slice by their
    equations, the engine lists every family by a member), with the same verdicts."""
    model = ChainModel(
        (
            ChainBody(F(1000), CUBE, None, (F(1, 2), F(0), F(0))),
            ChainBody(F(10), principal(F(1, 2), F(40), F(40)), (F(-2), F(0), F(0)), None),
        )
    )
    assert engine_for(model) == "strata"
    ours, theirs = solve_directions(model), solve_chain(model)
    key = lambda e: next(iter(axis_directions(model, [e.matrices])))  # noqa: E731
    mine = {key(e): j.verdict.verdict for e, j in zip(ours.family_members, chain_family_judgements(ours))}
    seed = {key(e): j.verdict.verdict for e, j in zip(theirs.family_members, chain_family_judgements(theirs))}
    assert set(seed) <= set(mine) and len(mine) == len(ours.family_members) == 20
    assert all(mine[k] == v for k, v in seed.items())


def free_body(draw, first: bool, last: bool) -> ChainBody:
    """A cube (isotropic, hinged anywhere off its centre) or a body symmetric about a random rational axis u with
    its hinge points on u."""
    mass = draw(st.fractions(min_value=1, max_value=500, max_denominator=3))
    u = draw(st.tuples(*[st.integers(-3, 3)] * 3).filter(lambda v: sum(1 for c in v if c) >= 2))
    t = [draw(st.fractions(min_value=F(1, 4), max_value=3, max_denominator=4)) for _ in range(2)]
    prev = None if first else tuple(-t[0] * c for c in u)
    nxt = None if last else tuple(t[1] * c for c in u)
    if draw(st.booleans()):
        A = draw(st.fractions(min_value=1, max_value=50, max_denominator=3))
        return ChainBody(mass, principal(A, A, A), prev, nxt)  # type: ignore[arg-type]
    lam, mu = (draw(st.fractions(min_value=F(1, 3), max_value=50, max_denominator=3)) for _ in range(2))
    return ChainBody(mass, symmetric_about(u, lam, mu), prev, nxt)  # type: ignore[arg-type]


@st.composite
def free_pairs(draw) -> ChainModel:
    return ChainModel((free_body(draw, True, False), free_body(draw, False, True)))


@FEW
@given(free_pairs())
def test_two_free_bodies_anywhere(model):
    """Random cubes and symmetric bodies on random tilted axes: every family's member and its turns are critical
    points of V; families are real critical points of V(e), never more than the complex count."""
    assert engine_for(model) == "directions"  # tilted axes: not seed 001's geometry
    r = solve_chain(model)
    assert not r.equilibria and len(r.family_members) <= r.complex_count
    assert all(f.dimension >= 2 for f in r.families)
    assert_families_critical(model, r)


def three_free() -> ChainModel:
    """A boom, a cube bus hinged at two opposite points, a tilted boom: every body free about its own axis."""
    return ChainModel(
        (
            ChainBody(F(10), principal(F(1, 2), F(40), F(40)), None, (F(2), F(0), F(0))),
            ChainBody(F(1000), CUBE, (F(1, 2), F(1, 3), F(1, 2)), (F(-1, 2), F(-1, 3), F(-1, 2))),
            ChainBody(F(5), symmetric_about((1, 2, 2), F(1, 4), 20), (F(-1), F(-2), F(-2)), None),
        )
    )


def test_three_free_bodies_are_solved_branch_by_branch():
    """Three free bodies go to the directions engine (before session 26: the whole ideal ran out of memory at random
    designs, 413): 216 critical points over 8 branches at the orbital velocity, 120 families, every member and turn
    critical, both verdicts present."""
    model = three_free()
    assert engine_for(model) == "directions" and chain_cost(model).seconds <= 10
    r = solve_chain(model)
    assert len(r.family_members) == 120 and r.complex_count == r.degree == 216 and r.isolated_complete
    assert any(n.startswith("every family is listed (proven)") for n in r.notes)
    assert any("8 branches" in n for n in r.notes)
    assert_families_critical(model, r)
    verdicts = Counter(j.verdict.verdict for j in chain_family_judgements(r))
    assert verdicts["stable"] >= 1 and verdicts["unstable"] >= 1


def four_free() -> ChainModel:
    """three_free with a third body between the bus and the tilted boom, symmetric about (0, 1, 1) and hinged on it."""
    boom, bus, tilted = three_free().bodies
    middle = ChainBody(F(40), symmetric_about((0, 1, 1), 3, 30), (F(0), F(-1), F(-1)), (F(0), F(2), F(2)))
    return ChainModel((boom, bus, middle, tilted))


@pytest.mark.slow
def test_four_free_bodies_are_all_listed():
    """Four free bodies: 1 296 = 6^4 critical points over 16 branches, the one with every axis across the velocity
    (4^4 = 256) by a total-degree homotopy (Bezout's count reached: proven), the others exactly; every family's member
    and its turns critical; routed to the directions engine as a job (its estimate over the synchronous budget)."""
    model = four_free()
    assert engine_for(model) == "directions" and 10 < chain_cost(model).seconds < float("inf")
    r = solve_directions(model)
    assert r.complex_count == r.degree == 1296 and r.isolated_complete
    assert any(n.startswith("every family is listed (proven)") for n in r.notes)
    assert any("256 of Bezout's 256" in n for n in r.notes)
    assert_families_critical(model, r)


def real_critical_points(model: ChainModel, points) -> set[tuple]:
    return {tuple(np.round(np.asarray(p, float), 6)) for p in points}


@pytest.mark.slow
@pytest.mark.skipif(msolve_binary() is None, reason="msolve not installed")
def test_three_free_bodies_are_msolves():
    """msolve's real roots of the whole critical points' system (12 unknowns, 10-15 s) are the engine's real points
    one to one: the branches lose none and add none."""
    model = three_free()
    system = direction_system(model, axes_of(model))
    boxes, _ = real_solutions(system)
    theirs = real_critical_points(model, [[(lo + hi) / 2 for lo, hi in b] for b in boxes])
    ours = real_critical_points(model, [p.values for p in solve_by_velocity(system, model.n).real])
    assert len(boxes) == len(theirs) == 120 and ours == theirs


@st.composite
def free_triples(draw) -> ChainModel:
    return ChainModel(
        (free_body(draw, True, False), free_body(draw, False, False), free_body(draw, False, True))
    )


@FEW
@given(free_triples())
def test_three_free_bodies_anywhere(model):
    """Random cubes and symmetric bodies on random tilted axes, three in a chain: every member and its turns are
    critical points of V, never more families than critical points, and every family proven listed unless a branch
    has a curve of critical points or the answer says why not (a branch not complete, or a point that may lie on two
    branches: degenerate designs; hypothesis found one with unit masses and moments, e_iX = nu_i = 0 at points)."""
    assert engine_for(model) == "directions"
    r = solve_chain(model)
    assert not r.equilibria and len(r.family_members) <= r.complex_count
    if r.isolated_complete:
        assert any(n.startswith("every family is listed (proven)") for n in r.notes)
    elif all(
        f.dimension == 3 for f in r.families
    ):  # no curve of critical points: a point on two branches says so
        assert any("not claimed complete" in n or "is not complete" in n for n in r.notes)
    assert_families_critical(model, r)


def test_two_cubes_hinged_at_an_edge_are_a_dumbbell():
    """Two equal cubes: V depends only on the line between their centres, so besides isolated critical points the
    directions form curves (the pair turning about that line): families of dimension 3, listed by their equations."""
    cube = principal(F(1, 6), F(1, 6), F(1, 6))
    model = ChainModel(
        (
            ChainBody(F(1), cube, None, (F(1, 2), F(1, 2), F(0))),
            ChainBody(F(1), cube, (F(-1, 2), F(1, 2), F(0)), None),
        )
    )
    assert engine_for(model) == "directions"
    r = solve_chain(model)
    assert r.family_members and any(f.dimension == 3 for f in r.families) and not r.complete
    assert not any(n.startswith("every family is listed") for n in r.notes)
    assert_families_critical(model, r)


def test_one_body_on_a_tilted_axis_is_the_rigid_body_in_its_own_frame():
    """A body symmetric about (1, 2, 2) alone: its axis along +-X, +-Y, +-Z, six circles, each with a member and
    judged; the rigid body's engine (mechanics.rigid_body) on the same moments in the body's own frame lists them as
    three (its axis along an orbital axis, either way: one zero pattern) with the same verdicts."""
    lam, mu = F(8), F(20)
    tilted = ChainModel((ChainBody(F(3), symmetric_about((1, 2, 2), lam, mu)),))
    own = ChainModel((ChainBody(F(3), principal(lam, mu, mu)),))
    assert engine_for(tilted) == "directions" and engine_for(own) == "rigid"
    r, rigid = solve_chain(tilted), solve_chain(own)
    assert len(r.families) == len(r.family_members) == 6 and not r.equilibria
    assert_families_critical(tilted, r)
    ours = Counter(j.verdict.verdict for j in chain_family_judgements(r))
    theirs = Counter(j.verdict.verdict for j in chain_family_judgements(rigid))
    assert len(rigid.families) == 3 and ours == Counter({v: 2 * k for v, k in theirs.items()})


def judged_one_by_one(r) -> list[str]:
    """Every family judged at its own member, no orbit shared (what chain_family_judgements did before session 27)."""
    return [chain_family_verdict(r.model, e).verdict for e in r.family_members]


@FEW
@given(free_triples())
def test_a_turn_of_the_satellite_keeps_a_familys_verdict(model):
    """The families are judged once per orbit of the turns by pi about the orbital axes (`member_orbits`): at random
    triples, each family's shared verdict is the one its own member gets, the orbits have at most 4 members, and a
    proven list has them (four free bodies: 648 verdicts in 1.8 s, 13.5 s one by one)."""
    r = solve_chain(model)
    shared = [j.verdict.verdict for j in chain_family_judgements(r)][: len(r.family_members)]
    assert shared == judged_one_by_one(r)
    if r.isolated_complete:
        sizes = Counter(r.member_orbits)
        assert len(r.member_orbits) == len(r.family_members) and max(sizes.values()) <= 4


def test_the_test_designs_orbits_share_verdicts():
    model = three_free()
    reduced = direction_system(model, axes_of(model))
    assert turns_are_symmetries(reduced, 3)
    e1Y, e1Z = (reduced.variables.index(v) for v in ("e1Y", "e1Z"))
    yz = tuple(int(j in (e1Y, e1Z)) for j in range(reduced.nvars))
    cross = Polynomial.from_terms({yz: F(1), (0,) * reduced.nvars: F(-1)})  # e1Y e1Z - 1
    assert not turns_are_symmetries(reduced.add(cross), 3)  # a Y Z term: the turns about Z and Y are none
    r = solve_chain(model)
    assert len(set(r.member_orbits)) < len(r.family_members) / 2  # most families share a verdict with others
    assert [j.verdict.verdict for j in chain_family_judgements(r)][:120] == judged_one_by_one(r)


WIDE_BOXES = {  # a random four-free design (session 27) whose all-across branch had boxes of 5e-8
    "masses": (F(406, 3), F(409, 2), F(236), F(53, 2)),
    "tensors": (
        principal(F(25, 3), F(25, 3), F(25, 3)),
        ((F(16), F(0), F(0)), (F(0), F(47, 3), F(1, 3)), (F(0), F(1, 3), F(47, 3))),
        principal(F(29, 3), F(16), F(16)),
        ((F(47, 3), F(-1), F(-1)), (F(-1), F(47, 3), F(-1)), (F(-1), F(-1), F(47, 3))),
    ),
    "prev": (None, (F(0), F(-3, 2), F(3, 2)), (F(5), F(0), F(0)), (F(9), F(9), F(9))),
    "next": ((F(6, 5), F(3, 10), F(3, 10)), (F(0), F(21, 4), F(-21, 4)), (F(-5), F(0), F(0)), None),
}


EXACT_WIDE_BOXES = {  # another (session 27): boxes of 1e-8 on exact branches, 8 of 232 families undetermined
    "masses": (F(212), F(396), F(497, 3), F(355)),
    "tensors": (
        (
            (F(155, 9), F(-25, 9), F(-25, 9)),
            (F(-25, 9), F(155, 9), F(-25, 9)),
            (F(-25, 9), F(-25, 9), F(155, 9)),
        ),
        (
            (F(755, 42), F(-29, 14), F(-29, 21)),
            (F(-29, 14), F(523, 42), F(-29, 7)),
            (F(-29, 21), F(-29, 7), F(334, 21)),
        ),
        (
            (F(356, 21), F(-20, 7), F(-10, 7)),
            (F(-20, 7), F(102, 7), F(20, 21)),
            (F(-10, 7), F(20, 21), F(92, 7)),
        ),
        principal(F(4, 3), F(4, 3), F(4, 3)),
    ),
    "prev": (
        None,
        (F(-9, 4), F(-27, 4), F(-9, 2)),
        (F(15, 4), F(-5, 2), F(-5, 4)),
        (F(19, 10), F(-8, 5), F(13, 10)),
    ),
    "next": ((F(-3, 4), F(-3, 4), F(-3, 4)), (F(9, 4), F(27, 4), F(9, 2)), (F(-9, 2), F(3), F(3, 2)), None),
}


@pytest.mark.slow
@pytest.mark.parametrize("d, families", [(WIDE_BOXES, 316), (EXACT_WIDE_BOXES, 232)], ids=["across", "exact"])
def test_four_free_bodies_with_ill_conditioned_points_are_all_judged(d, families):
    """The all-across branch's boxes took their radius from multipliers of about 4e3, so the axes' components had
    boxes of 5e-8 and 66 of 316 families stayed undetermined (each with growing modes LAPACK sees: Re up to 24); at
    the second design exact branches' boxes of 1e-8 left 8 of 232. Tightened at 128 bits
    (homotopy.certification.tightened), every family is judged, and every member is still a critical point of
    SPEC's V."""
    model = ChainModel(tuple(ChainBody(*b) for b in zip(d["masses"], d["tensors"], d["prev"], d["next"])))
    assert engine_for(model) == "directions"
    r = solve_directions(model)
    assert r.complex_count == r.degree == 1296 and r.isolated_complete and len(r.family_members) == families
    verdicts = Counter(j.verdict.verdict for j in chain_family_judgements(r))
    assert verdicts["undetermined"] == 0 and verdicts["stable"] >= 1, verdicts
    assert_families_critical(model, r)

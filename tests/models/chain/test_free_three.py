"""Three spatial bodies of which one is symmetric about an axis with its hinge points on it (a boom at the end of a
bus with a panel, or between them): the gauge slice's kept starts (mechanics.chain.starts, `3:--x`, `3:--y`, `3:--z`,
and the middle body free `3:-x-`, `3:-y-`, `3:-z-`), the same start read from the chain's other end
(mechanics.chain.family.Reversal), and the answer's members checked against a potential derived separately (SPEC.md's
V, tests/models/chain/test_general.py)."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from scipy.spatial import cKDTree
from test_free_general import assert_critical_turned
from test_general import assert_critical

from mechanics.chain.cost import chain_cost
from mechanics.chain.engines import engine_for
from mechanics.chain.family import Layout, Reversal, Slice, member_at, reversed_chain, system_at
from mechanics.chain.model import (
    SLICE_COLUMN,
    ChainBody,
    ChainModel,
    chain_system,
    free_axes,
    principal,
    q_matrix,
)
from mechanics.chain.solve import solve_chain
from mechanics.chain.starts import FINITE, start_of
from mechanics.chain.symmetry import orbital_rotations

LAST = (None, None, 0)
N = 13568
"""The kept starts' count, each axis: a total-degree run and five loops at a random complex member (x: 13 309, then
13 553, 13 566, 13 568, 13 568, 13 568), and the same at a second random member (seed 1)."""

PANEL = ((F(4), F(1, 7), F(0)), (F(1, 7), F(5), F(-1, 3)), (F(0), F(-1, 3), F(6)))
BUS = ((F(30), F(1, 3), F(-1, 2)), (F(1, 3), F(40), F(1, 5)), (F(-1, 2), F(1, 5), F(50)))


def satellite(boom_axis: int = 0, at: int = 2) -> ChainModel:
    """A panel and a bus with products of inertia and hinges off their axes, and a boom symmetric about its axis
    `boom_axis` hinged on it: last (at = 2), first (at = 0: the chain read from its other end) or between them."""
    boom = principal(*(F(1, 2) if i == boom_axis else F(7) for i in range(3)))
    hinge = tuple(F(-2) if i == boom_axis else F(0) for i in range(3))
    bodies = [
        ChainBody(F(3), PANEL, None, (F(1, 2), F(-1), F(1, 5))),
        ChainBody(F(9), BUS, (F(-1), F(1, 3), F(1, 2)), (F(1), F(1, 2), F(-1))),
        ChainBody(F(2), boom, hinge, None),  # type: ignore[arg-type]
    ]
    if at == 1:
        middle = ChainBody(F(2), boom, hinge, tuple(-c for c in hinge))  # type: ignore[arg-type]
        bodies = [bodies[0], middle, ChainBody(F(9), BUS, (F(-1), F(1, 3), F(1, 2)), None)]
    model = ChainModel(tuple(bodies))
    return reversed_chain(model) if at == 0 else model


@pytest.mark.parametrize("at", [2, 1])
@pytest.mark.parametrize("k", [0, 1, 2])
def test_kept_start_of_three_bodies_one_free(k, at):
    """For each axis, the last body free or the middle one: N distinct solutions of the family's member p0 on the
    slice, all below FINITE, closed under the turns by pi about the orbital axes; the evidence names the pattern."""
    free = tuple(k if j == at else None for j in range(3))
    s = start_of(3, free)
    x = s.x0
    assert len(x) == N and np.max(np.abs(x)) < FINITE
    assert np.max(np.abs(member_at(Layout(3, free), s.p0).value(x))) < 1e-8 * (1 + np.abs(x).max()) ** 2
    tree = cKDTree(np.hstack([x.real, x.imag]))
    assert tree.query(np.hstack([x.real, x.imag]), k=2, p=np.inf)[0][:, 1].min() > 1e-6
    names = chain_system(satellite(k, at)).variables
    for g in orbital_rotations(tuple(names[i] for i in Slice(Layout(3, free)).columns)):
        images = x * np.array(g)
        assert tree.query(np.hstack([images.real, images.imag]), p=np.inf)[0].max() < 1e-7
    assert f"body {at + 1} symmetric about its {'xyz'[k]} axis" in s.evidence


def test_the_reversed_chain_is_the_same_system_reordered():
    """reversed_chain's Q is Q with the bodies' blocks reversed (exactly), system_at is equivariant under that
    (quadrics and unknowns moved blockwise), and Reversal carries the other end's slice onto this one's."""
    model = satellite(at=0)
    n = 3
    blocks = [3 * (n - 1 - j) + a for j in range(n) for a in range(3)]
    Q = np.array(q_matrix(model), dtype=object)
    assert (Q[np.ix_(blocks, blocks)] == np.array(q_matrix(reversed_chain(model)), dtype=object)).all()
    rng = np.random.default_rng(3)
    A = rng.normal(size=(9, 9)) + 1j * rng.normal(size=(9, 9))
    Q = A + A.T
    mine, theirs = system_at(n, Q), system_at(n, Q[np.ix_(blocks, blocks)])
    flip = Reversal(Layout(n, free_axes(model)))
    assert flip.other.free == LAST
    here, there = Slice(flip.layout).quadratic(mine), flip.quadratic(Slice(flip.other).quadratic(theirs))
    assert (
        np.array_equal(here.c, there.c)
        and np.array_equal(here.L, there.L)
        and np.array_equal(here.H, there.H)
    )


@pytest.mark.parametrize("at", [0, 1, 2])
@pytest.mark.parametrize("k", [0, 1, 2])
def test_routes_of_three_bodies_with_a_free_one(k, at):
    """A boom first, between the other two or last, on any of its axes: the homotopy engine on the gauge slice, as a
    job (the estimate over the default budget of 10 s)."""
    model = satellite(k, at)
    assert free_axes(model) == tuple(k if j == at else None for j in range(3))
    assert engine_for(model) == "homotopy"
    cost = chain_cost(model)
    assert 10 < cost.seconds < float("inf") and "gauge slice" in cost.case


@pytest.mark.slow
def test_a_boom_first_on_a_bus_with_a_panel_answers_its_families():
    """The boom first: the start of the boom last, read from the other end. All N of the slice certified, no isolated
    equilibrium, every member of a family a critical point of V (derived separately) with the boom's slice entry 0,
    and still critical when the boom is turned about its axis; the families in the slice not looked for (said)."""
    model = satellite(at=0)
    r = solve_chain(model)
    c = r.completeness
    assert r.method == "homotopy" and c is not None and c.bound == N and not c.proven
    assert r.complex_count == c.certified == N, r.notes
    assert "read from its other end" in c.evidence
    assert r.equilibria == () and r.isolated_complete and not r.complete
    assert len(r.families) == len(r.family_members) > 0 and r.in_slice == 0
    assert any("not described here" in n for n in r.notes)
    members = [e.matrices for e in r.family_members]
    assert all(R[0][1][2] == 0 for R in members)  # row 2's z entry: the slice of a body free about x
    assert_critical(model, members)
    assert_critical_turned(model, members, 0, 0, seed=0)


@pytest.mark.slow
@pytest.mark.parametrize("k", [0, 1])
def test_a_boom_between_a_panel_and_a_bus_answers_its_families(k):
    """The boom between the other two, hinged at both ends on its x or y axis (a boom carrying a tip body): the
    starts `3:-x-`, `3:-y-`. All its N certified, no isolated equilibrium, every member critical for V with the
    boom's slice entry 0, and still critical when the boom is turned about its axis."""
    model = satellite(k, at=1)
    free = (None, k, None)
    r = solve_chain(model)
    c = r.completeness
    assert c is not None and c.bound == c.certified == r.complex_count == len(start_of(3, free).x0)
    assert r.equilibria == () and r.isolated_complete and r.family_members, r.notes
    members = [e.matrices for e in r.family_members]
    assert all(R[1][1][SLICE_COLUMN[k]] == 0 for R in members)
    assert_critical(model, members)
    assert_critical_turned(model, members, 1, k, seed=1)


def boom_on(k: int) -> tuple:
    """A boom symmetric about its axis k, and its hinge point on that axis."""
    return principal(*(F(1, 2) if i == k else F(7) for i in range(3))), tuple(
        F(2) if i == k else F(0) for i in range(3)
    )


def two_booms(first: int = 0, last: int = 0) -> ChainModel:
    """A bus with products of inertia and hinges off its axes between two booms, each symmetric about its axis
    (`first`, `last`) and hinged on it: the commonest satellite with two appendages, both turning freely."""
    (J1, h1), (J3, h3) = boom_on(first), boom_on(last)
    return ChainModel(
        (
            ChainBody(F(2), J1, None, h1),  # type: ignore[arg-type]
            ChainBody(F(9), BUS, (F(-1), F(1, 3), F(1, 2)), (F(1), F(1, 2), F(-1))),
            ChainBody(F(3), J3, tuple(-c for c in h3), None),  # type: ignore[arg-type]
        )
    )


PAIRS = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
"""The kept starts of the first and the last free (`3:x-x` ... `3:y-z`); (1, 0) and the like are these read from the
chain's other end."""


@pytest.mark.parametrize("first, last", PAIRS)
def test_kept_start_of_a_bus_between_two_booms(first, last):
    """`3:x-x` ... `3:y-z`: distinct finite solutions of the family's member p0 (each a member of a torus of both
    booms' turns); the route of a bus between two such booms, either way round, is the homotopy engine on the slice."""
    s = start_of(3, (first, None, last))
    x = s.x0
    assert len(x) > 0 and np.all(np.isfinite(x)) and np.max(np.abs(x)) < FINITE
    tree = cKDTree(np.concatenate([x.real, x.imag], axis=1))
    assert not tree.query_pairs(1e-6)
    for a, b in ((first, last), (last, first)):
        model = two_booms(a, b)
        assert free_axes(model) == (a, None, b) and engine_for(model) == "homotopy"
        assert 10 < chain_cost(model).seconds < float("inf")


@pytest.mark.slow
@pytest.mark.parametrize("first, last", [(0, 0), (1, 0)])
def test_a_bus_between_two_booms_answers_its_families(first, last):
    """Every real solution of the slice a family of both booms' turns (dimension 2), all N certified (the start of
    (0, 1) read from the other end for (1, 0)): every member a critical point of V derived separately, and still
    critical when either boom is turned about its axis."""
    model = two_booms(first, last)
    r = solve_chain(model)
    c = r.completeness
    kept = start_of(
        3,
        (first, None, last)
        if (first, None, last) in [(a, None, b) for a, b in PAIRS]
        else (last, None, first),
    )
    assert r.method == "homotopy" and c is not None and c.bound == c.certified == len(kept.x0), r.notes
    assert r.equilibria == () and r.isolated_complete and not r.complete and r.family_members
    assert all(f.dimension == 2 for f in r.families[: len(r.family_members)])
    members = [e.matrices for e in r.family_members]
    assert all(R[0][1][SLICE_COLUMN[first]] == 0 and R[2][1][SLICE_COLUMN[last]] == 0 for R in members)
    assert_critical(model, members)
    assert_critical_turned(model, members, 0, first, seed=2)
    assert_critical_turned(model, members, 2, last, seed=3)

"""A bus between two booms where one or both booms are described in frames that are not their own (products of
inertia, the axis tilted in its frame): each tilted boom is turned onto a frame axis in the paths of the kept start
of the bus between two booms on frame axes (mechanics.chain.family.Turn, mechanics.chain.starts.kept_turn), the
chain read from its other end where that start is kept only so. Until session 28 such chains were routed to the
whole ideal over Q (out of reach: 413). Checked against the same satellite described in the booms' own frames (a
second route and slice), a potential derived separately, and the turns that make each member a family."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree
from test_free_three import PAIRS, two_booms
from test_general import assert_critical
from test_tilted import axis_turn, cayley, in_frame

from mechanics.chain.cost import HOMOTOPY_FREE_PAIR_SECONDS, chain_cost
from mechanics.chain.engines import engine_for
from mechanics.chain.families import chain_family_verdict, tilted_basis
from mechanics.chain.family import Layout
from mechanics.chain.model import ChainModel, free_axes, q_matrix, tilted_axes
from mechanics.chain.solve import solve_chain
from mechanics.chain.starts import has_start, kept_turn

FEW = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])

cayley_vectors = st.tuples(*[st.fractions(-2, 2, max_denominator=5)] * 3).filter(
    lambda a: sum(1 for c in a if c) >= 2
)


def turned_booms(first: int, last: int, tilt: dict[int, sp.Matrix]) -> ChainModel:
    """`two_booms(first, last)` with body j (0 or 2) described in a frame turned by tilt[j]."""
    bodies = two_booms(first, last).bodies
    return ChainModel(tuple(in_frame(b, tilt[j]) if j in tilt else b for j, b in enumerate(bodies)))


@FEW
@given(
    st.sampled_from(PAIRS),
    st.booleans(),
    st.sampled_from([(0,), (2,), (0, 2)]),
    cayley_vectors,
    cayley_vectors,
)
def test_tilted_booms_are_routed_to_a_kept_start(pair, flip, which, a, b):
    """Either boom, or both, in a turned frame (the pair either way round): the homotopy engine on the gauge slice,
    a pattern kept from one end, the pair's cost; and the turned chain's point of that family reproduces the chain's
    Q turned (T Q T^T) to rounding, each tilted boom's axis onto its frame axis."""
    first, last = pair[::-1] if flip else pair
    tilt = {j: cayley(v) for j, v in zip(which, (a, b))}
    model = turned_booms(first, last, tilt)
    assume(all(tilted_axes(model)[j] is not None for j in which))  # a turn may map the axis onto a frame axis
    assert all(free_axes(model)[j] is None for j in which)
    assert engine_for(model) == "homotopy"
    assert chain_cost(model).seconds == HOMOTOPY_FREE_PAIR_SECONDS[3]
    turn = kept_turn(model)
    assert turn is not None
    assert has_start(3, turn.free) or has_start(3, turn.free[::-1])
    assert {j for j, _, _ in turn.tilted} == set(which)
    for j, u, k in turn.tilted:
        O = turn.rotations[j]
        assert np.allclose(O @ O.T, np.eye(3)) and np.isclose(np.linalg.det(O), 1)
        assert np.allclose(O @ (np.array(u, float) / np.linalg.norm(np.array(u, float))), np.eye(3)[k])
    Tq = np.eye(9)
    for j, O in turn.rotations.items():
        Tq[3 * j : 3 * j + 3, 3 * j : 3 * j + 3] = O
    Q = np.array([[float(v) for v in row] for row in q_matrix(model)])
    p1 = turn.parameters(model)
    assert np.allclose(Layout(3, turn.free).q(p1), Tq @ Q @ Tq.T, rtol=1e-10, atol=1e-10 * np.abs(Q).max())


@FEW
@given(cayley_vectors, st.integers(0, 2))
def test_the_turned_coordinates_are_a_basis(a, k):
    """The rotation coordinates about a tilted boom's axis and its slice normals (`tilted_basis`) are a basis whatever
    the size of the integer vectors (a rotation with denominators in the tens makes |w2| about 1e7), each column of
    length within a factor sqrt(2) of 1: the families' pencils are judged in them."""
    boom = two_booms(k, k).bodies[0]
    model = ChainModel((in_frame(boom, cayley(a)), *two_booms(k, k).bodies[1:]))
    assume(tilted_axes(model)[0] is not None)
    B = np.array(tilted_basis(model), dtype=float)[:3, :3]
    lengths = np.linalg.norm(B, axis=0)
    assert np.all(lengths > 0.7) and np.all(lengths < 1.42)
    assert abs(np.linalg.det(B / lengths)) > 1 - 1e-9  # orthogonal columns


def family_key(matrices, axes: dict[int, np.ndarray]) -> np.ndarray:
    """What the booms' turns leave unchanged: the bus's matrix and each boom's axis in the orbital frame, flat."""
    R = [np.asarray(M) for M in matrices]
    return np.concatenate([(R[j] @ axes[j] if j in axes else R[j]).ravel() for j in range(3)])


@pytest.mark.slow
@pytest.mark.parametrize("first, last, which", [(0, 2, (0,)), (1, 0, (2,)), (0, 0, (0, 2))])
def test_a_bus_between_two_booms_in_turned_frames_is_the_same_satellite(first, last, which):
    """The booms in their own frames (both free about frame axes) and with `which` of them in turned frames: all N of
    the kept start certified either way, and each member of the turned answer lies on exactly four families' members
    of the other (each family meets either slice four times, turns by pi of the booms apart): the same bus matrix and
    the same booms' axes in the orbital frame. (1, 0) with the last boom tilted is reached from the start of (0, 1),
    the chain read from its other end. Every member critical for V derived separately, and still critical when a
    tilted boom is turned about its own axis by any angle."""
    tilt = {0: cayley((F(1, 3), F(-1, 2), F(1, 5))), 2: cayley((F(1, 4), F(2, 3), F(-1, 2)))}
    tilt = {j: tilt[j] for j in which}
    own, turned = solve_chain(two_booms(first, last)), solve_chain(turned_booms(first, last, tilt))
    c = turned.completeness
    assert c is not None and own.completeness is not None
    assert c.certified == c.bound == own.completeness.bound and not c.proven, turned.notes
    assert turned.equilibria == () and turned.isolated_complete and not turned.complete
    assert len(turned.family_members) == len(own.family_members) > 0
    frame = {0: np.eye(3)[first], 2: np.eye(3)[last]}
    in_turned = {j: np.array(tilt[j].evalf(), float) @ e if j in tilt else e for j, e in frame.items()}
    keys = cKDTree([family_key(f.matrices, frame) for f in own.family_members])
    mine = [family_key(e.matrices, in_turned) for e in turned.family_members]
    hits = keys.query_ball_point(mine, 1e-7, p=np.inf)
    assert all(len(h) == 4 for h in hits)
    for e, h in list(zip(turned.family_members, hits))[:: len(hits) // 24]:  # one family, two descriptions
        assert (
            chain_family_verdict(turned.model, e).verdict
            == chain_family_verdict(own.model, own.family_members[h[0]]).verdict
        )
    members = [e.matrices for e in turned.family_members]
    assert_critical(turned.model, members)
    rng = np.random.default_rng(5)
    for R in members[:20]:
        moved = list(R)
        for j in which:
            moved[j] = axis_turn(np.asarray(R[j]), in_turned[j], float(rng.uniform(0, 2 * np.pi)))
        assert_critical(turned.model, [tuple(moved)])

"""Three spatial bodies of which two neighbours turn freely about their axes: the classic gravity-gradient satellite,
a bus with a boom (hinged on its axis at both ends) carrying a tip mass (a sphere hinged off its centre, free about
the line through its hinge, or a second boom). Kept starts `3:ab-` for every pair of frame axes a, b (session 28:
4 736 solutions each, the count of the bus between two booms); the other end's pattern (-ab) is read from the
chain's other end (mechanics.chain.family.Reversal). Until session 28 these chains went to the whole ideal over Q
(out of reach: 413). Checked against the same satellite described in turned frames (tilted axes: another slice,
another route), a potential derived separately, and the turns that make each member a family."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree
from test_free_general import assert_critical_turned
from test_free_three import BUS
from test_general import assert_critical
from test_tilted import axis_turn, cayley, in_frame
from test_tilted_pairs import family_key

from mechanics.chain.cost import HOMOTOPY_FREE_PAIR_SECONDS, chain_cost
from mechanics.chain.engines import engine_for
from mechanics.chain.family import Layout, member_at
from mechanics.chain.model import ChainBody, ChainModel, free_axes, principal, tilted_axes
from mechanics.chain.solve import solve_chain
from mechanics.chain.starts import FINITE, has_start, start_of

N = 4736
"""Each `3:ab-`: a total-degree run (65 536 paths) and monodromy loops at a random complex member until two found
nothing (`python -m mechanics.chain.starts 3:xx-` ...; x, x: 4 630, 4 728, 4 733, 4 736, 4 736, 4 736)."""

AXES = [(a, b) for a in range(3) for b in range(3)]


def on_axis(k: int, c: F) -> tuple[F, F, F]:
    return tuple(c if i == k else F(0) for i in range(3))  # type: ignore[return-value]


def boom_and_tip(a: int = 0, b: int = 0, reverse: bool = False) -> ChainModel:
    """A bus with products of inertia and an off-axis hinge, a boom symmetric about its axis a hinged on it at both
    ends, and a tip sphere hinged off its centre on its axis b; read from the tip with `reverse`."""
    boom = principal(*(F(1, 2) if i == a else F(40) for i in range(3)))
    bodies = (
        ChainBody(F(500), BUS, None, (F(1, 2), F(3, 10), F(-1, 5))),
        ChainBody(F(10), boom, on_axis(a, F(-3)), on_axis(a, F(3))),
        ChainBody(F(20), principal(F(2), F(2), F(2)), on_axis(b, F(-1, 2)), None),
    )
    if reverse:
        bodies = tuple(ChainBody(x.mass, x.inertia, x.next, x.prev) for x in reversed(bodies))
    return ChainModel(bodies)


@pytest.mark.parametrize("a, b", AXES)
def test_kept_start_of_two_neighbours_free(a, b):
    """`3:ab-`: N distinct finite solutions of the family's member p0 on the slice; the boom and its tip either way
    round routed to the homotopy engine from it, at the pair's cost."""
    s = start_of(3, (a, b, None))
    x = s.x0
    assert len(x) == N and np.max(np.abs(x)) < FINITE
    assert (
        np.max(np.abs(member_at(Layout(3, (a, b, None)), s.p0).value(x))) < 1e-8 * (1 + np.abs(x).max()) ** 2
    )
    tree = cKDTree(np.hstack([x.real, x.imag]))
    assert tree.query(np.hstack([x.real, x.imag]), k=2, p=np.inf)[0][:, 1].min() > 1e-6
    for reverse in (False, True):
        model = boom_and_tip(a, b, reverse)
        pattern = (None, a, b) if not reverse else (b, a, None)
        assert free_axes(model) == pattern and engine_for(model) == "homotopy"
        assert has_start(3, pattern) or has_start(3, pattern[::-1])
        assert chain_cost(model).seconds == HOMOTOPY_FREE_PAIR_SECONDS[3]


FEW = settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FEW
@given(st.sampled_from(AXES), st.booleans(), st.tuples(*[st.fractions(-2, 2, max_denominator=4)] * 3))
def test_neighbours_in_turned_frames_are_routed(ab, reverse, r):
    """The boom, or its tip, described in a turned frame (tilted axes): still the homotopy engine from a kept start."""
    model = boom_and_tip(*ab, reverse)
    j = 1 if r[0] > 0 else (0 if reverse else 2)
    bodies = list(model.bodies)
    bodies[j] = in_frame(bodies[j], cayley(r))
    turned = ChainModel(tuple(bodies))
    assert (free_axes(turned)[j] is not None) or (tilted_axes(turned)[j] is not None)
    assert engine_for(turned) == "homotopy" and chain_cost(turned).seconds == HOMOTOPY_FREE_PAIR_SECONDS[3]


@pytest.mark.slow
def test_a_boom_with_a_tip_mass_is_the_same_satellite_in_turned_frames():
    """The boom and its tip sphere on frame axes (x, y: the start `3:xy-` read from the other end), and the same
    satellite with the boom and the sphere described in turned frames (both tilted: turned onto frame axes in the
    paths): all N certified either way, and each member of the turned answer on exactly four families' members of the
    other (the same bus matrix, the same axes in the orbital frame). Every member critical for V derived separately,
    and still critical when the boom or the tip turns about its axis."""
    own_model = boom_and_tip(0, 1)
    R1, R2 = cayley((F(1, 3), F(-1, 2), F(1, 5))), cayley((F(1, 4), F(2, 3), F(-1, 2)))
    b = own_model.bodies
    model = ChainModel((b[0], in_frame(b[1], R1), in_frame(b[2], R2)))
    assert free_axes(model)[1:] == (None, None) and None not in tilted_axes(model)[1:]
    own, turned = solve_chain(own_model), solve_chain(model)
    for r in (own, turned):
        c = r.completeness
        assert c is not None and c.certified == c.bound == N and not c.proven, r.notes
        assert r.equilibria == () and r.isolated_complete and r.family_members
        assert all(f.dimension == 2 for f in r.families[: len(r.family_members)])
    assert len(turned.family_members) == len(own.family_members)
    frame = {1: np.eye(3)[0], 2: np.eye(3)[1]}
    in_turned = {1: np.array(R1.evalf(), float) @ frame[1], 2: np.array(R2.evalf(), float) @ frame[2]}
    keys = cKDTree([family_key(f.matrices, frame) for f in own.family_members])
    hits = keys.query_ball_point(
        [family_key(e.matrices, in_turned) for e in turned.family_members], 1e-7, p=np.inf
    )
    assert all(len(h) == 4 for h in hits)
    members = [e.matrices for e in own.family_members]
    assert_critical(own_model, members)
    assert_critical_turned(own_model, members, 1, 0, seed=1)
    assert_critical_turned(own_model, members, 2, 1, seed=2)
    rng = np.random.default_rng(3)
    for R in [e.matrices for e in turned.family_members[:20]]:
        moved = list(R)
        moved[2] = axis_turn(np.asarray(R[2]), in_turned[2], float(rng.uniform(0, 2 * np.pi)))
        assert_critical(model, [tuple(moved)])

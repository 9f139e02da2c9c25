"""Each family of a gauge-slice answer judged once (mechanics.chain.slice_orbits): the members related by a free
body's turn by pi about its axis (the same family) or by the chain's turn by pi about an orbital axis (a family of
the same verdict) share one judgement. Checked against judging every member alone, which is what the answers did
until session 28."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from test_free_adjacent import boom_and_tip
from test_free_general import free_chains
from test_tilted import cayley, in_frame

from mechanics.chain.families import chain_family_judgements
from mechanics.chain.model import ChainModel
from mechanics.chain.slice_orbits import free_half_turns, half_turn
from mechanics.chain.solve import solve_chain

FEW = settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def assert_orbits_keep_verdicts(model: ChainModel, size: int) -> None:
    """Every orbit of `size` members (2^k members of a family times the four orbital turns), and the verdicts of the
    answer's judgements those of every member judged alone."""
    r = solve_chain(model)
    c = r.completeness
    assert c is not None and r.family_members
    if c.certified < c.bound:  # the turns' joins need every solution of the slice listed: none made
        assert r.member_orbits == ()
        return
    assert len(r.member_orbits) == len(r.family_members)
    orbits = [o for o in r.member_orbits if o >= 0]  # -1: a member of a family in the slice, judged alone
    sizes = Counter(Counter(orbits).values())
    assert set(sizes) == {size}, sizes
    shared = chain_family_judgements(r)
    alone = chain_family_judgements(replace(r, member_orbits=()))
    assert [j.verdict.verdict for j in shared] == [j.verdict.verdict for j in alone]


def test_a_half_turn_is_a_turn_by_pi_about_its_axis():
    for u in [(F(1), F(0), F(0)), (F(3), F(-4), F(12)), (F(1, 2), F(1, 3), F(-2))]:
        P = half_turn(u)
        v = np.array(u, float)
        assert np.allclose(P @ P, np.eye(3)) and np.isclose(np.linalg.det(P), 1) and np.allclose(P @ v, v)


@FEW
@given(free_chains())
def test_two_bodies_one_free_each_family_judged_once(model):
    """A body symmetric about a frame axis on a body in general position: 2 members per family, 4 orbital turns."""
    assert len(free_half_turns(model)) == 1
    assert_orbits_keep_verdicts(model, 8)


@pytest.mark.slow
def test_a_boom_with_a_tilted_tip_each_family_judged_once():
    """A boom and its tip sphere, the tip described in a turned frame (a tilted axis): 4 members per family, 4
    orbital turns, 16 in every orbit; the same verdicts as every member judged alone (6.6 s then, 0.4 s now)."""
    b = boom_and_tip(0, 1).bodies
    assert_orbits_keep_verdicts(
        ChainModel((b[0], b[1], in_frame(b[2], cayley((F(1, 4), F(2, 3), F(-1, 2)))))), 16
    )

"""Bodies that turn freely about an axis other than one of their frame's (mechanics.chain.model.free_turn_dimensions):
a sphere hinged off its centre turns about the line through its hinge, whatever its frame. Until session 17 such a
spatial chain went to the homotopy engine, whose paths all end on families: no certified start for the monodromy
loops, and a 500; from session 17 it was refused (413); since session 20 it is solved on its gauge slice
(mechanics.chain.model.tilted_axis; tests/models/chain/test_tilted.py). Hinged at its centre it turns about every
axis, and is still refused."""

from __future__ import annotations

from fractions import Fraction as F

from hypothesis import given, settings
from hypothesis import strategies as st

from mechanics.chain.engines import engine_for
from mechanics.chain.model import (
    ChainBody,
    ChainModel,
    free_axes,
    free_turn_dimensions,
    principal,
    tilted_axes,
    turns_off_its_axes,
)

SPHERE = principal(F(41), F(41), F(41))
BOX = principal(F(30), F(40), F(50))

coordinate = st.fractions(-9, 9, max_denominator=5)


def pair(point: tuple[F, F, F], inertia=SPHERE) -> ChainModel:
    """A 30/40/50 box hinged on its x axis and a body of `inertia` hinged at `point` of its frame, in space."""
    return ChainModel(
        (ChainBody(F(10), BOX, None, (F(1), F(0), F(0))), ChainBody(F(1), inertia, point, None)), False
    )


@settings(max_examples=25, deadline=None)
@given(st.tuples(coordinate, coordinate, coordinate).filter(lambda p: any(p)))
def test_a_sphere_hinged_off_its_centre_turns_about_one_axis_the_line_through_its_hinge(point):
    """About a frame axis (free_axes: seed 001's geometry, the exact engine) or about its tilted axis (tilted_axes:
    the homotopy engine on its gauge slice); never refused as a turn not described (issue 27, session 20)."""
    model = pair(point)
    assert free_turn_dimensions(model)[1] == 1
    on_a_frame_axis = sum(1 for c in point if c != 0) == 1
    assert (free_axes(model)[1] is not None) == on_a_frame_axis
    assert (tilted_axes(model)[1] is not None) == (not on_a_frame_axis)
    assert turns_off_its_axes(model) == ()
    assert engine_for(model) == ("strata" if on_a_frame_axis else "homotopy")


def test_a_sphere_hinged_at_its_centre_turns_about_every_axis():
    model = pair((F(0), F(0), F(0)))
    assert free_turn_dimensions(model)[1] == 3 and turns_off_its_axes(model) == (1,)


@settings(max_examples=15, deadline=None)
@given(st.tuples(coordinate, coordinate, coordinate).filter(lambda p: any(p)))
def test_a_body_of_distinct_moments_turns_about_no_axis(point):
    model = pair(point, principal(F(30), F(45), F(50)))
    assert free_turn_dimensions(model) == (0, 0) and not turns_off_its_axes(model)

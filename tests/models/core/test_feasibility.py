"""Interpenetration of boxes and cylinders (mechanics.core.geometry.feasibility), against constructions and sampled points.

The independent checks: the deepest common point found by a linear programme (boxes: exact), and points sampled
in a box around both bodies, whose depth in each body is computed directly from the body's own description.
"""

from __future__ import annotations

import doctest
import math

import hypothesis.strategies as st
import numpy as np
import pytest
from hypothesis import given, settings
from rotations import quaternion_rotation

import mechanics.core.geometry.feasibility as module
from mechanics.core.geometry.feasibility import (
    Box,
    Cylinder,
    Placed,
    chain_placed,
    deepest_common_depth,
    equivalent_box,
    feasible,
    hinged_pair,
    hinged_pairs_feasible,
    interpenetrate,
    tolerance,
)

I3 = np.eye(3)


def turn_y(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def depth(p: Placed, x: np.ndarray) -> np.ndarray:
    """Depth of each point (rows of x) inside the body, from its own description; negative outside."""
    local = (x - p.centre) @ np.asarray(p.R, float)  # body components
    s = p.shape
    if isinstance(s, Box):
        return np.min(np.asarray(s.half) - np.abs(local), axis=1)
    k = s.axis
    radial = np.hypot(local[:, (k + 1) % 3], local[:, (k + 2) % 3])
    return np.minimum(s.radius - radial, s.half_length - np.abs(local[:, k]))


def sampled_deepest(a: Placed, b: Placed, n: int = 20000, seed: int = 0) -> float:
    rng = np.random.default_rng(seed)
    reach = max(a.shape.largest(), b.shape.largest()) * math.sqrt(3)
    lo = np.minimum(a.centre, b.centre) - reach
    hi = np.maximum(a.centre, b.centre) + reach
    x = rng.uniform(lo, hi, size=(n, 3))
    return float(np.max(np.minimum(depth(a, x), depth(b, x))))


def test_docstring_examples():
    assert doctest.testmod(module).failed == 0


def test_equivalent_box_has_the_moments():
    box = equivalent_box(7.0, 3.0, 4.0, 5.0)
    a, b, c = (2 * h for h in box.half)
    m = 7.0
    assert np.allclose(
        [m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12], [3, 4, 5]
    )
    assert equivalent_box(1.0, 0.0, 1.0, 1.0) is None  # a thin rod: no box of nonzero thickness


def test_side_by_side_boxes_touching_at_the_hinge_are_feasible():
    shapes = (Box((1.0, 0.5, 0.5)), Box((2.0, 0.3, 0.3)))
    a, b = hinged_pair(shapes, I3, I3, ((1.0, 0, 0), (-2.0, 0, 0)))
    assert np.allclose(b.centre, [3, 0, 0])
    assert not interpenetrate(a, b) and feasible([a, b])
    # a hinge a little beyond the faces: a gap; a little inside: they overlap
    assert feasible(list(hinged_pair(shapes, I3, I3, ((1.01, 0, 0), (-2.0, 0, 0)))))
    assert not feasible(list(hinged_pair(shapes, I3, I3, ((0.9, 0, 0), (-2.0, 0, 0)))))


@pytest.mark.parametrize("angle", [math.pi, 0.75 * math.pi, -0.75 * math.pi, 0.5 * math.pi + 0.2])
def test_folded_through_each_other_is_not_feasible(angle):
    shapes = (Box((1.0, 0.5, 0.5)), Box((2.0, 0.3, 0.3)))
    a, b = hinged_pair(shapes, I3, turn_y(angle), ((1.0, 0, 0), (-2.0, 0, 0)))
    assert interpenetrate(a, b)
    assert sampled_deepest(a, b) > 0.01  # a witness point deep inside both


def test_folded_at_a_right_angle_about_a_face_centre_hinge_cuts_in_by_half_the_thickness():
    shapes = (Box((1.0, 0.5, 0.5)), Box((2.0, 0.5, 0.5)))
    # hinge at the centre of body 1's end face; body 2 turned up by pi/2 about Y: its lower half width sits in body 1
    a, b = hinged_pair(shapes, I3, turn_y(-math.pi / 2), ((1.0, 0, 0), (-2.0, 0, 0)))
    assert abs(deepest_common_depth(a, b) - 0.25) < 1e-9
    assert interpenetrate(a, b)


def test_standing_on_the_top_face_from_an_edge_hinge_only_touches():
    shapes = (Box((1.0, 0.5, 0.5)), Box((2.0, 0.5, 0.5)))
    # hinge on body 1's top end edge and on body 2's bottom end edge: body 2 stands on body 1, face on face
    a, b = hinged_pair(shapes, I3, turn_y(-math.pi / 2), ((1.0, 0, 0.5), (-2.0, 0, -0.5)))
    assert np.allclose(b.centre, [0.5, 0, 2.5])
    assert abs(deepest_common_depth(a, b)) < 1e-9
    assert not interpenetrate(a, b)


quaternions = st.tuples(*[st.integers(-9, 9)] * 4).filter(lambda q: any(q))
halves = st.tuples(*[st.floats(0.1, 2.0)] * 3)
offsets = st.tuples(*[st.floats(-3.0, 3.0)] * 3)


@settings(max_examples=150, deadline=None)
@given(quaternions, quaternions, halves, halves, offsets)
def test_boxes_agree_with_the_linear_programme_and_sampled_points(qa, qb, ha, hb, d):
    a = Placed(Box(ha), np.array(quaternion_rotation(*qa), float), np.zeros(3))
    b = Placed(Box(hb), np.array(quaternion_rotation(*qb), float), np.asarray(d, float))
    t = tolerance(a.shape, b.shape)
    deepest = deepest_common_depth(a, b)
    verdict = interpenetrate(a, b)
    if abs(deepest - t) > 1e-7:
        assert verdict == (deepest > t)
    if sampled_deepest(a, b, n=4000) > t + 1e-9:
        assert verdict
    assert interpenetrate(b, a) == verdict


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(quaternions, quaternions), min_size=1, max_size=12),
    halves,
    halves,
    offsets,
    offsets,
)
def test_a_batch_of_hinged_boxes_is_each_pair_on_its_own(pairs, ha, hb, p1, p2):
    """hinged_pairs_feasible's one batch of separating-axis tests against feasible() pair by pair: integer
    quaternions give axis-aligned turns too (parallel edges, faces that touch at the hinge)."""
    shapes = (Box(ha), Box(hb))
    R1s = [quaternion_rotation(*q1) for q1, _ in pairs]
    R2s = [quaternion_rotation(*q2) for _, q2 in pairs]
    one_by_one = [feasible(hinged_pair(shapes, R1, R2, (p1, p2))) for R1, R2 in zip(R1s, R2s)]
    assert hinged_pairs_feasible(shapes, R1s, R2s, (p1, p2)) == one_by_one


@settings(max_examples=40, deadline=None)
@given(quaternions, quaternions, st.floats(0.2, 1.5), st.floats(0.2, 2.0), st.integers(0, 2), halves, offsets)
def test_cylinders_agree_with_sampled_points(qa, qb, radius, half_length, axis, hb, d):
    a = Placed(Cylinder(radius, half_length, axis), np.array(quaternion_rotation(*qa), float), np.zeros(3))
    b = Placed(Box(hb), np.array(quaternion_rotation(*qb), float), np.asarray(d, float))
    verdict = interpenetrate(a, b)
    t = tolerance(a.shape, b.shape)
    if sampled_deepest(a, b, n=4000) > t + 1e-9:
        assert verdict
    if not verdict:
        # then even the circumscribed prisms' deepest common point is at most touching (up to the stated gap)
        assert deepest_common_depth(a, b, 1024, inscribed=False) <= t + 1e-5 * radius + 1e-9
    else:
        assert deepest_common_depth(a, b, 1024, inscribed=True) > t


def test_cylinder_on_a_box_face_touches_along_a_line():
    box = Placed(Box((2.0, 2.0, 1.0)), I3, np.zeros(3))
    lying = Placed(Cylinder(0.5, 1.5, 0), I3, np.array([0.0, 0.0, 1.5]))  # axis x, resting on the top face
    assert not interpenetrate(box, lying)
    sunk = Placed(Cylinder(0.5, 1.5, 0), I3, np.array([0.0, 0.0, 1.4]))
    assert interpenetrate(box, sunk)
    apart = Placed(Cylinder(0.5, 1.5, 2), I3, np.array([5.0, 0.0, 0.0]))
    assert not interpenetrate(box, apart)


@settings(max_examples=60, deadline=None)
@given(st.lists(quaternions, min_size=3, max_size=3), st.lists(offsets, min_size=4, max_size=4))
def test_chain_bodies_meet_at_their_hinges(qs, points):
    Rs = [np.array(quaternion_rotation(*q), float) for q in qs]
    nxt = [points[0], points[1], None]
    prev = [None, points[2], points[3]]
    shapes = [Box((1.0, 1.0, 1.0))] * 3
    placed = chain_placed(shapes, [I3] * 3, Rs, prev, nxt)
    for i in range(2):
        here = placed[i].centre + Rs[i] @ np.asarray(nxt[i])
        there = placed[i + 1].centre + Rs[i + 1] @ np.asarray(prev[i + 1])
        assert np.allclose(here, there)
    a, b = hinged_pair((shapes[0], shapes[1]), Rs[0], Rs[1], (nxt[0], prev[1]))
    assert np.allclose(b.centre - a.centre, placed[1].centre - placed[0].centre)

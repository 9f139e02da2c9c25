"""Quaternions of direction-cosine matrices: R(q) gives the matrix back, for random rotations and the 24 axis-aligned
ones (where Shepperd's branch changes), checked against scipy's independent conversion."""

from __future__ import annotations

import doctest
from itertools import permutations, product

import hypothesis.strategies as st
import numpy as np
from hypothesis import given, settings

import mechanics.core.geometry.quaternion as module
from mechanics.core.geometry.quaternion import quaternion, rotation_of


def _axis_aligned():
    for perm in permutations(range(3)):
        for signs in product((1, -1), repeat=3):
            A = np.zeros((3, 3))
            for r, c in enumerate(perm):
                A[r, c] = signs[r]
            if np.linalg.det(A) > 0:
                yield A


def test_docstring_examples():
    assert doctest.testmod(module).failed == 0


def test_the_24_axis_aligned_rotations():
    mats = list(_axis_aligned())
    assert len(mats) == 24
    for A in mats:
        q = quaternion(A)
        assert abs(np.linalg.norm(q) - 1) < 1e-15
        assert np.allclose(rotation_of(q), A, atol=1e-15)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 1e-3))
def test_random_rotations_round_trip_and_agree_with_scipy(v):
    from scipy.spatial.transform import Rotation

    q0 = np.asarray(v) / np.linalg.norm(v)
    A = np.array(rotation_of(q0))
    q = np.array(quaternion(A))
    assert np.allclose(rotation_of(q), A, atol=1e-13)
    assert np.allclose(q, q0, atol=1e-12) or np.allclose(q, -q0, atol=1e-12)
    x, y, z, w = Rotation.from_matrix(A).as_quat()  # scipy: scalar last, the rotation whose matrix is A
    assert np.allclose(np.abs(q), np.abs([w, x, y, z]), atol=1e-12)
    assert q[0] > 0 or (q[0] == 0 and q[np.nonzero(q)[0][0]] > 0)

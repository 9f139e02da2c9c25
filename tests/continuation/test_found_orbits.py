"""homotopy.paths.Found keeps orbits whole: a path that reaches an orbit found before adds nothing, and a box that meets
one found before, proven one solution or not, takes its own orbit out, never part of one and never the one found
before (a spatial chain of three with a free body left one orbit under three numbers; a monodromy loop at a bus with a
near-symmetric boom took 16 certified solutions back, when a meeting not proven dropped both orbits)."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
import sympy as sp

import homotopy.paths as paths
from groebner.system import System
from homotopy.certification import ExactQuadratic, certify_points
from homotopy.paths import Found, certified_orbits, group_elements

X, Y = sp.symbols("x y")
SYSTEM = System.from_sympy([X**2 - 1, Y**2 - 4], [X, Y])
GROUP = group_elements([(-1, 1), (1, -1)], 2)


def _orbit(found: Found, x: list[complex], row: int):
    return certified_orbits(ExactQuadratic.of(SYSTEM), np.array([x], complex), np.array([row]), GROUP, found)


def test_an_orbit_reached_again_adds_nothing():
    """The second path ends at another image of the first one's orbit: nothing is added, both paths are suspects."""
    q = ExactQuadratic.of(SYSTEM)
    found = Found()
    assert found.add(q, *_orbit(found, [1, 2], 0)) == set()
    suspects = found.add(q, *_orbit(found, [-1, 2], 1))
    assert len(found.points) == 4 and set(Counter(p.orbit for p in found.points).values()) == {4}
    assert suspects == {0, 1}


@pytest.mark.parametrize("first_proven", [True, False])
def test_meetings_not_proven_never_leave_part_of_an_orbit(monkeypatch, first_proven):
    """Two copies of one orbit, only some of their meetings proven to hold one solution (doubles fail on large
    ill-conditioned boxes): the later copy is dropped whole at its first meeting, proven or not, and the orbit found
    before stays whole (its boxes are certified and disjoint from every other); both paths are suspects, and a
    meeting not proven is counted as a clash."""
    q = ExactQuadratic.of(SYSTEM)
    found = Found()
    found.add(q, *_orbit(found, [1, 2], 0))
    calls = iter([first_proven, False, True, False])
    monkeypatch.setattr(paths, "_same_solution", lambda q, a, b: next(calls, False))
    suspects = found.add(q, *_orbit(found, [1, -2], 1))
    assert suspects == {0, 1} and Counter(p.orbit for p in found.points) == {0: 4}
    assert found.clashes == (0 if first_proven else 1)


def test_a_box_met_without_proof_keeps_the_orbit_found_before(monkeypatch):
    """A later orbit whose box meets a certified one without a proof that they hold one solution is dropped; the
    certified orbit is never taken back (a monodromy loop's ill-conditioned new ends at a near-symmetric boom did
    that to 16 certified solutions when both were dropped)."""
    q = ExactQuadratic.of(SYSTEM)
    found = Found()
    found.add(q, *_orbit(found, [1, 2], 0))
    before = list(found.points)
    monkeypatch.setattr(paths, "_same_solution", lambda q, a, b: False)
    new, owners = _orbit(found, [-1, 2], 5)
    suspects = found.add(q, new, owners)
    assert found.points == before and suspects == {0, 5} and found.clashes == 1


@pytest.mark.parametrize("x", [[1, 2], [-1, -2]])
def test_certified_orbits_are_exact_images(x):
    """Each certified box brings its orbit's images, all certified boxes of the system (the group is exact)."""
    found = Found()
    new, owners = _orbit(found, x, 7)
    assert len(new) == 4 and owners == [7] * 4
    again = certify_points(ExactQuadratic.of(SYSTEM), np.array([p.midpoint for p in new], complex))
    assert all(p is not None for p in again)

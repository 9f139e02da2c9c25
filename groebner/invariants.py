"""What every answer must satisfy before it leaves the engine; a violation is a bug, never an answer.

- certified boxes are finite and pairwise disjoint (so no solution is listed twice);
- the listed solutions, counted with multiplicity, never exceed deg I (when it is known);
- every orbit of the sign group has the size its stabilizer gives: |G| / |{g : g negates only zeros}|;
- proven zeros have midpoint 0 (and radius 0 in an exact answer); real points have real midpoints;
- with `tight`, every radius is at most TIGHT relative to its coordinate.
"""

from __future__ import annotations

import logging
from collections import Counter

import numpy as np

from groebner.certify import pairwise_disjoint

TIGHT = 1e-13
"""Largest radius relative to 1 + |coordinate| of an exact answer."""

log = logging.getLogger("orbeq.groebner")


class InvariantViolated(AssertionError):
    """An answer contradicts itself: the engine has a bug at these inputs."""


def _fail(message: str):
    log.error("engine invariant violated: %s", message)
    raise InvariantViolated(message)


def check(result, group, tight: bool = True) -> None:
    """Raise InvariantViolated unless the Solutions `result` satisfies every invariant above (orbits: unless group is None)."""
    points = list(result.points)
    if not points:
        return
    mids = np.array([p.midpoint for p in points], dtype=complex)
    rads = np.array([p.radius for p in points], dtype=float)
    if not (np.all(np.isfinite(mids)) and np.all(np.isfinite(rads))):
        _fail("a certified box is not finite (a ball lost its precision)")
    if not pairwise_disjoint(points, mids, rads):
        _fail("two certified boxes meet: a solution would be listed twice")
    known = sum(p.multiplicity or 1 for p in points)
    if result.degree is not None and known > result.degree:
        _fail(f"{known} solutions counted with multiplicity exceed deg I = {result.degree}")
    proven_zero = np.zeros(mids.shape, dtype=bool)
    rows = [k for k, p in enumerate(points) for _ in p.zeros]
    proven_zero[rows, [i for p in points for i in p.zeros]] = True
    if np.any(proven_zero & ((mids != 0) | ((rads != 0) if tight else False))):
        _fail("a coordinate proven zero is not exactly zero")
    real = np.array([p.real for p in points])
    if np.any(real[:, None] & (mids.imag != 0)):
        _fail("a real solution has a non-real midpoint")
    if tight:
        worst = float(np.max(rads / (1 + np.abs(mids))))
        if worst > TIGHT:
            _fail(f"a radius of {worst:.1e} (relative) exceeds {TIGHT:.0e}")
    if group is None:
        return
    sizes = Counter(p.orbit for p in points if p.orbit >= 0)
    negated = [frozenset(np.nonzero(np.asarray(s) < 0)[0].tolist()) for s in group.elements]
    stabilizers: dict[frozenset[int], int] = {}
    seen = set()
    for p in points:
        if p.orbit < 0 or p.orbit in seen:
            continue
        seen.add(p.orbit)
        zero = frozenset(p.zeros)
        if zero not in stabilizers:
            stabilizers[zero] = stabilizer_order(negated, zero)
        expected = group.order // stabilizers[zero]
        if sizes[p.orbit] != expected:
            _fail(f"an orbit has {sizes[p.orbit]} members where its stabilizer gives {expected}")


def stabilizer_order(negated: list[frozenset[int]], zero: frozenset[int]) -> int:
    """|{g : g negates only coordinates in `zero`}|, g given by the coordinates it negates: the elements that fix a
    point whose zero coordinates are exactly `zero` (a sign change fixes x iff it negates only zeros of x).

    >>> stabilizer_order([frozenset(), frozenset({0}), frozenset({1}), frozenset({0, 1})], frozenset({0}))
    2
    """
    return sum(1 for n in negated if n <= zero)

"""One judgement per orbit of a model's sign symmetries (they preserve V and the linearisation's spectrum up to sign).

The solvers give every certified point the index of its orbit (`groebner.CertifiedPoint.orbit`, -1 when the point
has none); every point of an orbit gets the verdict of the orbit's first point.

>>> calls = []
>>> one_per_orbit([0, 1, 0, -1, -1], lambda k: calls.append(k) or f"v{k}")
['v0', 'v1', 'v0', 'v3', 'v4']
>>> calls
[0, 1, 3, 4]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

T = TypeVar("T")


def one_per_orbit(orbits: Sequence[int], judge: Callable[[int], T]) -> list[T]:
    """judge(k) for the first point k of each orbit, shared by its other points; points without an orbit one by one."""
    cache: dict[int, T] = {}
    out: list[T] = []
    for k, orbit in enumerate(orbits):
        if orbit < 0:
            out.append(judge(k))
            continue
        if orbit not in cache:
            cache[orbit] = judge(k)
        out.append(cache[orbit])
    return out

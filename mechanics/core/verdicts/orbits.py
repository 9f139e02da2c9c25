"""One judgement per orbit of a model's sign symmetries (they preserve V and the linearisation's spectrum up to sign).

The solvers give every certified point the index of its orbit (`groebner.CertifiedPoint.orbit`, -1 when the point
has none); every point of an orbit gets the verdict of the orbit's first point.

>>> calls = []
>>> one_per_orbit([0, 1, 0, -1, -1], lambda k: calls.append(k) or f"v{k}")
['v0', 'v1', 'v0', 'v3', 'v4']
>>> calls
[0, 1, 3, 4]
>>> told = []
>>> _ = one_per_orbit([0, 1, 0, -1], lambda k: k, told.append)
>>> told
[0.3333333333333333, 0.6666666666666666, 1.0]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

T = TypeVar("T")


def one_per_orbit(
    orbits: Sequence[int], judge: Callable[[int], T], progress: Callable[[float], None] | None = None
) -> list[T]:
    """judge(k) for the first point k of each orbit, shared by its other points; points without an orbit one by one.
    `progress` is told the fraction of the judgements made after each one."""
    cache: dict[int, T] = {}
    out: list[T] = []
    total = len({o for o in orbits if o >= 0}) + sum(1 for o in orbits if o < 0)
    done = 0

    def judged(k: int) -> T:
        nonlocal done
        verdict = judge(k)
        done += 1
        if progress is not None:
            progress(done / total)
        return verdict

    for k, orbit in enumerate(orbits):
        if orbit < 0:
            out.append(judged(k))
            continue
        if orbit not in cache:
            cache[orbit] = judged(k)
        out.append(cache[orbit])
    return out

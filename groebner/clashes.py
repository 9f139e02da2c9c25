"""Clashes of the numerical route: certified boxes that meet, kept once when Krawczyk proves them one solution."""

from __future__ import annotations

import numpy as np

from groebner import certify
from groebner.certify import CertifiedPoint, meeting_pairs
from groebner.evaluate import CompiledSystem


def disjoint(compiled: CompiledSystem, points: list[CertifiedPoint]) -> list[CertifiedPoint]:
    """Certified boxes of which no two meet: of two that meet, one is kept when Krawczyk proves one solution in a
    box holding both (the same solution twice); when it cannot, neither is listed (the answer is then incomplete)."""
    meets: dict[int, set[int]] = {}
    for i, j in meeting_pairs(points):
        meets.setdefault(i, set()).add(j)
        meets.setdefault(j, set()).add(i)
    kept: list[CertifiedPoint] = []
    at: list[int] = []  # the index in `points` of each kept box
    dropped: set[int] = set()
    for i, p in enumerate(points):
        clash = [k for k, j in enumerate(at) if k not in dropped and j in meets.get(i, ())]
        if not clash:
            kept.append(p)
            at.append(i)
            continue
        for k in clash:
            q = kept[k]
            a, b = np.array(p.midpoint), np.array(q.midpoint)
            reach = float(np.max(np.abs(a - b))) + max(max(p.radius), max(q.radius))
            x = b.real if q.real and p.real else b
            if certify.krawczyk(compiled, x, 2 * reach) is None:
                dropped.add(k)
        # p is the solution of a kept box (proven one), or it clashes with a box that was dropped: not listed
    return [q for k, q in enumerate(kept) if k not in dropped]

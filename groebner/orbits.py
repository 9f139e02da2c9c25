"""Orbits of certified points under a sign group: each point's images matched to the listed boxes they meet."""

from __future__ import annotations

import numpy as np

from groebner.certify import CertifiedPoint
from groebner.invariants import InvariantViolated
from groebner.symmetry import SignGroup


def orbits(points: list[CertifiedPoint], group: SignGroup) -> list[int]:
    """Orbit number of each point: its images under the group matched to the listed points whose boxes they meet.

    Images are looked up by their midpoints squashed by x / (1 + |x|) and rounded to 1e-8 (odd maps: a sign
    change commutes with both);
    every match is verified box against box, and a miss is searched among all points.
    """
    mids = np.array([p.midpoint for p in points])
    rads = np.array([p.radius for p in points])
    if not (np.all(np.isfinite(mids)) and np.all(np.isfinite(rads))):
        raise InvariantViolated("a certified box is not finite (a ball lost its precision)")
    flat = np.concatenate([mids.real, mids.imag], axis=1)
    keys = np.round(1e8 * flat / (1 + np.abs(flat))).astype(
        np.int64
    )  # odd in each entry, bounded for any size
    index = {row.tobytes(): i for i, row in enumerate(keys)}
    signs = np.array(group.elements, dtype=float)  # |G| x n
    key_signs = np.concatenate([signs, signs], axis=1).astype(np.int64)
    label = np.full(len(points), -1)
    k = 0
    for i in range(len(points)):
        if label[i] >= 0:
            continue
        images = signs * mids[i]  # every image of point i at once
        found = np.array([index.get(row.tobytes(), -1) for row in key_signs * keys[i]])
        meets = (found >= 0) & np.all(np.abs(mids[found] - images) <= rads[found] + rads[i], axis=1)
        for g in np.nonzero(~meets)[0]:  # a key missed or its box does not meet: search all boxes
            hits = np.nonzero(np.all(np.abs(mids - images[g]) <= rads + rads[i], axis=1))[0]
            if len(hits) != 1:
                raise InvariantViolated(
                    f"the image of a solution under a symmetry meets {len(hits)} listed boxes"
                )
            found[g] = hits[0]
        label[found] = k
        k += 1
    return [int(v) for v in label]

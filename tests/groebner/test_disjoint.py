"""groebner.clashes.disjoint (the numerical route's clash resolution) finds its clashes by meeting_pairs: the same
boxes kept as comparing every new box with every kept one, whatever Krawczyk decides."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import groebner.certify
from groebner.certify import CertifiedPoint, pairwise_disjoint
from groebner.clashes import disjoint


def _pair_by_pair(points, proven):
    """The clash resolution comparing each box with every kept box (as disjoint did before meeting_pairs)."""
    kept, dropped = [], set()
    for p in points:
        clash = [k for k, q in enumerate(kept) if k not in dropped and not pairwise_disjoint([p, q])]
        if not clash:
            kept.append(p)
            continue
        for k in clash:
            q = kept[k]
            b = np.array(q.midpoint)
            if proven(b.real if q.real and p.real else b) is None:
                dropped.add(k)
    return [q for k, q in enumerate(kept) if k not in dropped]


@settings(max_examples=150, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(0, 5), st.floats(-1e-6, 1e-6), st.floats(0, 2e-6), st.booleans()),
        min_size=1,
        max_size=25,
    )
)
def test_the_same_boxes_are_kept_as_pair_by_pair(members):
    points = [
        CertifiedPoint((complex(c + shift, 0), complex(0, c)), (radius, radius), real)
        for c, shift, radius, real in members
    ]
    proven = lambda x: 1 if all(v.imag == 0 for v in x) else None  # noqa: E731  (Krawczyk's stand-in: some yes, some no)
    original = groebner.certify.krawczyk
    try:
        groebner.certify.krawczyk = lambda compiled, x, r: proven(x)
        ours = disjoint(None, points)  # type: ignore[arg-type]
    finally:
        groebner.certify.krawczyk = original
    assert ours == _pair_by_pair(points, proven)

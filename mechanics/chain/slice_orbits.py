"""Orbits of a gauge slice's members under the chain's turns by pi, so that each family is judged once (issue 27).

Two kinds of turn map a real solution of the gauge slice (mechanics.chain.model.chain_system with gauge=True) onto
another, and a family of equilibria onto a family with the same verdict:

- a free body turned by pi about its own axis u, R_i -> R_i P_i with P_i = 2 u u^T / |u|^2 - I (rational): a symmetry
  of that body (its tensor and its hinge points are unchanged), so the member stays on its family; it keeps the
  slice, since row 2 of R_i P_i is P_i y_i and (P_i y_i) . w1 = -y_i . w1 for w1 normal to u;
- the whole chain turned by pi about an orbital axis, R_i -> D R_i (D = diag of the signs of
  mechanics.chain.directions.ORBITAL_TURNS): SPEC.md's V sees the rows Y and Z only through products within each row,
  and the turn maps the motion about one equilibrium onto the motion about the other (session 27, the directions
  engine's families); it keeps the slice, since it only changes the signs of rows.

Each turn maps a listed member onto a real solution of the slice, which is listed when the list is complete (all N
certified, or proven): its box then meets the turned box. A member whose turned box meets exactly one listed box is
joined to it; otherwise it stays in its own orbit, so that no join rests on anything but that meeting.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np
from scipy.spatial import cKDTree

from mechanics.chain.directions import AXIS, ORBITAL_TURNS
from mechanics.chain.model import ChainEquilibrium, ChainModel, free_axes, tilted_axes

ROUNDING = 1e-13
"""Relative allowance for the doubles' rounding of a turned midpoint (a 3-term product, well above 3 ulp)."""

WIDE = 1e-8
"""A member's box wider than this is compared with every turned box directly, not through the tree, whose reach is
then that of the narrow boxes (about 1e-10 here): one wide box would otherwise make every query meet every member."""


def half_turn(u: Sequence[Fraction]) -> np.ndarray:
    """P = 2 u u^T / |u|^2 - I: the turn by pi about u (exact in rationals, here in doubles: entries of at most 1)."""
    uu = sum(c * c for c in u)
    return np.array([[float(2 * u[a] * u[b] / uu - (a == b)) for b in range(3)] for a in range(3)])


def free_half_turns(model: ChainModel) -> list[tuple[int, np.ndarray]]:
    """(body, P) for each body that turns freely about a frame axis or a tilted one."""
    out = []
    for i, (k, u) in enumerate(zip(free_axes(model), tilted_axes(model))):
        if k is not None:
            out.append((i, half_turn(AXIS[k])))
        elif u is not None:
            out.append((i, half_turn(u)))
    return out


def _boxes(members: Sequence[ChainEquilibrium]) -> tuple[np.ndarray, np.ndarray]:
    """Midpoints and radii of every member's matrices, (M, n, 3, 3) each."""
    mids = np.array([[np.asarray(R, float) for R in e.matrices] for e in members])
    rads = np.array([[np.asarray(r, float) for r in e.radii] for e in members])
    return mids, rads


def turned_boxes(
    mids: np.ndarray, rads: np.ndarray, body: int | None, P: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Boxes holding the turned members: every body's matrix D R_i (P = D, body None) or body's R_i P."""
    if body is None:
        return np.einsum("ab,mibc->miac", P, mids), rads.copy()
    m, r = mids.copy(), rads.copy()
    absP = np.abs(P)
    m[:, body] = mids[:, body] @ P
    r[:, body] = rads[:, body] @ absP + ROUNDING * (np.abs(mids[:, body]) @ absP)
    return m, r


def slice_orbits(model: ChainModel, members: Sequence[ChainEquilibrium]) -> tuple[int, ...]:
    """The orbit of each member (the module docstring), for a complete list of the slice's real solutions."""
    parent = list(range(len(members)))

    def root(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    if not members:
        return ()
    mids, rads = _boxes(members)
    flat, radii = mids.reshape(len(members), -1), rads.reshape(len(members), -1)
    width = radii.max(axis=1)
    # a wide box is met by every query directly: the tree's reach stays that of the narrow ones
    wide = np.flatnonzero(width > WIDE)
    narrow = np.flatnonzero(width <= WIDE)
    tree = cKDTree(flat[narrow]) if len(narrow) else None
    turns: list[tuple[int | None, np.ndarray]] = [(None, np.diag(np.array(s, float))) for s in ORBITAL_TURNS]
    turns += [(i, P) for i, P in free_half_turns(model)]
    for body, P in turns:
        tm, tr = turned_boxes(mids, rads, body, P)
        tflat, trflat = tm.reshape(len(members), -1), tr.reshape(len(members), -1)
        reach = trflat.max(axis=1) + WIDE + ROUNDING * (1 + np.abs(tflat).max(axis=1))
        found = tree.query_ball_point(tflat, reach, p=np.inf) if tree is not None else [[]] * len(members)
        for k, near in enumerate(found):
            hits = [
                int(j)
                for j in [*narrow[near], *wide]
                if np.all(
                    np.abs(tflat[k] - flat[j]) <= trflat[k] + radii[j] + ROUNDING * (1 + np.abs(flat[j]))
                )
            ]
            if len(hits) == 1:
                parent[root(hits[0])] = root(k)
    return tuple(root(k) for k in range(len(members)))

"""Do two bodies interpenetrate? Boxes and cylinders in given orientations, the bodies joined at hinge points.

Definition (the one the answers state): two bodies *interpenetrate* when some point lies deeper than `tol` inside
both, depth being the distance to the body's surface. Bodies that only touch (a face on a face, an edge on a face,
the two bodies meeting at their common hinge point, or any overlap no deeper than `tol`) do not. `tol` is
TOLERANCE (1e-6) times the largest half dimension of the two shapes.

Boxes: a point is deeper than t in a box exactly when it lies in the box shrunk by t on every side, so two boxes
interpenetrate exactly when their shrunk boxes overlap, which the separating-axis theorem decides with 15 axes (the
6 face normals and the 9 cross products of edge directions, those of parallel edges left out; any nonzero vector is
a valid axis, so rounding can only cost a few ulp). Cylinders: first their inscribed and circumscribed boxes (often
decisive: depth is monotone under inclusion), else the deepest common point of inscribed and of circumscribed regular
prisms of 64, 256, 1024 sides, found by a linear programme (scipy's HiGHS), until the two agree; a depth within
CYLINDER_GAP (1e-5) of the cylinder's radius of `tol` counts as touching.

Pure geometry: numbers in, numbers out (no service imports).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np

TOLERANCE = 1e-6
"""Relative tolerance: overlap no deeper than TOLERANCE x (largest half dimension) is touching, not interpenetration."""

CYLINDER_GAP = 1e-5
"""Cylinders: depth decided to within this fraction of the radius (regular prisms of up to MAX_SIDES sides)."""

MAX_SIDES = 1024


@dataclass(frozen=True)
class Box:
    """A box centred on the body's centre of mass, edges along the body axes x, y, z: half sizes (h_x, h_y, h_z), m."""

    half: tuple[float, float, float]

    def largest(self) -> float:
        return max(self.half)


@dataclass(frozen=True)
class Cylinder:
    """A solid circular cylinder centred on the body's centre of mass, its axis along body axis `axis` (0, 1, 2)."""

    radius: float
    half_length: float
    axis: int

    def largest(self) -> float:
        return max(self.radius, self.half_length)


Shape = Box | Cylinder


@dataclass(frozen=True)
class Placed:
    """A shape in the orbital frame: R has rows X, Y, Z and columns the body axes x, y, z (v_orbital = R v_body)."""

    shape: Shape
    R: np.ndarray
    centre: np.ndarray


def equivalent_box(mass: float, A: float, B: float, C: float) -> Box | None:
    """The uniform box of this mass and principal moments: side a^2 = 6 (B + C - A) / m, cyclically (A = m (b^2 + c^2)
    / 12); None when a side would be zero (a plate or a rod: B + C - A = 0 for some axis).

    >>> equivalent_box(12, 5, 8, 5)
    Box(half=(1.0, 0.5, 1.0))
    """
    sides = (B + C - A, A + C - B, A + B - C)
    if min(sides) <= 0:
        return None
    return Box(tuple(math.sqrt(3 * s / (2 * mass)) for s in sides))  # type: ignore[arg-type]


def inside(shape: Shape, point: Sequence[float]) -> bool:
    """Does a point of the body frame lie strictly inside the shape (centred on the origin)?

    >>> inside(Box((1.0, 0.5, 0.5)), (0.9, 0, 0)), inside(Cylinder(0.5, 2.0, 0), (2.5, 0, 0))
    (True, False)
    """
    p = [abs(float(v)) for v in point]
    if isinstance(shape, Box):
        return all(v < h for v, h in zip(p, shape.half))
    k = shape.axis
    return p[k] < shape.half_length and math.hypot(p[(k + 1) % 3], p[(k + 2) % 3]) < shape.radius


def tolerance(a: Shape, b: Shape) -> float:
    """The touching tolerance of a pair: TOLERANCE times the largest half dimension."""
    return TOLERANCE * max(a.largest(), b.largest())


def _shrunk(box: Box, t: float) -> np.ndarray | None:
    h = np.asarray(box.half, float) - t
    return None if np.any(h <= 0) else h


def boxes_overlap_many(
    Ra: np.ndarray, ha: np.ndarray, Rb: np.ndarray, hb: np.ndarray, d: np.ndarray
) -> np.ndarray:
    """Separating-axis test for N pairs at once: do the open boxes (axes = columns of R, half sizes h) with centres 0
    and d overlap? (Ra, Rb: N x 3 x 3, d: N x 3; the half sizes the same for all.)"""
    A, B = Ra.transpose(0, 2, 1), Rb.transpose(0, 2, 1)  # rows: the boxes' axes
    cross = np.cross(A[:, :, None, :], B[:, None, :, :]).reshape(-1, 9, 3)
    axes = np.concatenate([A, B, cross], axis=1)
    parallel = np.zeros(axes.shape[:2], bool)
    parallel[:, 6:] = (cross * cross).sum(axis=2) < 1e-24  # parallel edges: no axis
    reach = np.abs(axes @ Ra) @ ha + np.abs(axes @ Rb) @ hb
    separated = (np.abs(np.einsum("nij,nj->ni", axes, d)) >= reach) & ~parallel
    return ~separated.any(axis=1)


def _box_about(p: Placed, inscribed: bool) -> Placed:
    """A cylinder's inscribed or circumscribed box (square cross-section), a box as itself."""
    s = p.shape
    if isinstance(s, Box):
        return p
    h = [s.radius / math.sqrt(2) if inscribed else s.radius] * 3
    h[s.axis] = s.half_length
    return Placed(Box(tuple(h)), p.R, p.centre)  # type: ignore[arg-type]


def _boxes_interpenetrate(a: Placed, b: Placed, t: float) -> bool:
    d = np.asarray(b.centre, float) - np.asarray(a.centre, float)
    Ra, Rb = np.asarray(a.R, float), np.asarray(b.R, float)
    return bool(_shrunk_boxes_overlap(a.shape, b.shape, t, Ra[None], Rb[None], d[None])[0])  # type: ignore[arg-type]


def _shrunk_boxes_overlap(
    a: Box, b: Box, t: float, Ra: np.ndarray, Rb: np.ndarray, d: np.ndarray
) -> np.ndarray:
    """Do boxes a and b, shrunk by t on every side, overlap in each of N placements (boxes_overlap_many)? None does
    where a side shrinks to nothing."""
    ha, hb = _shrunk(a, t), _shrunk(b, t)
    if ha is None or hb is None:
        return np.zeros(len(d), bool)
    return boxes_overlap_many(Ra, ha, Rb, hb, d)


def _halfspaces(p: Placed, sides: int, inscribed: bool) -> tuple[np.ndarray, np.ndarray]:
    """The shape (a box, or a regular prism about a cylinder) as {x : N x <= c} with unit normals N."""
    R, c0 = np.asarray(p.R, float), np.asarray(p.centre, float)
    s = p.shape
    if isinstance(s, Box):
        normals = np.vstack([R.T, -R.T])
        offsets = np.concatenate([s.half, s.half])
    else:
        k = s.axis
        u, v = R[:, (k + 1) % 3], R[:, (k + 2) % 3]
        phi = 2 * math.pi * np.arange(sides) / sides
        radial = np.outer(np.cos(phi), u) + np.outer(np.sin(phi), v)
        apothem = s.radius * (math.cos(math.pi / sides) if inscribed else 1.0)
        normals = np.vstack([radial, R[:, k], -R[:, k]])
        offsets = np.concatenate([np.full(sides, apothem), [s.half_length, s.half_length]])
    return normals, offsets + normals @ c0


def deepest_common_depth(a: Placed, b: Placed, sides: int = 64, inscribed: bool = True) -> float:
    """max over x of min(depth in a, depth in b), boxes exact, cylinders by prisms: the linear programme
    max r subject to n . x + r <= c for every face n . x <= c of both (unit normals); -inf when disjoint."""
    from scipy.optimize import linprog

    Na, ca = _halfspaces(a, sides, inscribed)
    Nb, cb = _halfspaces(b, sides, inscribed)
    N, c = np.vstack([Na, Nb]), np.concatenate([ca, cb])
    A_ub = np.hstack([N, np.ones((len(N), 1))])
    res = linprog(
        [0, 0, 0, -1], A_ub=A_ub, b_ub=c, bounds=[(None, None)] * 3 + [(None, None)], method="highs"
    )
    if res.status != 0:
        return -math.inf
    return float(-res.fun)


def interpenetrate(a: Placed, b: Placed) -> bool:
    """Does some point lie deeper than the pair's tolerance inside both? (see the module docstring)."""
    t = tolerance(a.shape, b.shape)
    if isinstance(a.shape, Box) and isinstance(b.shape, Box):
        return _boxes_interpenetrate(a, b, t)
    if not _boxes_interpenetrate(_box_about(a, False), _box_about(b, False), t):
        return False  # even the boxes around the cylinders only touch
    if _boxes_interpenetrate(_box_about(a, True), _box_about(b, True), t):
        return True  # the boxes inside the cylinders already interpenetrate
    radius = min(s.radius for s in (a.shape, b.shape) if isinstance(s, Cylinder))
    sides = 64
    while True:
        if deepest_common_depth(a, b, sides, inscribed=True) > t:
            return True
        upper = deepest_common_depth(a, b, sides, inscribed=False)
        if upper <= t or sides >= MAX_SIDES or upper <= t + CYLINDER_GAP * radius:
            return False
        sides *= 4


def hinged_pair(
    shapes: tuple[Shape, Shape],
    R1: np.ndarray,
    R2: np.ndarray,
    hinges: tuple[Sequence[float], Sequence[float]],
) -> tuple[Placed, Placed]:
    """Two bodies joined at a hinge: body 1's hinge point p1 (its body axes) is body 2's p2, so the centres differ
    by c2 - c1 = R1 p1 - R2 p2 (seed 001: p_i = (a_i, 0, 0))."""
    R1, R2 = np.asarray(R1, float), np.asarray(R2, float)
    return Placed(shapes[0], R1, np.zeros(3)), Placed(shapes[1], R2, _centre_offset(R1, R2, hinges))


def _centre_offset(
    R1: np.ndarray, R2: np.ndarray, hinges: tuple[Sequence[float], Sequence[float]]
) -> np.ndarray:
    """c2 - c1 = R1 p1 - R2 p2, for one pair of orientations (3 x 3) or N of them (N x 3 x 3)."""
    return R1 @ np.asarray(hinges[0], float) - R2 @ np.asarray(hinges[1], float)


def hinged_pairs_feasible(
    shapes: tuple[Shape, Shape],
    R1s: Sequence[Any],
    R2s: Sequence[Any],
    hinges: tuple[Sequence[float], Sequence[float]],
) -> list[bool]:
    """feasible(hinged_pair(shapes, R1, R2, hinges)) for every pair of orientations: two boxes in one batch of
    separating-axis tests (a two-body answer has up to 960 equilibria), other shapes pair by pair."""
    a, b = shapes
    if not (isinstance(a, Box) and isinstance(b, Box)) or not len(R1s):
        return [feasible(hinged_pair(shapes, R1, R2, hinges)) for R1, R2 in zip(R1s, R2s)]
    R1, R2 = (np.asarray(Rs, float).reshape(-1, 3, 3) for Rs in (R1s, R2s))
    overlap = _shrunk_boxes_overlap(a, b, tolerance(a, b), R1, R2, _centre_offset(R1, R2, hinges))
    return [not bool(x) for x in overlap]


def chain_placed(
    shapes: Sequence[Shape],
    frames: Sequence[np.ndarray],
    matrices: Sequence[np.ndarray],
    prev: Sequence[Sequence[float] | None],
    nxt: Sequence[Sequence[float] | None],
) -> list[Placed]:
    """A chain's bodies in the orbital frame: c_{i+1} = c_i + R_i next_i - R_{i+1} prev_{i+1}, c_1 = 0.

    frames[i] turns the shape's axes into the body's (the identity for principal axes; the eigenvectors of a full
    inertia tensor for its equivalent box), so the shape's orientation is R_i frames[i]."""
    out, centre = [], np.zeros(3)
    for i, (s, E, R) in enumerate(zip(shapes, frames, matrices)):
        R = np.asarray(R, float)
        if i > 0:
            centre = centre + np.asarray(matrices[i - 1], float) @ np.asarray(nxt[i - 1], float)
            centre = centre - R @ np.asarray(prev[i], float)
        out.append(Placed(s, R @ np.asarray(E, float), centre))
    return out


def feasible(bodies: Sequence[Placed]) -> bool:
    """No two of the bodies interpenetrate."""
    return not any(interpenetrate(a, b) for a, b in combinations(bodies, 2))

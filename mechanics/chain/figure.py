"""A chain's equilibria drawn as hinged boxes (mechanics.drawing.spatial): where each body and each hinge is.

Placement (SPEC.md, "Model: any chain of hinged bodies"): p_1 = 0, p_(i+1) = p_i + R_i next_i - R_(i+1) prev_(i+1),
every centre then taken relative to the system's centre of mass (the origin of the orbital frame); hinge i, shared
by bodies i and i + 1, is at p_i + R_i next_i = p_(i+1) + R_(i+1) prev_(i+1). Each body is its equivalent uniform box
(or its given box) along its principal axes E_i (the body axes for principal moments), so the box drawn has the
orientation R_i E_i.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mechanics.drawing.spatial import BoxBody, SpatialPanel, Vector, axis_lengths, box_half_sizes


@dataclass(frozen=True)
class ChainGeometry:
    """What the drawing needs beyond the orientations: masses, hinge points (body axes), boxes and their frames."""

    masses: tuple[float, ...]
    prev: tuple[Vector | None, ...]
    next: tuple[Vector | None, ...]
    halves: tuple[Vector, ...]
    frames: tuple[np.ndarray, ...]
    """E_i: the box's axes as columns in body i's axes (the identity for principal moments)."""

    @property
    def n(self) -> int:
        return len(self.masses)


def principal_box(mass: float, J: Sequence[Sequence[float]]) -> tuple[Vector, np.ndarray]:
    """The equivalent uniform box of a body with inertia tensor J: half sizes and its axes (a proper frame)."""
    Jf = np.asarray(J, float)
    if np.allclose(Jf, np.diag(np.diag(Jf))):
        A, B, C = np.diag(Jf)
        return box_half_sizes(mass, A, B, C), np.eye(3)
    moments, axes = np.linalg.eigh(Jf)
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return box_half_sizes(mass, *moments), axes


def placement(g: ChainGeometry, mats: Sequence[np.ndarray]) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Centres of the bodies (relative to the system's centre of mass) and the N - 1 hinges, orbital X, Y, Z."""
    R = [np.asarray(M, float) for M in mats]
    p = [np.zeros(3)]
    for i in range(g.n - 1):
        p.append(p[-1] + R[i] @ np.asarray(g.next[i], float) - R[i + 1] @ np.asarray(g.prev[i + 1], float))
    m = np.asarray(g.masses, float)
    mean = sum(mi * pi for mi, pi in zip(m, p)) / m.sum()
    centres = [pi - mean for pi in p]
    hinges = [centres[i] + R[i] @ np.asarray(g.next[i], float) for i in range(g.n - 1)]
    return centres, hinges


def _vec(v: np.ndarray) -> Vector:
    return tuple(float(x) + 0.0 for x in v)  # type: ignore[return-value]


def chain_panel(
    g: ChainGeometry,
    mats: Sequence[np.ndarray],
    title: str,
    caption: Sequence[str] = (),
    refs: Sequence[str] = (),
    key: tuple = (),
    family: bool = False,
) -> SpatialPanel:
    """One configuration: every body's box at its centre, its arms to its hinges, the hinges as rings."""
    centres, hinges = placement(g, mats)
    bodies = []
    for i in range(g.n):
        arms = tuple(_vec(hinges[k]) for k in (i - 1, i) if 0 <= k < g.n - 1)
        reach = max([float(np.linalg.norm(v)) for v in (g.prev[i], g.next[i]) if v is not None], default=0.0)
        R = np.asarray(mats[i], float) @ g.frames[i]
        bodies.append(
            BoxBody(
                _vec(centres[i]),
                tuple(_vec(row) for row in R),  # type: ignore[arg-type]
                g.halves[i],
                str(i + 1),
                i,
                axis_lengths(g.halves[i], reach),
                arms,
            )
        )
    return SpatialPanel(
        title, tuple(bodies), tuple(_vec(h) for h in hinges), tuple(caption), family, tuple(refs), key
    )

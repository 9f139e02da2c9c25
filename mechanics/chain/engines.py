"""Which engine serves a chain, told from its structure alone (issue 27: route each chain to the engine that serves it).

| structure | engine |
|---|---|
| a spatial chain with a sphere hinged at its centre (it turns freely about every axis) | 'sphere': the chain without it, its mass a point at its hinge, by its own engine |
| two bodies in seed 001's geometry, axes relabelled or not (principal axes, each hinge on one axis or at the centre) | 'strata': the two-body engine, exact (else 'basis') |
| one body with principal axes | 'rigid': the rigid body's engine and verdicts (else 'basis') |
| a spatial chain with a body hinged at its centre of mass (its equations its own: a rigid body) otherwise | 'split': the body alone and the chain without it, by their own engines, paired (else the engine below) |
| one or two spatial bodies each symmetric about its own axis (frame or tilted) with its hinge points on it, not seed 001's geometry (two cubes hinged at an edge, a cube bus with a boom) | 'directions': the critical points of V in the axes' directions, by the whole ideal over Q |
| one body, a body that turns freely, a planar chain in seed 000's geometry | 'basis': the whole ideal over Q |
| planar chains otherwise (hinges off the axes, products of inertia) | 'homotopy': total degree, Bezout's 4^N |
| spatial chains otherwise, of the sizes with a generic start (mechanics.chain.starts) | 'homotopy': parameters |
| two spatial bodies, one symmetric about a frame axis with its hinge points on it, not in seed 001's geometry | 'homotopy': parameters, on the gauge slice |
| two spatial bodies, one symmetric about a tilted axis with its hinge points on it (a sphere hinged off its axes) | 'homotopy': parameters, on the gauge slice, turned onto x |
| three spatial bodies, those symmetric about a frame or a tilted axis with their hinge points on it in a pattern with a kept start (`free_in_reach`: a bus between two booms, or a boom and its tip mass, either or both described with products of inertia) | 'homotopy': parameters, on the gauge slice, each tilted body turned onto a frame axis |
| spatial chains of other sizes | 'none': no engine answers in reach |
| a spatial body that turns freely about several axes otherwise, or about a line that is no axis of symmetry of its own | 'none' |
"""

from __future__ import annotations

from typing import Literal

from mechanics.chain.centred import centred_body
from mechanics.chain.directions import axes_of
from mechanics.chain.model import (
    ChainModel,
    free_axes,
    symmetry_axis,
    tilted_axes,
    turns_freely,
    turns_off_its_axes,
)
from mechanics.chain.sphere import centre_sphere
from mechanics.chain.starts import has_start, kept_turn

DIRECTIONS_BODIES = 4
"""The longest chain of bodies that all turn freely about their own axes solved by its axes' directions (4n
unknowns, 2^n branches at the orbital velocity, mechanics.chain.velocity_split): two bodies 0.1-0.3 s; three 0.3-1.1 s
(216 critical points in general position; the whole ideal in 12 unknowns ran FLINT's Buchberger out of 2 GiB at six
of six random designs before the branches); four 3.4-4.1 s (1 296 critical points, the branch with every axis across
the velocity by a total-degree homotopy, 256 paths). Five (7 776 points, a 1 024-path branch and 2^5 exact ones): not
tried."""

Engine = Literal["strata", "rigid", "basis", "homotopy", "sphere", "split", "directions", "none"]


def on_x_axes(model: ChainModel) -> bool:
    """The seeds' geometry: principal axes (diagonal tensors) and every hinge point on the body's x axis."""
    for b in model.bodies:
        J = b.inertia
        if any(J[a][c] != 0 for a in range(3) for c in range(3) if a != c):
            return False
        for v in (b.prev, b.next):
            if v is not None and (v[1] != 0 or v[2] != 0):
                return False
    return True


def on_principal_axes(model: ChainModel) -> bool:
    """Seed 001's geometry up to relabelling each body's axes: diagonal tensors, each hinge point on one axis or at
    the body's centre (on all of them: seed 001's a_i = 0)."""
    for b in model.bodies:
        J = b.inertia
        if any(J[a][c] != 0 for a in range(3) for c in range(3) if a != c):
            return False
        for v in (b.prev, b.next):
            if v is not None and sum(1 for c in v if c != 0) > 1:
                return False
    return True


def free_in_reach(model: ChainModel) -> bool:
    """A spatial chain with bodies symmetric about frame axes, or about their tilted axes, their hinge points on them,
    where the homotopy engine keeps the generic start of that family on its gauge slice (mechanics.chain.starts:
    two bodies, one free; three, the first or the last free, one start read from either end
    (mechanics.chain.family.Reversal), or the middle one free, or the first and the last both free about frame axes
    (a bus with two booms hinged on their axes), or two neighbours (a boom and its tip mass)); a tilted body is turned onto a frame axis in the paths
    (mechanics.chain.family.Turn, mechanics.chain.starts.kept_turn), so a pattern with tilted bodies is in reach when
    some choice of their axes is kept."""
    if model.planar:
        return False
    axes, tilted = free_axes(model), tilted_axes(model)
    free = [j for j, k in enumerate(axes) if k is not None]
    if not all(symmetry_axis(model.bodies[j]) == axes[j] for j in free):
        return False  # free by the chain's moments, not by its own symmetry: no family of starts describes it
    return bool(free or any(u is not None for u in tilted)) and kept_turn(model) is not None


def engine_for(model: ChainModel) -> Engine:
    """The engine of the table above."""
    if centre_sphere(model) is not None:
        return "sphere"
    if model.n == 2 and not model.planar and on_principal_axes(model):
        return "strata"
    if model.n == 1 and not model.planar and on_principal_axes(model):
        return "rigid"
    if model.n == 1 and axes_of(model) is not None:
        return "directions"
    if model.n == 1:
        return "basis"
    if centred_body(model) is not None:
        return "split"
    return unsplit_engine(model)


def unsplit_engine(model: ChainModel) -> Engine:
    """The engine of the table's rows after 'split' (a chain of two or more, no sphere hinged at its centre, not
    seed 001's geometry): where 'split' declines, the chain as a whole."""
    if turns_off_its_axes(model):
        return "none"
    if model.n <= DIRECTIONS_BODIES and axes_of(model) is not None:
        return "directions"
    if turns_freely(model):
        return "homotopy" if free_in_reach(model) else "basis"
    if model.planar and on_x_axes(model):
        return "basis"
    if model.planar:
        return "homotopy"
    return "homotopy" if has_start(model.n) else "none"

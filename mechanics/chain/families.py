"""Verdicts of a chain's families: bodies that turn freely about an axis e_k (mechanics.chain.model.free_axes), or
about their tilted axis u (mechanics.chain.model.tilted_axes: the pencil in rotation coordinates about u and its
slice normals, `turned_pencil`).

A free body's turn angle is a cyclic coordinate (neither T nor V depends on it: its torque about e_k vanishes
identically), so each family listed by the gauge slice is judged at its certified member as two bodies' families are
(mechanics.core.verdicts.families): the chain's linearisation (mechanics.chain.stability) with the cyclic spins Routh-reduced,
then the verdict rules on the reduced pencil. `stable` is stability modulo the symmetry (Routh), not of one member.

A planar chain's families are judged in space, as its equilibria are (mechanics.chain.stability), when its data are
even in y and each body's free turn in the plane is a free turn in space too (`families_in_space`): the family is
then an orbit of a symmetry of the spatial problem, and its spatial pencil is Routh-reduced about every spatial spin.
A free turn that exists in the plane only (the chain's moments making a pitch torque vanish) is no symmetry in space:
such a family is judged in the plane, and its scope says so.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction
from functools import lru_cache

from mechanics.chain.model import (
    ChainEquilibria,
    ChainEquilibrium,
    ChainModel,
    free_axes,
    slice_normals,
    tilted_axes,
    vector_text,
)
from mechanics.chain.stability import (
    _entries,
    _matrix,
    chain_hessian,
    chain_pencil_certified,
    even_in_y,
    planar_in_space,
    planar_indices,
    spatial_spins,
    verdict_scope,
)
from mechanics.core.derivation.linearization import Pencil, coordinate_names
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.verdicts.families import ROUTH_NOTE, FamilyJudgement, NotJudged, reduced_verdict
from mechanics.core.verdicts.inertia import HessianEvidence
from mechanics.core.verdicts.orbits import one_per_orbit
from mechanics.core.verdicts.scope import Scope
from mechanics.core.verdicts.stability import StabilityVerdict

LISTED_BY_EQUATIONS = (
    "a family the solver lists by its equations, not a free body's turn through a gauge-slice member: no symmetry is "
    "known to generate it and no certified member is at hand, so it is not judged"
)


def families_in_space(model: ChainModel) -> bool:
    """Whether the families are judged in space: a spatial chain's always; a planar chain's when its data are even in
    y and every free turn in the plane (the pitch 3i + 1) is a spin in space (`spatial_spins`)."""
    if not model.planar:
        return True
    if not even_in_y(model):
        return False
    frozen, cyclic = spatial_spins(model)
    return {3 * i + 1 for i, k in enumerate(free_axes(model)) if k is not None} <= set(frozen) | set(cyclic)


def family_scope(model: ChainModel) -> Scope:
    """The motion the families are judged in: in space when `families_in_space`, else in the plane."""
    return verdict_scope(model, spatial=families_in_space(model))


def cyclic_indices(model: ChainModel) -> list[int]:
    """Indices, among the chain's tangent coordinates (planar: the pitches), of the free bodies' turn angles: 3i + k
    for a body free about e_k; 3i for a body free about its tilted axis, in the coordinates of `turned_pencil`."""
    idx = planar_indices(model, spatial=not model.planar)
    frame = [idx.index(3 * i + k) for i, k in enumerate(free_axes(model)) if k is not None]
    return sorted(frame + [3 * i for i, u in enumerate(tilted_axes(model)) if u is not None])


@lru_cache(maxsize=64)
def tilted_basis(model: ChainModel) -> tuple[tuple[Fraction, ...], ...] | None:
    """B with theta = B phi: for each body free about its tilted axis u, its rotation coordinates about u, w1 and w2
    (mechanics.chain.model.slice_normals: an orthogonal basis of rational vectors), each scaled by a rational near
    1 / |v|, so that phi_3i is its turn angle (up to that scale); the identity elsewhere. Any invertible B keeps the
    pencil's eigenvalues and the energy's signs; None when no body is tilted (spatial chains only)."""
    tilted = tilted_axes(model)
    if all(u is None for u in tilted):
        return None
    N = 3 * model.n
    B = [[Fraction(int(a == b)) for b in range(N)] for a in range(N)]
    for i, u in enumerate(tilted):
        if u is None:
            continue
        for c, v in enumerate((u, *slice_normals(u))):
            scale = _near_inverse_length(v)
            for a in range(3):
                B[3 * i + a][3 * i + c] = v[a] * scale
    return tuple(tuple(row) for row in B)


def _near_inverse_length(v) -> Fraction:
    """A power of two within a factor sqrt(2) of 1 / |v|: B's columns are then of length about 1, and B about
    orthogonal, so the congruence keeps the balls' widths in scale with the entries (with the integer vectors
    themselves, |w2| about |u|^2, the Hessian's enclosures of a boom's family spread over 1e5 around eigenvalues of
    that size). Never 0: a rational of bounded denominator near 1 / |w2| was 0 for |w2| above about 2e6 (a boom
    in a frame turned by a rotation with denominators in the tens), so B was singular and every family of such a
    chain undetermined."""
    return Fraction(2) ** -round(math.log2(math.sqrt(sum(float(c) ** 2 for c in v))))


def turned_pencil(model: ChainModel, pencil: Pencil, names: list[str]) -> tuple[Pencil, list[str]]:
    """The pencil in the coordinates phi of `tilted_basis` (B^T M B, B^T G B, B^T K B: a congruence, so stability and
    the signs of the energy are the pencil's) and their names; unchanged when no body is tilted."""
    B = tilted_basis(model)
    if B is None:
        return pencil, names
    Bm = _matrix(B, True)
    turn = lambda X: _entries(Bm.transpose() * _matrix(X, True) * Bm)  # noqa: E731
    out = list(names)
    for i, u in enumerate(tilted_axes(model)):
        if u is not None:
            w1, w2 = slice_normals(u)
            out[3 * i : 3 * i + 3] = [f"body{i + 1} about {vector_text(v)}" for v in (u, w1, w2)]
    return Pencil(turn(pencil.M), turn(pencil.G), turn(pencil.K)), out


def chain_family_verdict(model: ChainModel, member: ChainEquilibrium) -> StabilityVerdict:
    """The verdict of the family through `member` (a certified gauge-slice solution), its spins Routh-reduced; a
    planar chain's in space when `families_in_space` (an in-plane growing mode is one in space: the plane is
    invariant)."""
    if model.planar and families_in_space(model):
        return planar_in_space(model, member)
    balls = [ball_matrix(R, r) for R, r in zip(member.matrices, member.radii)]
    spatial = not model.planar
    H = chain_hessian(model, balls, spatial)
    frozen = frozen_indices(model)
    cyclic = [j for j in cyclic_indices(model) if j not in frozen]
    pencil, names = turned_pencil(
        model,
        chain_pencil_certified(model, balls, H, spatial),
        [coordinate_names(model.n)[j] for j in planar_indices(model, spatial)],
    )
    if len(cyclic) + len(frozen) == len(names):
        return nothing_normal(tuple(f"{n} (cyclic, Routh-reduced)" for n in names))
    return reduced_verdict(pencil, names, frozen, cyclic)


def frozen_indices(model: ChainModel) -> list[int]:
    """Among a spatial chain's `cyclic_indices`, the turns of bodies with no moment about their free axis (a rod
    hinged on its axis: J_kk = 0, or u^T J u = 0 for a tilted axis). That spin has no kinetic energy (the row of M
    is 0, as are G's and K's), so it is removed, not Routh-reduced: Routh's reduction divides by that moment, and a
    rod on a bus in general position raised ZeroDivisionError there (a 500)."""
    if model.planar:
        return []
    out = list(spatial_spins(model)[0])  # the frame axes' (J_kk = 0)
    for i, u in enumerate(tilted_axes(model)):
        J = model.bodies[i].inertia
        if u is not None and sum(u[a] * J[a][b] * u[b] for a in range(3) for b in range(3)) == 0:
            out.append(3 * i)
    return sorted(out)


NOTHING_NORMAL = (
    "energy on the normal space, which is empty: every coordinate is cyclic (each body turns freely about its "
    "hinges), so the family is every configuration and no perturbation leaves it"
)


def nothing_normal(removed: tuple[str, ...]) -> StabilityVerdict:
    """The verdict of a family that fills the configuration space (no coordinate left after Routh's reduction): the
    reduced energy on a space of dimension 0 is positive definite, vacuously; stable relative to the family."""
    empty = HessianEvidence(
        eigenvalues=(), negative=0, zero=0, positive=0, method="none: no coordinate is left"
    )
    return StabilityVerdict("stable", NOTHING_NORMAL, empty, removed=removed, out_of_reach=(ROUTH_NOTE,))


def chain_family_judgements(
    answer: ChainEquilibria, progress: Callable[[float], None] | None = None
) -> list[FamilyJudgement]:
    """One FamilyJudgement per family of `answer`, in its order: each gauge-slice member judged, once per orbit of
    the turns by pi about the orbital axes where the engine has them (`member_orbits`; `progress` told the fraction
    judged); the families the solver lists by their equations are not judged (no symmetry is known to generate
    them)."""
    if answer.judged_families is not None:
        return answer.judged_families()
    members = answer.family_members
    # each member judged: the gauge system's sign symmetries need not be the chain's (its slice x = 0 replaces a
    # torque), so an orbit of it may join families of different verdicts (2 stable instead of 8 in the B = C preset)
    orbits = answer.member_orbits or (-1,) * len(members)
    verdicts = one_per_orbit(orbits, lambda k: chain_family_verdict(answer.model, members[k]), progress)
    out = [FamilyJudgement(tuple(e.matrices), v) for e, v in zip(members, verdicts)]
    return out + [
        FamilyJudgement(None, NotJudged(LISTED_BY_EQUATIONS)) for _ in answer.families[len(members) :]
    ]

"""Verdicts of a chain's families: bodies that turn freely about an axis e_k (mechanics.chain.model.free_axes).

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

from dataclasses import replace

from mechanics.chain.model import ChainEquilibria, ChainEquilibrium, ChainModel, free_axes
from mechanics.chain.stability import (
    chain_hessian,
    chain_pencil_certified,
    even_in_y,
    planar_in_space,
    planar_indices,
    spatial_spins,
    verdict_scope,
)
from mechanics.core.derivation.linearization import coordinate_names
from mechanics.core.geometry.orientation import ball_matrix
from mechanics.core.verdicts.families import ROUTH_NOTE, FamilyJudgement, NotJudged, routh_reduce
from mechanics.core.verdicts.inertia import HessianEvidence
from mechanics.core.verdicts.scope import Scope
from mechanics.core.verdicts.stability import StabilityVerdict, judge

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
    """Indices, among the chain's tangent coordinates (planar: the pitches), of the free bodies' turn angles."""
    idx = planar_indices(model, spatial=not model.planar)
    return [idx.index(3 * i + k) for i, k in enumerate(free_axes(model)) if k is not None]


def chain_family_verdict(model: ChainModel, member: ChainEquilibrium) -> StabilityVerdict:
    """The verdict of the family through `member` (a certified gauge-slice solution), its spins Routh-reduced; a
    planar chain's in space when `families_in_space` (an in-plane growing mode is one in space: the plane is
    invariant)."""
    if model.planar and families_in_space(model):
        return planar_in_space(model, member)
    balls = [ball_matrix(R, r) for R, r in zip(member.matrices, member.radii)]
    spatial = not model.planar
    H = chain_hessian(model, balls, spatial)
    cyclic = cyclic_indices(model)
    names = [coordinate_names(model.n)[j] for j in planar_indices(model, spatial)]
    if len(cyclic) == len(names):
        return nothing_normal(tuple(f"{n} (cyclic, Routh-reduced)" for n in names))
    reduced = routh_reduce(chain_pencil_certified(model, balls, H, spatial), cyclic)
    v = judge(reduced.K, reduced, names=[n for j, n in enumerate(names) if j not in set(cyclic)])
    removed = tuple(f"{names[j]} (cyclic, Routh-reduced)" for j in cyclic)
    return replace(v, removed=removed, out_of_reach=(ROUTH_NOTE,))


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


def chain_family_judgements(answer: ChainEquilibria) -> list[FamilyJudgement]:
    """One FamilyJudgement per family of `answer`, in its order: each gauge-slice member judged;
    the families the solver lists by their equations are not judged (no symmetry is known to generate them)."""
    if answer.judged_families is not None:
        return answer.judged_families()
    members = answer.family_members
    # each member judged: the gauge system's sign symmetries need not be the chain's (its slice x = 0 replaces a
    # torque), so an orbit of it may join families of different verdicts (2 stable instead of 8 in the B = C preset)
    verdicts = [chain_family_verdict(answer.model, e) for e in members]
    out = [FamilyJudgement(tuple(e.matrices), v) for e, v in zip(members, verdicts)]
    return out + [
        FamilyJudgement(None, NotJudged(LISTED_BY_EQUATIONS)) for _ in answer.families[len(members) :]
    ]

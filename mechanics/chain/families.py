"""Verdicts of a chain's families: bodies that turn freely about an axis e_k (mechanics.chain.model.free_axes).

A free body's turn angle is a cyclic coordinate (neither T nor V depends on it: its torque about e_k vanishes
identically), so each family listed by the gauge slice is judged at its certified member as two bodies' families are
(mechanics.core.families): the chain's linearisation (mechanics.chain.stability) with the cyclic spins Routh-reduced,
then the verdict rules on the reduced pencil. `stable` is stability modulo the symmetry (Routh), not of one member.
"""

from __future__ import annotations

from dataclasses import replace

from mechanics.chain.model import ChainEquilibria, ChainEquilibrium, ChainModel, free_axes
from mechanics.chain.stability import chain_hessian, chain_pencil_certified, planar_indices, verdict_scope
from mechanics.core.families import ROUTH_NOTE, FamilyJudgement, NotJudged, routh_reduce
from mechanics.core.linearization import coordinate_names
from mechanics.core.orientation import ball_matrix
from mechanics.core.scope import Scope
from mechanics.core.stability import StabilityVerdict, judge

LISTED_BY_EQUATIONS = (
    "a family the solver lists by its equations, not a free body's turn through a gauge-slice member: no symmetry is "
    "known to generate it and no certified member is at hand, so it is not judged"
)


def family_scope(model: ChainModel) -> Scope:
    """Families are judged in the chain's own motion: a planar chain's in the plane (its free turn is cyclic there,
    not necessarily in space), a spatial chain's in space."""
    return verdict_scope(model, spatial=not model.planar)


def cyclic_indices(model: ChainModel) -> list[int]:
    """Indices, among the chain's tangent coordinates (planar: the pitches), of the free bodies' turn angles."""
    idx = planar_indices(model, spatial=not model.planar)
    return [idx.index(3 * i + k) for i, k in enumerate(free_axes(model)) if k is not None]


def chain_family_verdict(model: ChainModel, member: ChainEquilibrium) -> StabilityVerdict:
    """The verdict of the family through `member` (a certified gauge-slice solution), its spins Routh-reduced."""
    balls = [ball_matrix(R, r) for R, r in zip(member.matrices, member.radii)]
    spatial = not model.planar
    H = chain_hessian(model, balls, spatial)
    cyclic = cyclic_indices(model)
    names = [coordinate_names(model.n)[j] for j in planar_indices(model, spatial)]
    reduced = routh_reduce(chain_pencil_certified(model, balls, H, spatial), cyclic)
    v = judge(reduced.K, reduced, names=[n for j, n in enumerate(names) if j not in set(cyclic)])
    removed = tuple(f"{names[j]} (cyclic, Routh-reduced)" for j in cyclic)
    return replace(v, removed=removed, out_of_reach=(ROUTH_NOTE,))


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

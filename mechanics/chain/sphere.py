"""A sphere hinged at its centre: the chain one body shorter, the sphere's mass a point at its hinge.

Let body j of a spatial chain be a sphere (inertia A I, no products) whose hinge points are all its centre. The
gravity-gradient torque on it vanishes (its potential term is the constant (3 w0^2 / 2) A tr I... of any orientation)
and every hinge force passes through its centre, so no torque acts on it: it turns freely about every axis, and its
orientation enters neither the others' equations nor V (SPEC.md's V: the body's term is tr(R J R^T) in it). Its
mass acts only through its centre, which is the hinge point of its neighbour k (body j - 1, or body 2 when the sphere
is first): the rest of the chain moves as the chain without body j in which body k carries a point mass m_j at that
hinge point h (mechanics.chain.centred.without_body, which does the same for any body hinged at its centre). The
sphere's own A I is not added: it turns apart from body k.

So every equilibrium of the chain is an equilibrium of the shorter chain with the sphere in any orientation: a
family of dimension 3 (more with the shorter chain's own families), listed by one member, the sphere's axes along
the orbital frame's. Its verdict is the shorter chain's: the sphere's three rotations are cyclic and decouple (its
angular momentum is conserved apart from the rest), which is the families' rule elsewhere (the free turns
Routh-reduced, mechanics.core.verdicts.families).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from groebner import CertifiedPoint, Component
from mechanics.chain.centred import without_body
from mechanics.chain.families import chain_family_judgements
from mechanics.chain.model import (
    ChainBody,
    ChainEquilibria,
    ChainModel,
    at_centre,
    chain_system,
    equilibrium_of,
)
from mechanics.chain.stability import chain_verdicts
from mechanics.chain.symmetry import sign_symmetries
from mechanics.core.verdicts.families import FamilyJudgement

Solver = Callable[[ChainModel, Callable[[float], None] | None], ChainEquilibria]


EYE = tuple(float(v) for v in np.eye(3).ravel())
"""The sphere's member: its axes along the orbital frame's (rows X, Y, Z; its unknowns are rows 2 and 3, EYE[3:])."""


def is_centre_sphere(body: ChainBody) -> bool:
    """An isotropic tensor (A = B = C, no products) and every hinge point at the centre."""
    J = body.inertia
    isotropic = all(J[a][b] == (J[0][0] if a == b else 0) for a in range(3) for b in range(3))
    hinges = [h for h in (body.prev, body.next) if h is not None]
    return isotropic and bool(hinges) and all(at_centre(h) for h in hinges)


def centre_sphere(model: ChainModel) -> int | None:
    """The first body of a spatial chain of two or more that is a sphere hinged at its centre (`is_centre_sphere`)."""
    if model.planar or model.n < 2:
        return None
    return next((j for j, b in enumerate(model.bodies) if is_centre_sphere(b)), None)


def _with_sphere(values: tuple, j: int, rows: tuple) -> tuple:
    """The shorter chain's unknowns (six per body) with the sphere's six inserted at body j."""
    return values[: 6 * j] + rows + values[6 * j :]


def _point(p: CertifiedPoint, j: int) -> CertifiedPoint:
    """A certified point of the shorter chain as one of the chain's: the sphere's rows exact (radius 0)."""
    return CertifiedPoint(
        midpoint=_with_sphere(tuple(p.midpoint), j, tuple(complex(v) for v in EYE[3:])),
        radius=_with_sphere(tuple(p.radius), j, (0.0,) * 6),
        real=p.real,
    )


def _member(sample: tuple[float, ...] | None, j: int) -> tuple[float, ...] | None:
    """A family's member (nine numbers per body) with the sphere's identity inserted at body j."""
    return None if sample is None else sample[: 9 * j] + EYE + sample[9 * j :]


def sphere_note(j: int, n: int) -> str:
    """What the answer says of the sphere j of a chain of n bodies, and of the numbering in the notes after it."""
    renumbered = (
        f"; the notes after this one number that chain's bodies: its body k is this chain's body k + 1 from "
        f"body {j + 1} on"
        if j < n - 1
        else ""
    )
    return (
        f"body {j + 1} is a sphere hinged at its centre: no torque acts on it (gravity gradient on an isotropic "
        "body, hinge forces through its centre), so it turns freely about every axis and every equilibrium lies on "
        f"a family of dimension 3 or more; the chain was solved without it, its mass a point at the hinge it sits "
        f"on (mechanics.chain.sphere), and each family is listed by one member, body {j + 1}'s axes along the "
        f"orbital frame's; verdicts are those of that chain (the sphere's rotations cyclic, decoupled){renumbered}"
    )


def solve_with_sphere(
    model: ChainModel, solve: Solver, progress: Callable[[float], None] | None = None
) -> ChainEquilibria:
    """Every equilibrium of a chain with a sphere hinged at its centre, from `solve` (the chains' entry point,
    mechanics.chain.solve.solve_chain) applied to the chain without it (module docstring)."""
    j = centre_sphere(model)
    assert j is not None
    rest = solve(without_body(model, j), progress)
    system = chain_system(model)
    free = f"every orientation of body {j + 1} (a sphere hinged at its centre)"
    members = [equilibrium_of(model, _point(e.point, j)) for e in rest.equilibria]
    their_members = [equilibrium_of(model, _point(e.point, j)) for e in rest.family_members]
    families = [
        Component(
            dimension=3,
            equations=(f"{free}; the other bodies as in the member given",),
            real_sample=tuple(float(v) for R in e.matrices for v in np.asarray(R).ravel()),
        )
        for e in members
    ] + [
        Component(
            dimension=f.dimension + 3,
            equations=(*f.equations, free),
            zero_variables=f.zero_variables,
            real_sample=_member(f.real_sample, j),
        )
        for f in rest.families
    ]

    def judged_families() -> list[FamilyJudgement]:
        own = [FamilyJudgement(tuple(e.matrices), v) for e, v in zip(members, chain_verdicts(rest))]
        theirs = [
            FamilyJudgement(
                None if f.member is None else tuple(f.member[:j]) + (np.eye(3),) + tuple(f.member[j:]),
                f.verdict,
            )
            for f in chain_family_judgements(rest)
        ]
        return own + theirs

    notes = [sphere_note(j, model.n), *rest.notes]
    if not (rest.complete or rest.isolated_complete):
        notes.append("the chain without the sphere is not proven complete: some families may be missing")
    return replace(  # the count, the engine and its completeness record are the shorter chain's
        rest,
        model=model,
        system=system,
        equilibria=(),
        complete=False,
        degree=None,
        families=tuple(families),
        symmetries=sign_symmetries(system),
        notes=tuple(notes),
        isolated_complete=True,
        family_members=(*members, *their_members),
        judged=lambda: [],
        judged_families=judged_families,
        in_slice=0,
    )

"""The rigid-body pipeline (the classical baseline): solve, judge each equilibrium, answer. No web framework."""

from __future__ import annotations

import time

from mechanics.core.geometry.parameters import Inertia
from mechanics.rigid_body.equilibria import VARIABLES, solve_rigid_body
from mechanics.rigid_body.families import rigid_body_family_judgements
from mechanics.rigid_body.verdicts import SCOPE, rigid_body_verdicts
from schemas.rigid_body import RigidBodyEquilibriumOut, RigidBodyRequest, RigidBodyResponse
from service import presenters as P
from service.budget import Budget
from service.progress import current_progress

Request = RigidBodyRequest
"""The request this pipeline answers."""


def answer(req: RigidBodyRequest, budget: Budget | None = None) -> RigidBodyResponse:
    """Every equilibrium of one rigid body with its verdict (24 for distinct moments; no budget: always quick)."""
    start = time.perf_counter()
    inertia = Inertia(req.inertia.A, req.inertia.B, req.inertia.C)
    result = solve_rigid_body(inertia, progress=current_progress())
    verdicts = P.stabilities(rigid_body_verdicts(inertia, result), SCOPE)
    items = [
        RigidBodyEquilibriumOut.model_validate(
            {
                "direction_cosines": {"body1": P.matrix(e.R)},
                "radius": {"body1": P.matrix(e.radius)},
                "exact_zeros": [VARIABLES[i] for i in e.point.zeros],
                "angles": {"body1": P.angles_fields(e.angles)},
                "quaternion": {"body1": P.quaternion_out(e.R)},
                "alignment": P.alignment_fields(e.alignment),
                "stability": v,
            }
        )
        for e, v in zip(result.equilibria, verdicts)
    ]
    listed = P.chosen(items, req.select)
    return RigidBodyResponse(
        parameters={"A": str(inertia.A), "B": str(inertia.B), "C": str(inertia.C)},
        equilibria=listed,
        **P.solution_fields(
            result, SCOPE, len(items), len(listed), req.select, rigid_body_family_judgements(inertia, result)
        ),
        seconds=round(time.perf_counter() - start, 3),
    )

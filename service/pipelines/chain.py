"""The chain pipeline: the request checked against the budget of the engine its structure calls for, solved, judged,
answered (POST /v1/chain/equilibria). Free of the web framework, so that the CLI (`orbeq call`) runs it as the route
does.
"""

from __future__ import annotations

import math
import time

import numpy as np

from homotopy.paths import stage
from mechanics.chain.engines import engine_for
from mechanics.chain.families import chain_family_judgements, family_scope
from mechanics.chain.model import ChainEquilibria, ChainModel
from mechanics.chain.solve import solve_chain
from mechanics.chain.stability import verdict_scope, verdicts_with_in_plane
from mechanics.core.geometry import feasibility as F
from mechanics.core.verdicts.families import FamilyJudgement
from schemas.chain import (
    ChainEquilibriumOut,
    ChainFamilyOut,
    ChainRequest,
    ChainResponse,
    SymmetriesOut,
    has_equivalent_box,
)
from schemas.common import ShapeOut
from service import presenters as P
from service.budget import Budget
from service.cost import chain_request_estimate
from service.inputs import chain_model
from service.jobs.limits import out_of_reach
from service.progress import Progress, current_progress

Request = ChainRequest
"""The request this pipeline answers."""

ANSWER_OPTIONS = {"select", "feasible_only"}
"""Request fields that choose what the answer lists, not what is solved: not part of `input`."""


def shapes_of(req: ChainRequest) -> list[tuple[F.Shape | None, ShapeOut, np.ndarray]]:
    """Each body's shape (given, or the equivalent box of its principal moments), how the answer reports it, and
    the frame of the shape's axes in the body's (the identity, or the principal axes of a full inertia tensor)."""
    out: list[tuple[F.Shape | None, ShapeOut, np.ndarray]] = []
    for b in req.bodies:
        if b.inertia is not None or b.shape is not None:
            i = b.inertia
            moments = (i.A, i.B, i.C) if i is not None else (0, 0, 0)
            out.append((*P.shape_of(b.shape, b.mass, *moments), np.eye(3)))
            continue
        if not has_equivalent_box(b.tensor()):
            out.append((None, ShapeOut(kind=None, note=P.NO_BOX), np.eye(3)))
            continue
        J = np.array([[float(v) for v in row] for row in b.tensor()], dtype=np.float64)
        w, axes = np.linalg.eigh(J)
        if np.linalg.det(axes) < 0:
            axes[:, 2] = -axes[:, 2]
        out.append((*P.shape_of(None, float(b.mass), w[0], w[1], w[2], principal_axes=axes), axes))
    return out


def _floats(v) -> list[float] | None:
    return None if v is None else [float(x) for x in v]


def feasible_of(
    req: ChainRequest, shapes: list[tuple[F.Shape | None, ShapeOut, np.ndarray]], equilibria
) -> list[bool | None]:
    """`feasible` of each equilibrium: every pair of bodies, placed by the hinge points from the first body on."""
    shape_list = [s for s, _, _ in shapes if s is not None]
    if len(shape_list) < len(shapes):
        return [None] * len(equilibria)
    prev = [_floats(b.prev) for b in req.bodies]
    nxt = [_floats(b.next) for b in req.bodies]
    frames = [E for _, _, E in shapes]
    return [F.feasible(F.chain_placed(shape_list, frames, e.matrices, prev, nxt)) for e in equilibria]


def family_of(c, model: ChainModel, judgement: FamilyJudgement | None = None) -> ChainFamilyOut:
    """A family as the answer gives it: its member (9 numbers per body, rows X, Y, Z) also as matrices, its verdict."""
    n = model.n
    out = P.family_out(c, family_scope(model), judgement)
    member = out.member
    mats = None
    if member is not None and len(member) == 9 * n:
        mats = [np.asarray(member[9 * i : 9 * i + 9], float).reshape(3, 3).tolist() for i in range(n)]
    return ChainFamilyOut(**out.model_dump(), direction_cosines=mats)


SOLVE_SHARE = 0.5
"""The part of a chain answer's progress that is its solve; the judging is the rest (a third to two thirds of the
answer's time: four free bodies 4.5 s of solve and 12 s of verdicts, a spatial chain of three 2 s and 4 s, a
two-body chain 0.2 s and 0.1 s). Before session 27 the judging reported nothing: a job stood at 99 % for 12 s."""


def response_of(
    req: ChainRequest, result: ChainEquilibria, seconds: float, progress: Progress | None = None
) -> ChainResponse:
    """The answer to `req`: every equilibrium and family judged (`progress` told the fraction judged, the equilibria's
    orbits and the families' members in proportion), presented."""
    model = result.model
    eqs = result.equilibria
    orbits = len({e.orbit for e in eqs if e.orbit >= 0}) + sum(1 for e in eqs if e.orbit < 0)
    share = orbits / max(1, orbits + len(result.family_members))
    judged, beside = verdicts_with_in_plane(result, stage(progress, 0.0, share))
    verdicts = P.stabilities(judged, verdict_scope(model))
    in_plane = P.stabilities(beside, verdict_scope(model, spatial=False)) if beside is not None else None
    shapes = shapes_of(req)
    feasible = feasible_of(req, shapes, eqs)
    names = result.system.variables
    items = [
        ChainEquilibriumOut.model_validate(
            {
                "direction_cosines": [P.matrix(R) for R in e.matrices],
                "radius": [P.matrix(r) for r in e.radii],
                "exact_zeros": [names[i] for i in e.point.zeros],
                "quaternion": [P.quaternion_out(R) for R in e.matrices],
                "alignment": P.alignment_fields(e.alignment),
                "pitch": [math.atan2(R[0, 2], R[0, 0]) for R in e.matrices] if model.planar else None,
                "stability": v,
                "in_plane_stability": in_plane[k] if in_plane is not None else None,
                "feasible": f,
            }
        )
        for k, (e, v, f) in enumerate(zip(eqs, verdicts, feasible))
    ]
    listed = P.chosen(items, req.select, req.feasible_only)
    sym = result.symmetries
    fields = P.solution_fields(result, family_scope(model), len(items), len(listed), req.select)
    family_judgements = chain_family_judgements(result, stage(progress, share, 1.0))
    fields["families"] = [
        family_of(f, model, j) for f, j in zip(result.families, family_judgements, strict=True)
    ]
    return ChainResponse(
        bodies=model.n,
        planar=model.planar,
        unknowns=list(names),
        input=req.model_dump(mode="json", exclude_none=True, exclude=ANSWER_OPTIONS),
        feasibility=P.feasibility_out([o for _, o, _ in shapes], feasible, req.feasible_only),
        equilibria=listed,
        symmetries=SymmetriesOut(
            order=sym.order,
            generators=[sym.negated(g) for g in sym.generators],
            orbital_rotations=[sym.negated(g) for g in sym.orbital],
        ),
        **fields,
        seconds=round(seconds, 3),
    )


def answer(req: ChainRequest, budget: Budget) -> ChainResponse:
    """The answer of /v1/chain/equilibria: the budget checked against the chain's estimate on this machine (the
    gate's, `service.cost.chain_request_estimate`: the engine's cost, its numbers' size, the calibration), then one
    solve. A chain no engine reaches is refused even without a budget (`orbeq call`): there is nothing to run."""
    model = chain_model(req)
    estimate = chain_request_estimate(req)
    if math.isinf(estimate.seconds) and (not budget.unlimited or engine_for(model) == "none"):
        raise out_of_reach(estimate)  # 413 without a job to submit: a job would be refused the same way
    budget.require(estimate.seconds, estimate.what)
    progress = current_progress()
    start = time.perf_counter()
    result = solve_chain(model, progress=stage(progress, 0.0, SOLVE_SHARE))
    return response_of(req, result, time.perf_counter() - start, stage(progress, SOLVE_SHARE, 1.0))

"""POST /v1/chain/equilibria and /figure: every equilibrium of any chain of hinged bodies (SPEC.md, "Model: any
chain"), and the same drawn as hinged boxes (SVG)."""

from __future__ import annotations

import math
import time

import numpy as np
from fastapi import APIRouter, Depends
from fastapi.responses import Response

from mechanics.chain.cost import chain_cost
from mechanics.chain.families import chain_family_judgements
from mechanics.chain.figure import ChainGeometry, chain_panel, principal_box
from mechanics.chain.model import ChainBody, ChainEquilibria, ChainModel, solve_chain
from mechanics.chain.stability import chain_verdicts
from mechanics.core import feasibility as F
from mechanics.core.families import FamilyJudgement
from mechanics.core.orientation import angles
from mechanics.drawing.spatial import VERDICT_TEXT, angles_text, chosen, member_panels, render_spatial_svg
from schemas.chain import (
    ChainEquilibriumOut,
    ChainFamilyOut,
    ChainFigureRequest,
    ChainRequest,
    ChainResponse,
    SymmetriesOut,
    has_equivalent_box,
)
from schemas.common import ShapeOut
from schemas.figures import equilibria_request
from service import presenters as P
from service.budget import Budget, UseAJob
from service.deps import StoredJson, stored_json, sync_budget
from service.progress import current_progress

router = APIRouter(prefix="/v1/chain", tags=["chain"])


ANSWER_OPTIONS = {"select", "feasible_only"}
"""Request fields that choose what the answer lists, not what is solved: not part of `input`."""


def model_of(req: ChainRequest) -> ChainModel:
    """The request as the library's exact description."""
    return ChainModel(
        tuple(
            ChainBody(
                mass=b.mass,
                inertia=b.tensor(),
                prev=tuple(b.prev) if b.prev is not None else None,
                next=tuple(b.next) if b.next is not None else None,
            )
            for b in req.bodies
        ),
        planar=req.planar,
    )


def shapes_of(req: ChainRequest) -> list[tuple[F.Shape | None, object, np.ndarray]]:
    """Each body's shape (given, or the equivalent box of its principal moments), how the answer reports it, and
    the frame of the shape's axes in the body's (the identity, or the principal axes of a full inertia tensor)."""
    out = []
    for b in req.bodies:
        if b.inertia is not None or b.shape is not None:
            i = b.inertia
            moments = (i.A, i.B, i.C) if i is not None else (0, 0, 0)
            out.append((*P.shape_of(b.shape, b.mass, *moments), np.eye(3)))
            continue
        if not has_equivalent_box(b.tensor()):
            out.append((None, ShapeOut(kind=None, note=P.NO_BOX), np.eye(3)))
            continue
        J = np.array([[float(v) for v in row] for row in b.inertia_tensor], float)
        moments, axes = np.linalg.eigh(J)
        if np.linalg.det(axes) < 0:
            axes[:, 2] = -axes[:, 2]
        out.append((*P.shape_of(None, float(b.mass), *moments, principal_axes=axes), axes))
    return out


def feasible_of(req: ChainRequest, shapes, equilibria) -> list[bool | None]:
    """`feasible` of each equilibrium: every pair of bodies, placed by the hinge points from the first body on."""
    if any(s is None for s, _, _ in shapes):
        return [None] * len(equilibria)
    prev = [b.prev for b in req.bodies]
    nxt = [b.next for b in req.bodies]
    shape_list, frames = [s for s, _, _ in shapes], [E for _, _, E in shapes]
    return [F.feasible(F.chain_placed(shape_list, frames, e.matrices, prev, nxt)) for e in equilibria]


def family_of(c, n: int, judgement: FamilyJudgement | None = None) -> ChainFamilyOut:
    """A family as the answer gives it: its member (9 numbers per body, rows X, Y, Z) also as matrices, its verdict."""
    out = P.family_out(c, judgement)
    member = c.real_sample
    mats = None
    if member is not None and len(member) == 9 * n:
        mats = [np.asarray(member[9 * i : 9 * i + 9], float).reshape(3, 3).tolist() for i in range(n)]
    return ChainFamilyOut(**out.model_dump(), direction_cosines=mats)


def response_of(req: ChainRequest, result: ChainEquilibria, seconds: float) -> ChainResponse:
    model = result.model
    eqs = result.equilibria
    verdicts = P.stabilities(chain_verdicts(result))
    shapes = shapes_of(req)
    feasible = feasible_of(req, shapes, eqs)
    names = result.system.variables
    items = [
        ChainEquilibriumOut(
            direction_cosines=[P.matrix(R) for R in e.matrices],
            radius=[P.matrix(r) for r in e.radii],
            exact_zeros=[names[i] for i in e.point.zeros],
            quaternion=[P.quaternion_out(R) for R in e.matrices],
            alignment=P.alignment_out(e.alignment),
            pitch=[math.atan2(R[0, 2], R[0, 0]) for R in e.matrices] if model.planar else None,
            stability=v,
            feasible=f,
        )
        for e, v, f in zip(eqs, verdicts, feasible)
    ]
    listed = P.chosen(items, req.select, req.feasible_only)
    sym = result.symmetries
    fields = P.solution_fields(result, len(items), len(listed), req.select)
    judged = chain_family_judgements(result)
    fields["families"] = [family_of(f, model.n, j) for f, j in zip(result.families, judged, strict=True)]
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


@router.post(
    "/equilibria",
    response_model=ChainResponse,
    summary="Every equilibrium of a chain of 1-6 hinged bodies, certified, with verdicts",
    responses={413: {"description": "A chain whose solve does not fit the synchronous budget: use /v1/jobs"}},
)
def equilibria(req: ChainRequest, budget: Budget = Depends(sync_budget)) -> ChainResponse:
    """Every real equilibrium of a chain of 1..6 hinged bodies, certified, with completeness proven when it holds.

    Bodies in chain order; `prev`/`next` are the hinge points shared with the neighbours, from the body's centre of
    mass in its own axes (the first body has no `prev`, the last no `next`). Answer matrices: rows X (velocity),
    Y (orbit normal), Z (radius vector); columns the body's x, y, z. Example (two rods end to end, planar): the
    README section "Chains of hinged bodies" checks its answer by hand. Planar chains of up to 5 bodies and the
    seed-001 geometry answer at once; spatial chains of three or more bodies are out of the synchronous budget (413).
    """
    return answer(req, budget)


def answer(req: ChainRequest, budget: Budget) -> ChainResponse:
    """The answer of /v1/chain/equilibria: the budget checked against the chain's cost, then one solve."""
    model = model_of(req)
    cost = chain_cost(model)
    if math.isinf(cost.seconds) and not budget.unlimited:
        raise UseAJob(
            f"{cost.case} is out of reach of a synchronous answer (no measured solve of this size has finished)",
            None,
            budget.seconds,
        )
    budget.require(cost.seconds, cost.case)
    start = time.perf_counter()
    result = solve_chain(model, progress=current_progress())
    return response_of(req, result, time.perf_counter() - start)


# ---------------------------------------------------------------------------------------------------------------
# POST /v1/chain/figure

EQUILIBRIA_PATH = "/v1/chain/equilibria"

TENSOR_NOTE = (
    "bodies given by a full inertia tensor are drawn along its principal axes (the axes drawn are those)"
)


def geometry_of(req: ChainRequest) -> ChainGeometry:
    """Each body's mass, hinge points, and box: its given box, else the equivalent box of its inertia."""
    halves, frames = [], []
    for b in req.bodies:
        if b.shape is not None and b.shape.box is not None:
            halves.append(tuple(float(v) / 2 for v in b.shape.box))
            frames.append(np.eye(3))
            continue
        half, frame = principal_box(float(b.mass), [[float(v) for v in row] for row in b.tensor()])
        halves.append(half)
        frames.append(frame)
    vec = lambda v: None if v is None else tuple(float(x) for x in v)  # noqa: E731
    return ChainGeometry(
        tuple(float(b.mass) for b in req.bodies),
        tuple(vec(b.prev) for b in req.bodies),
        tuple(vec(b.next) for b in req.bodies),
        tuple(halves),  # type: ignore[arg-type]
        tuple(frames),
    )


def figure_answer(req: ChainRequest, budget: Budget, stored: StoredJson) -> ChainResponse:
    """The JSON answer to `req`: the stored one when the store holds it, else the same solve as the route's."""
    text = stored(EQUILIBRIA_PATH, req.model_dump(mode="json", exclude_none=True))
    if text is not None:
        return ChainResponse.model_validate_json(text)
    return answer(req, budget)


def caption_of(e: ChainEquilibriumOut, planar: bool) -> tuple[str, ...]:
    """Pitch angles of a planar chain; pitch, yaw, roll (1.1) per body of up to three spatial bodies."""
    if planar and e.pitch is not None:
        return ("pitch " + ", ".join(f"{round(math.degrees(a), 1) + 0.0:.1f}\u00b0" for a in e.pitch),)
    if len(e.direction_cosines) > 3:
        return ("the matrices are in the JSON answer",)
    out = []
    for i, R in enumerate(e.direction_cosines, 1):
        a = angles(np.asarray(R, float))
        out.append(f"{i}: {angles_text({'pitch': a.pitch, 'yaw': a.yaw, 'roll': a.roll})}")
    return tuple(out)


def figure_of(result: ChainResponse, g: ChainGeometry, opts: ChainFigureRequest) -> str:
    """The SVG page of a chain answer: the chosen equilibria (and family members), at most max_panels panels."""
    eqs = result.equilibria
    panels = []
    for k in chosen([e.stability.verdict for e in eqs], opts.which):
        e = eqs[k]
        v = e.stability.verdict
        case = e.alignment.case
        label = f"case {case}" if case[:1].isdigit() else case
        panels.append(
            chain_panel(
                g,
                [np.asarray(R, float) for R in e.direction_cosines],
                f"{VERDICT_TEXT[v]} \u00b7 {label}",
                caption_of(e, result.planar),
                refs=(f"equilibria/{k}",),
                key=(v,),
            )
        )
    notes = [TENSOR_NOTE] if any(b.inertia_tensor is not None for b in opts.bodies) else []
    if opts.families and result.families:
        drawn, missing = member_panels(
            result.families,
            g.n,
            lambda mats, title, caption, refs: chain_panel(
                g, mats, title, caption, refs=refs, key=("family",), family=True
            ),
        )
        panels += drawn
        if missing:
            notes.append(f"{missing} families are not drawn (the answer gives no member); see 'families'")
    if not result.complete and result.isolated_complete and result.families and result.count == 0:
        notes.append(
            "no equilibrium is isolated (proven): each lies on a family; see the JSON answer's notes"
        )
    elif not result.complete:
        notes.append("completeness is not proven for this input: see the JSON answer's notes")
    n_stable = sum(e.stability.verdict == "stable" for e in eqs)
    shown = sum(not p.family for p in panels)
    kind = "planar chain" if result.planar else "chain"
    title = (
        f"A {kind} of {result.bodies} hinged bodies: {result.count} equilibria, {n_stable} stable; "
        f"{shown} drawn (which: {opts.which})"
    )
    return render_spatial_svg(
        panels, opts.columns, title=title, notes=notes, merge=opts.merge, max_panels=opts.max_panels
    )


@router.post(
    "/figure",
    response_class=Response,
    summary="A chain's equilibria drawn as hinged boxes projected on the orbital plane (SVG)",
    responses={
        200: {"content": {"image/svg+xml": {}}, "description": "an SVG document"},
        413: {"description": "A chain whose solve does not fit the synchronous budget: use /v1/jobs"},
    },
)
def figure(
    req: ChainFigureRequest,
    budget: Budget = Depends(sync_budget),
    stored: StoredJson = Depends(stored_json),
) -> Response:
    """Each body's equivalent box at its centre, its arms to the hinges (rings), X (velocity) right, Z up.

    The same request as /v1/chain/equilibria plus the drawing options, and the same budget (413: use /v1/jobs);
    one panel per equilibrium chosen by `which` (merged when they draw the same), verdicts in the titles. The JSON
    answer is taken from the stored answers when it is there, so redrawing does not solve again.
    """
    base = equilibria_request(req, ChainRequest)
    return Response(
        content=figure_of(figure_answer(base, budget, stored), geometry_of(base), req),
        media_type="image/svg+xml",
    )

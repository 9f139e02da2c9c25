"""POST /v1/chain/equilibria and /figure: every equilibrium of any chain of hinged bodies (SPEC.md, "Model: any
chain"), and the same drawn as hinged boxes (SVG). The answer is the chain pipeline's (service.pipelines.chain)."""

from __future__ import annotations

import math

import numpy as np
from fastapi import APIRouter, Depends
from fastapi.responses import Response

from mechanics.chain.figure import ChainGeometry, chain_panel, principal_box
from mechanics.core.geometry.orientation import angles
from mechanics.drawing.spatial import (
    VERDICT_TEXT,
    Vector,
    angles_text,
    chosen,
    member_panels,
    render_spatial_svg,
)
from schemas.chain import (
    ChainEquilibriumOut,
    ChainFigureRequest,
    ChainRequest,
    ChainResponse,
)
from schemas.figures import equilibria_request
from service.budget import Budget
from service.deps import StoredJson, stored_json, sync_budget
from service.inputs import vector3
from service.pipelines.chain import answer

router = APIRouter(prefix="/v1/chain", tags=["chain"])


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
    docs/models.md, section "Chains of hinged bodies", checks its answer by hand. Each chain goes to the engine its structure
    calls for: seed 001's geometry to the exact two-body engine, general position to certified homotopy continuation
    (planar chains proven complete by Bezout's count; spatial ones certified, completeness as evidence), chains of
    three spatial bodies to /v1/jobs (413).
    """
    return answer(req, budget)


# ---------------------------------------------------------------------------------------------------------------
# POST /v1/chain/figure

EQUILIBRIA_PATH = "/v1/chain/equilibria"

TENSOR_NOTE = (
    "bodies given by a full inertia tensor are drawn along its principal axes (the axes drawn are those)"
)


def geometry_of(req: ChainRequest) -> ChainGeometry:
    """Each body's mass, hinge points, and box: its given box, else the equivalent box of its inertia."""
    halves: list[Vector] = []
    frames = []
    for b in req.bodies:
        if b.shape is not None and b.shape.box is not None:
            halves.append(vector3([float(v) / 2 for v in b.shape.box]))
            frames.append(np.eye(3))
            continue
        half, frame = principal_box(float(b.mass), [[float(v) for v in row] for row in b.tensor()])
        halves.append(half)
        frames.append(frame)
    return ChainGeometry(
        tuple(float(b.mass) for b in req.bodies),
        tuple(None if b.prev is None else vector3(b.prev) for b in req.bodies),
        tuple(None if b.next is None else vector3(b.next) for b in req.bodies),
        tuple(halves),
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

"""POST /v1/rigid-body/figure: the equilibria of /v1/rigid-body/equilibria drawn as boxes on the orbital plane (SVG)."""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.responses import Response

from mechanics.drawing.spatial import (
    VERDICT_TEXT,
    SpatialPanel,
    Vector,
    angles_text,
    box_half_sizes,
    chosen,
    member_panels,
    render_spatial_svg,
    rigid_body_panel,
)
from schemas.figures import RigidBodyFigureRequest, equilibria_request
from schemas.rigid_body import RigidBodyRequest, RigidBodyResponse
from service.inputs import matrix3
from service.pipelines.rigid_body import answer as rigid_body_answer

router = APIRouter(prefix="/v1/rigid-body", tags=["rigid body"])

UNIT_MASS_NOTE = (
    "the request has no mass: the box has unit mass and the moments given (only its proportions matter)"
)


def axes_text(pairs: list[str]) -> str:
    """'X||z' pairs as 'z || X, ...', in body-axis order."""
    flipped = sorted(p.split("||")[::-1] for p in pairs)
    return ", ".join(f"{b} || {o}" for b, o in flipped) or "no axis aligned"


def rule_text(rule: str, limit: int = 46) -> str:
    """The verdict's rule by its name (the words before its colon), to fit under a panel."""
    name = rule.split(":", 1)[0].strip()
    text = f"verdict by: {name}"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def equilibrium_panels(answer: RigidBodyResponse, half: Vector, which: str) -> list[SpatialPanel]:
    """One panel per chosen equilibrium of the JSON answer, the most stable first; the verdict keys the merge."""
    verdicts = [e.stability.verdict for e in answer.equilibria]
    panels = []
    for k in chosen(verdicts, which):
        e = answer.equilibria[k]
        v = e.stability.verdict
        panels.append(
            rigid_body_panel(
                matrix3(e.direction_cosines.body1),
                half,
                f"{VERDICT_TEXT[v]} \u00b7 {axes_text(e.alignment.axes.get('body1', []))}",
                (angles_text(e.angles["body1"].model_dump()), rule_text(e.stability.rule)),
                refs=(f"equilibria/{k}",),
                key=(v,),
            )
        )
    return panels


def family_panels(answer: RigidBodyResponse, half: Vector) -> tuple[list[SpatialPanel], int]:
    """A panel for each family whose answer gives a member; and how many families have none."""
    return member_panels(
        answer.families,
        1,
        lambda mats, title, caption, refs: rigid_body_panel(
            mats[0], half, title, caption, refs=refs, key=("family",), family=True
        ),
    )


def figure_svg(req: RigidBodyFigureRequest) -> str:
    """The SVG page of the rigid body's equilibria, exactly those of the JSON answer to the same request."""
    answer = rigid_body_answer(equilibria_request(req, RigidBodyRequest))
    i = req.inertia
    half = box_half_sizes(1.0, float(i.A), float(i.B), float(i.C))
    panels = equilibrium_panels(answer, half, req.which)
    notes = [UNIT_MASS_NOTE]
    if req.families and answer.families:
        drawn, missing = family_panels(answer, half)
        panels += drawn
        if missing:
            notes.append(
                f"{missing} families of equilibria (equal moments) are not drawn: the answer gives no member; see 'families'"
            )
    if not answer.complete:
        notes.append("completeness is not proven for this input: see the JSON answer's notes")
    n_stable = sum(e.stability.verdict == "stable" for e in answer.equilibria)
    shown = sum(p.family is False for p in panels)
    title = (
        f"Rigid body A = {i.A}, B = {i.B}, C = {i.C}: {answer.count} equilibria, {n_stable} stable; "
        f"{shown} drawn (which: {req.which})"
    )
    return render_spatial_svg(
        panels, req.columns, title=title, notes=notes, merge=req.merge, max_panels=req.max_panels
    )


@router.post(
    "/figure",
    response_class=Response,
    summary="The equilibria drawn as boxes projected on the orbital plane (SVG)",
    responses={200: {"content": {"image/svg+xml": {}}, "description": "an SVG document"}},
)
def figure(req: RigidBodyFigureRequest) -> Response:
    """The body's equivalent box at each equilibrium, X (velocity) right and Z (radius vector) up, verdicts in the titles."""
    return Response(content=figure_svg(req), media_type="image/svg+xml")

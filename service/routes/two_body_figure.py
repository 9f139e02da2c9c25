"""POST /v1/two-body/figure: the equilibria of /v1/two-body/equilibria drawn as two hinged boxes (SVG)."""

from __future__ import annotations

from dataclasses import dataclass

from fastapi import APIRouter, Depends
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
    two_body_panel,
)
from schemas.figures import TwoBodyFigureRequest, equilibria_request
from schemas.two_body import TwoBodyBodyIn, TwoBodyRequest, TwoBodyResponse
from service.budget import Budget
from service.deps import StoredJson, stored_json, sync_budget
from service.inputs import matrix3
from service.pipelines.two_body import answer

router = APIRouter(prefix="/v1/two-body", tags=["two-body"])

DIMENSIONLESS_NOTE = (
    "dimensionless input has no geometry: both bodies are drawn as equal unit cubes with their hinges at "
    "distance 1 on their x-axes (a1 = 1, a2 = sign K); the orientations are exact"
)


@dataclass(frozen=True)
class Geometry:
    """What the drawing needs beyond the orientations: box half sizes, hinge offsets a_i, masses."""

    halves: tuple[Vector, Vector]
    hinges: tuple[float, float]
    masses: tuple[float, float]
    notes: tuple[str, ...] = ()


def _half(b: TwoBodyBodyIn) -> Vector:
    """Half sizes of a body's equivalent box (its mass and principal moments)."""
    return box_half_sizes(float(b.mass), float(b.inertia.A), float(b.inertia.B), float(b.inertia.C))


def geometry_of(req: TwoBodyRequest) -> Geometry:
    """Physical input: each body's equivalent box and its hinge; dimensionless input: unit cubes, hinges at 1."""
    if req.dimensionless is not None:
        cube = (0.5, 0.5, 0.5)
        return Geometry(
            (cube, cube), (1.0, float(req.dimensionless.coupling_sign)), (1.0, 1.0), (DIMENSIONLESS_NOTE,)
        )
    bodies = req.bodies()
    if bodies is None:
        raise ValueError("physical input needs both body1 and body2")
    b1, b2 = bodies
    return Geometry(
        (_half(b1), _half(b2)), (float(b1.hinge), float(b2.hinge)), (float(b1.mass), float(b2.mass))
    )


EQUILIBRIA_PATH = "/v1/two-body/equilibria"


def answer_of(req: TwoBodyRequest, budget: Budget, stored: StoredJson) -> TwoBodyResponse:
    """The JSON answer of /v1/two-body/equilibria to `req`: the stored one when the store holds it (so redrawing
    with other options does not solve again), else the same pipeline as that route."""
    text = stored(EQUILIBRIA_PATH, req.model_dump(mode="json", exclude_none=True))
    if text is not None:
        return TwoBodyResponse.model_validate_json(text)
    return answer(req, budget)


def angle_lines(e) -> tuple[str, str]:
    first, second = (f"{i}: {angles_text(e.angles[f'body{i}'].model_dump())}" for i in (1, 2))
    return first, second


def equilibrium_panels(answer: TwoBodyResponse, g: Geometry, which: str) -> list[SpatialPanel]:
    """One panel per chosen equilibrium of the JSON answer, the most stable first; the verdict keys the merge."""
    verdicts = [e.stability.verdict for e in answer.equilibria]
    panels = []
    for k in chosen(verdicts, which):
        e = answer.equilibria[k]
        v = e.stability.verdict
        case = e.alignment.case
        label = f"case {case}" if case[0].isdigit() else case
        panels.append(
            two_body_panel(
                matrix3(e.direction_cosines.body1),
                matrix3(e.direction_cosines.body2),
                g.halves,
                g.hinges,
                g.masses,
                f"{VERDICT_TEXT[v]} \u00b7 {label}",
                angle_lines(e),
                refs=(f"equilibria/{k}",),
                key=(v,),
            )
        )
    return panels


def family_panels(answer: TwoBodyResponse, g: Geometry) -> tuple[list[SpatialPanel], int]:
    """A panel for each family whose answer gives a member; and how many families have none."""
    return member_panels(
        answer.families,
        2,
        lambda mats, title, caption, refs: two_body_panel(
            mats[0],
            mats[1],
            g.halves,
            g.hinges,
            g.masses,
            title,
            caption,
            refs=refs,
            key=("family",),
            family=True,
        ),
    )


def figure_of(answer: TwoBodyResponse, g: Geometry, opts: TwoBodyFigureRequest) -> str:
    """The SVG page of a two-body answer: the chosen equilibria (and family members), at most max_panels panels."""
    panels = equilibrium_panels(answer, g, opts.which)
    notes = list(g.notes)
    if opts.families and answer.families:
        drawn, missing = family_panels(answer, g)
        panels += drawn
        if missing:
            notes.append(f"{missing} families are not drawn (the answer gives no member); see 'families'")
    if not answer.complete:
        notes.append("completeness is not proven for this input: see the JSON answer's notes")
    n_stable = sum(e.stability.verdict == "stable" for e in answer.equilibria)
    shown = sum(not p.family for p in panels)
    title = f"Two hinged bodies: {answer.count} equilibria, {n_stable} stable; {shown} drawn (which: {opts.which})"
    return render_spatial_svg(
        panels, opts.columns, title=title, notes=notes, merge=opts.merge, max_panels=opts.max_panels
    )


def figure_svg(req: TwoBodyFigureRequest, budget: Budget, stored: StoredJson) -> str:
    """The SVG page of the two bodies' equilibria, exactly those of the JSON answer to the same request."""
    base = equilibria_request(req, TwoBodyRequest)
    return figure_of(answer_of(base, budget, stored), geometry_of(base), req)


@router.post(
    "/figure",
    response_class=Response,
    summary="The equilibria drawn as two hinged boxes projected on the orbital plane (SVG)",
    responses={
        200: {"content": {"image/svg+xml": {}}, "description": "an SVG document"},
        413: {"description": "Parameters whose solve takes longer than the synchronous budget: use /v1/jobs"},
    },
)
def figure(
    req: TwoBodyFigureRequest,
    budget: Budget = Depends(sync_budget),
    stored: StoredJson = Depends(stored_json),
) -> Response:
    """Each body's equivalent box, hinge points joined, X (velocity) right and Z (radius vector) up, verdicts in the titles.

    The same budget as /v1/two-body/equilibria: a solve expected to take longer is answered 413 (use /v1/jobs);
    the JSON answer is taken from the stored answers when it is there, so drawing the same bodies with other
    options after asking for their equilibria does not solve again.
    """
    return Response(content=figure_svg(req, budget, stored), media_type="image/svg+xml")

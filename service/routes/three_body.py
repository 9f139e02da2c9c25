"""POST /v1/three-body-planar/equilibria and /figure: planar equilibria of the three-body chain (seed 000)."""

from __future__ import annotations

import math
import time

from fastapi import APIRouter
from fastapi.responses import Response

from mechanics.core.geometry.parameters import Inertia
from mechanics.core.verdicts.families import PLANAR_FAMILY, NotJudged
from mechanics.drawing.panels import render_svg
from mechanics.drawing.three_body import chain_panel
from mechanics.three_body.planar import (
    EndBody,
    MiddleBody,
    PlanarSolution,
    ThreeBodyChain,
    chain_coefficients,
    direction_cosines,
    planar_equilibria,
)
from mechanics.three_body.verdicts import SCOPE, planar_verdicts
from schemas.common import selected
from schemas.three_body import (
    ChainEquilibriumOut,
    ChainFamilyOut,
    ChainRequest,
    ChainResponse,
    CoefficientsOut,
    DirectionCosines3,
    FigureRequest,
    GroupOut,
)
from service import presenters as P
from service.progress import current_progress

router = APIRouter(prefix="/v1/three-body-planar", tags=["three-body chain"])


def chain_of(req: ChainRequest) -> ThreeBodyChain:
    def inertia(i) -> Inertia:
        return Inertia(i.A, i.B, i.C)

    return ThreeBodyChain(
        EndBody(req.body1.mass, inertia(req.body1.inertia), req.body1.hinge),
        EndBody(req.body2.mass, inertia(req.body2.inertia), req.body2.hinge),
        MiddleBody(req.body3.mass, inertia(req.body3.inertia), req.body3.hinges),
    )


def _dcm(alpha, sin=None, cos=None) -> DirectionCosines3:
    sin = sin or (None,) * 3
    cos = cos or (None,) * 3
    return DirectionCosines3(
        **{f"body{i + 1}": direction_cosines(a, s, c) for i, (a, s, c) in enumerate(zip(alpha, sin, cos))}
    )


def _quaternions(alpha, sin, cos) -> dict[str, list[float]]:
    return {
        f"body{i + 1}": P.quaternion_out(direction_cosines(a, s, c))
        for i, (a, s, c) in enumerate(zip(alpha, sin, cos))
    }


def response_of(
    sol: PlanarSolution, chain: ThreeBodyChain, seconds: float, select: str = "all"
) -> ChainResponse:
    c = sol.coefficients
    everything = [
        ChainEquilibriumOut(
            group=e.group,
            alpha=list(e.alpha),
            alpha_degrees=[round(math.degrees(a), 9) for a in e.alpha],
            sin_alpha=[str(s) for s in e.sin],
            cos_alpha=[str(x) for x in e.exact_cos()],
            direction_cosines=_dcm(e.alpha, e.sin, e.cos),
            quaternion=_quaternions(e.alpha, e.sin, e.cos),
            certified_radius=e.radius,
            stability=P.stability_out(v, SCOPE),
        )
        for e, v in zip(sol.equilibria, planar_verdicts(chain, sol))
    ]
    equilibria = P.chosen(everything, select)
    families = [
        ChainFamilyOut(
            group=f.group,
            dimension=f.dimension,
            equations=list(f.equations),
            parametrisation=f.parametrisation(),
            cos_signs=list(f.cos_sign),
            sample=list(f.sample()),
            sample_direction_cosines=_dcm(f.sample()),
            stability=P.stability_out(NotJudged(PLANAR_FAMILY), SCOPE),
        )
        for f in sol.families
    ]
    groups = [
        GroupOut(
            group=g.group,
            determinant=str(g.determinant),
            degree=g.degree,
            complete=g.complete,
            isolated=g.isolated,
            families=g.families,
            notes=list(g.notes),
        )
        for g in sol.groups
    ]
    agree = None
    if sol.whole_degree is not None and sol.group_degree_sum is not None:
        agree = sol.whole_degree == sol.group_degree_sum
    statement = (
        "every solution of (10) lies in exactly one group (by which cos alpha_i vanish); each group's square "
        "subsystem was solved by an exact Groebner basis and all its complex solutions were certified in "
        "pairwise-disjoint Krawczyk boxes (as many as its degree); families come from exact linear algebra"
        if sol.complete
        else "completeness is not proven: see the groups' notes"
    )
    return ChainResponse(
        coefficients=CoefficientsOut(
            L=[str(x) for x in c.L], N=[str(x) for x in c.N], P=[str(x) for x in c.P]
        ),
        count=sol.count,
        listed=len(equilibria),
        select=select,
        complete=sol.complete,
        by_group=sol.by_group(),
        equilibria=equilibria,
        families=families,
        groups=groups,
        decomposition={
            "whole_system_degree": sol.whole_degree,
            "group_degree_sum": sol.group_degree_sum,
            "agree": agree,
        },
        certificate={"method": "groups (11)-(18), Groebner basis over Q + Krawczyk", "statement": statement},
        notes=list(sol.notes),
        seconds=round(seconds, 3),
    )


@router.post("/equilibria", response_model=ChainResponse, summary="All planar equilibria of the chain")
def equilibria(req: ChainRequest) -> ChainResponse:
    """Every equilibrium in the orbital plane: groups (11)-(18) of system (10), each labelled; families apart."""
    start = time.perf_counter()
    chain = chain_of(req)
    sol = planar_equilibria(chain_coefficients(chain), progress=current_progress())
    return response_of(sol, chain, time.perf_counter() - start, req.select)


def figure_svg(req: FigureRequest) -> str:
    """The SVG page: one panel per distinct configuration (and one per family), like Fig. 4 of seed 000."""
    chain = chain_of(req)
    sol = planar_equilibria(chain_coefficients(chain), progress=current_progress())
    panels, arms = [], []
    drawn = sol.equilibria
    if req.select != "all":
        verdicts = planar_verdicts(chain, sol)
        drawn = tuple(
            e for e, v in zip(sol.equilibria, verdicts) if selected(v.to_dict()["verdict"], req.select)
        )
    for e in drawn:
        deg = ", ".join(f"{math.degrees(a):.1f}" for a in e.alpha)
        p, a = chain_panel(chain, e.alpha, f"group ({e.group})", (f"alpha = {deg} deg",))
        panels.append(p)
        arms.append(a)
    if req.families:
        for f in sol.families:
            sample = f.sample()
            deg = ", ".join(f"{math.degrees(a):.1f}" for a in sample)
            free = ", ".join(f"alpha_{j + 1}" for j in f.varying)
            p, a = chain_panel(
                chain,
                sample,
                f"family ({f.group})",
                (f"{free} free; one member:", f"alpha = {deg} deg"),
                True,
            )
            panels.append(p)
            arms.append(a)
    title = f"Planar equilibria of the three-body chain: {sol.count} isolated"
    if sol.families:
        title += f", {len(sol.families)} families"
    if len(drawn) < len(sol.equilibria):
        title += f" ({len(drawn)} drawn: select {req.select})"
    return render_svg(panels, columns=req.columns, title=title, merge=req.merge, arms=arms)


@router.post(
    "/figure",
    response_class=Response,
    summary="The equilibria drawn in the orbital plane (SVG)",
    responses={200: {"content": {"image/svg+xml": {}}, "description": "an SVG document"}},
)
def figure(req: FigureRequest) -> Response:
    """Bodies in the orbital plane, X (velocity) and Z (radius vector) marked, one panel per distinct configuration."""
    return Response(content=figure_svg(req), media_type="image/svg+xml")

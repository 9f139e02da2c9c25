"""Routes of the cylindrical-precession model (seed 002): one point's stability, and the (e, alpha) chart."""

from __future__ import annotations

import time

from fastapi import APIRouter, Depends
from fastapi.responses import Response

from mechanics.drawing.precession_chart import render, render_text
from mechanics.precession.chart import chart_grid
from mechanics.precession.hamiltonian import PrecessionParameters
from mechanics.precession.stability import analyse_stability
from schemas.precession import (
    ChartRequest,
    ChartResponse,
    StabilityRequest,
    StabilityResponse,
    stability_response,
)
from service.budget import Budget
from service.deps import sync_budget
from service.progress import current_progress

router = APIRouter(prefix="/v1/cylindrical-precession", tags=["cylindrical precession"])


@router.post(
    "/stability",
    response_model=StabilityResponse,
    summary="Stability of the cylindrical precession on an elliptic orbit (monodromy, resonances)",
)
def stability(request: StabilityRequest) -> StabilityResponse:
    """Monodromy, first-approximation verdict, multipliers, Table 2 lambdas, resonances, section-3 verdict."""
    params = PrecessionParameters(float(request.alpha), float(request.eccentricity), float(request.beta))
    return stability_response(request, analyse_stability(params))


SECONDS_PER_POINT_STEP = 5e-7
"""Measured: a 400 x 400 chart at 256 RK4 steps takes about 20 s on this 2-core machine (bench/precession_chart.py)."""


def chart_seconds(request: ChartRequest) -> float:
    """The expected wall time of a chart: the vectorised integration dominates, linear in points x steps."""
    return request.e_points * request.alpha_points * request.steps * SECONDS_PER_POINT_STEP


@router.post(
    "/chart",
    response_model=None,
    summary="The (e, alpha) stability chart of the precession (JSON, PNG or SVG)",
)
def chart(request: ChartRequest, budget: Budget = Depends(sync_budget)):
    """The (e, alpha) stability chart (Figures 1-3): JSON grid + figure, or the bare PNG/SVG with "format".

    A chart expected to take longer than the synchronous budget is answered 413: run it through /v1/jobs.
    """
    budget.require(chart_seconds(request), f"a {request.e_points} x {request.alpha_points} chart")
    start = time.perf_counter()
    beta = float(request.beta)
    grid = chart_grid(
        (float(request.e_min), float(request.e_max)),
        (float(request.alpha_min), float(request.alpha_max)),
        request.e_points,
        request.alpha_points,
        beta=beta,
        steps=request.steps,
        progress=lambda f: current_progress()(0.9 * f),
        lambdas=request.resonance_curves,
    )
    if request.format in ("png", "svg"):
        data = render(grid, request.format, request.resonance_curves, beta)
        current_progress()(1.0)
        return Response(content=data, media_type="image/png" if request.format == "png" else "image/svg+xml")
    figure = render_text(grid, "svg", request.resonance_curves, beta)
    current_progress()(1.0)
    return ChartResponse(
        e=grid.e.tolist(),
        alpha=grid.alpha.tolist(),
        stable=grid.stable.tolist(),
        region=grid.region.tolist(),
        a1=grid.a1.tolist(),
        a2=grid.a2.tolist(),
        figure_format="svg",
        figure=figure,
        seconds=time.perf_counter() - start,
    )

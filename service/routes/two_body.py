"""POST /v1/two-body/equilibria: every equilibrium of two hinged bodies (seed 001)."""

from __future__ import annotations

from fastapi import APIRouter, Depends

from schemas.two_body import TwoBodyRequest, TwoBodyResponse
from service.budget import Budget
from service.deps import sync_budget
from service.pipelines.two_body import answer

router = APIRouter(prefix="/v1/two-body", tags=["two-body"])


@router.post(
    "/equilibria",
    response_model=TwoBodyResponse,
    summary="Every equilibrium of two hinged bodies (seed 001), certified, with verdicts and quaternions",
    responses={
        413: {"description": "Parameters whose solve takes longer than the synchronous budget: use /v1/jobs"}
    },
)
def equilibria(req: TwoBodyRequest, budget: Budget = Depends(sync_budget)) -> TwoBodyResponse:
    """Every real equilibrium of (2.1)-(2.2), certified, with completeness proven when it holds.

    Parameters with families of equilibria (m1 m2 = 1, n1 n2 = 1, a body with D1 = 0 or D2 = 0)
    take about 20 s: over the synchronous budget they are answered 413; run them through /v1/jobs.
    """
    return answer(req, budget)

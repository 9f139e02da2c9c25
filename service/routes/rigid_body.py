"""POST /v1/rigid-body/equilibria: the classical baseline, one body."""

from __future__ import annotations

from fastapi import APIRouter

from schemas.rigid_body import RigidBodyRequest, RigidBodyResponse
from service.pipelines.rigid_body import answer

router = APIRouter(prefix="/v1/rigid-body", tags=["rigid body"])


@router.post(
    "/equilibria",
    response_model=RigidBodyResponse,
    summary="Every equilibrium of one rigid body (24 for distinct moments), certified, with verdicts",
)
def equilibria(req: RigidBodyRequest) -> RigidBodyResponse:
    """Every equilibrium of one rigid body (24 for distinct moments), certified, with verdicts."""
    return answer(req)

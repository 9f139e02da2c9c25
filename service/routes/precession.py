"""Routes of the cylindrical-precession model (seed 002): one point's stability, and the (e, alpha) chart."""
from __future__ import annotations

from fastapi import APIRouter

from mechanics.precession import analyse_stability
from mechanics.precession_hamiltonian import PrecessionParameters
from schemas.precession import StabilityRequest, StabilityResponse, stability_response

router = APIRouter(prefix="/v1/cylindrical-precession", tags=["cylindrical precession"])


@router.post("/stability", response_model=StabilityResponse)
def stability(request: StabilityRequest) -> StabilityResponse:
    """Monodromy, first-approximation verdict, multipliers, Table 2 lambdas, resonances, section-3 verdict."""
    params = PrecessionParameters(float(request.alpha), float(request.eccentricity), float(request.beta))
    return stability_response(request, analyse_stability(params))

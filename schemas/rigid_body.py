"""One rigid body: request and response."""

from __future__ import annotations

from pydantic import BaseModel, Field

from schemas.common import (
    AlignmentOut,
    AnglesOut,
    Certificate,
    FamilyOut,
    InertiaIn,
    Matrix3,
    Stability,
    Strict,
)


class RigidBodyRequest(Strict):
    inertia: InertiaIn


class BodyMatrix(BaseModel):
    body1: Matrix3


class RigidBodyEquilibriumOut(BaseModel):
    direction_cosines: BodyMatrix = Field(description="rows X, Y, Z (orbital); columns x, y, z (body)")
    radius: BodyMatrix
    exact_zeros: list[str]
    angles: dict[str, AnglesOut]
    alignment: AlignmentOut
    stability: Stability


class RigidBodyResponse(BaseModel):
    model: str = "rigid-body"
    parameters: dict
    count: int
    complete: bool
    complex_count: int
    degree: int | None
    certificate: Certificate
    equilibria: list[RigidBodyEquilibriumOut]
    families: list[FamilyOut]
    notes: list[str]
    seconds: float

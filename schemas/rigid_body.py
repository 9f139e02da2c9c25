"""One rigid body: request and response."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from schemas.common import (
    DIRECTION_COSINES,
    AlignmentOut,
    AnglesOut,
    Certificate,
    FamilyOut,
    InertiaIn,
    Matrix3,
    Stability,
    Strict,
)

EXAMPLE = {"inertia": {"A": 30, "B": 40, "C": 50}}
"""Distinct moments: 24 equilibria, 4 of them energy-stable (SPEC.md)."""


class RigidBodyRequest(Strict):
    """One rigid body on a circular orbit: its principal central moments (kg m^2; only their ratios matter)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [EXAMPLE]})

    inertia: InertiaIn = Field(
        description="principal central moments A, B, C about the body axes x, y, z, kg m^2"
    )


class BodyMatrix(BaseModel):
    body1: Matrix3


class RigidBodyEquilibriumOut(BaseModel):
    direction_cosines: BodyMatrix = Field(description=DIRECTION_COSINES)
    radius: BodyMatrix = Field(
        description="each true direction cosine lies within this distance of the given one"
    )
    exact_zeros: list[str] = Field(description="direction cosines proven to be exactly zero")
    angles: dict[str, AnglesOut] = Field(description="pitch, yaw, roll of seed 001 (1.1), radians")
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

"""One rigid body: request and response."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field
from pydantic.json_schema import JsonDict

from schemas.common import (
    DIRECTION_COSINES,
    QUATERNION,
    SELECT,
    AlignmentOut,
    AnglesOut,
    Certificate,
    FamilyOut,
    InertiaIn,
    Matrix3,
    Quaternion,
    Select,
    Stability,
    Strict,
)

EXAMPLE: JsonDict = {"inertia": {"A": 30, "B": 40, "C": 50}}
"""Distinct moments: 24 equilibria, 4 of them energy-stable (SPEC.md)."""


class RigidBodyRequest(Strict):
    """One rigid body on a circular orbit: its principal central moments (kg m^2; only their ratios matter)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [EXAMPLE]})

    inertia: InertiaIn = Field(
        description="principal central moments A, B, C about the body axes x, y, z, kg m^2"
    )
    select: Select = Field("all", description=SELECT)


class BodyMatrix(BaseModel):
    body1: Matrix3 = Field(
        description="body 1's direction-cosine matrix: rows X, Y, Z (orbital), columns x, y, z (body)"
    )


class RigidBodyEquilibriumOut(BaseModel):
    direction_cosines: BodyMatrix = Field(description=DIRECTION_COSINES)
    radius: BodyMatrix = Field(
        description="each true direction cosine lies within this distance of the given one"
    )
    exact_zeros: list[str] = Field(description="direction cosines proven to be exactly zero")
    angles: dict[str, AnglesOut] = Field(description="pitch, yaw, roll of seed 001 (1.1), radians")
    quaternion: dict[str, Quaternion] = Field(description="per body: " + QUATERNION)
    alignment: AlignmentOut
    stability: Stability


class RigidBodyResponse(BaseModel):
    model: str = Field("rigid-body", description="the model answered: rigid-body")
    parameters: dict = Field(
        description="the exact moments A, B, C solved for, kg m^2 (canonical rationals as strings)"
    )
    count: int = Field(
        description="number of real isolated equilibria: all of them, whatever `select` (see `listed`)"
    )
    select: str = Field(description="the request's `select`: which equilibria are listed, by verdict")
    listed: int = Field(
        description="number of equilibria in `equilibria`: those of the `count` that pass `select`"
    )
    complete: bool = Field(description="true only when it is proven that no real equilibrium is missing")
    isolated_complete: bool = Field(
        description="true when it is proven that every real isolated equilibrium is listed; unlike `complete` it "
        "can hold beside families (positive-dimensional sets of equilibria), which `families` describes"
    )
    complex_count: int = Field(description="certified complex solutions, real ones included")
    degree: int | None = Field(
        description="dimension of the quotient ring: complex solutions with multiplicity (null: families)"
    )
    certificate: Certificate
    equilibria: list[RigidBodyEquilibriumOut]
    families: list[FamilyOut]
    notes: list[str] = Field(description="what the answer does not settle, and why")
    seconds: float = Field(description="wall time of the computation on the server, s")

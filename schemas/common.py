"""Request and response pieces shared by the models: inertia, bodies, matrices, verdicts, families."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from schemas.exact import Exact


class Strict(BaseModel):
    """Unknown fields are refused."""

    model_config = ConfigDict(extra="forbid")


def positive_mass(v):
    """A mass must be positive (a field validator)."""
    if v <= 0:
        raise ValueError("mass must be positive")
    return v


class InertiaIn(Strict):
    """Principal central moments of inertia about the body axes x, y, z (non-negative, triangle inequalities)."""

    A: Exact = Field(description="moment about x")
    B: Exact = Field(description="moment about y")
    C: Exact = Field(description="moment about z")

    @model_validator(mode="after")
    def _physical(self):
        A, B, C = self.A, self.B, self.C
        for name, v in (("A", A), ("B", B), ("C", C)):
            if v < 0:
                raise ValueError(f"moment {name} must be non-negative")
        for name, v, rest in (("A", A, B + C), ("B", B, A + C), ("C", C, A + B)):
            if v > rest:
                raise ValueError(f"moments violate the triangle inequality: {name} > sum of the other two")
        return self


class HingedBodyIn(Strict):
    """A body with its hinge on the principal x-axis at (hinge, 0, 0)."""

    mass: Exact = Field(description="mass, positive")
    inertia: InertiaIn
    hinge: Exact = Field(description="x-coordinate a_i of the hinge in the body's principal frame")

    _mass = field_validator("mass")(positive_mass)


Matrix3 = list[list[float]]

Verdict = Literal["stable", "unstable", "linearly_stable", "undetermined"]


class Stability(BaseModel):
    """A verdict and the evidence that decided it (SPEC.md, 'What a stability verdict means')."""

    verdict: Verdict
    rule: str = Field(description="the rule that decided the verdict")
    margin: dict | None = Field(
        None,
        description="how far the verdict is from changing: stable -> smallest Hessian eigenvalue and its mode; "
        "linearly_stable -> frequencies, Krein signatures, smallest gap between opposite signatures; "
        "unstable -> largest growth rate (certified intervals [lo, hi])",
    )
    evidence: dict = Field(default_factory=dict)


class AnglesOut(BaseModel):
    """Pitch alpha, yaw beta, roll gamma of (1.1), radians."""

    pitch: float
    yaw: float
    roll: float


class AlignmentOut(BaseModel):
    """Which body axes lie along which orbital axes; `case` is the paper's 1-9, 'mixed' or 'general'."""

    case: str
    description: str
    axes: dict[str, list[str]] = Field(description="per body, pairs 'orbital||body' such as 'Y||y'")


class FamilyOut(BaseModel):
    """A positive-dimensional set of equilibria."""

    dimension: int
    equations: list[str] = Field(description="defining equations and conditions of the branch")
    zero_coordinates: list[str]
    member: list[float] | None = Field(
        None, description="one member's direction cosines, flattened row by row"
    )


class Certificate(BaseModel):
    """What is proven about the answer, and how."""

    method: str
    statement: str

"""Two-body model: request (physical or dimensionless) and response."""

from __future__ import annotations

from pydantic import BaseModel, Field, StrictInt, model_validator

from schemas.common import (
    AlignmentOut,
    AnglesOut,
    Certificate,
    FamilyOut,
    HingedBodyIn,
    Matrix3,
    Stability,
    Strict,
)
from schemas.exact import Exact


class DimensionlessIn(Strict):
    """The paper's parameters m_i = K/D1_i, n_i = K/D2_i (seed 001, section 2), and the sign of K."""

    m1: Exact
    m2: Exact
    n1: Exact
    n2: Exact
    coupling_sign: StrictInt = Field(
        1, description="sign of K = M a1 a2 (1 or -1, a JSON integer); needed only for verdicts"
    )

    @model_validator(mode="after")
    def _check(self):
        for name in ("m1", "m2", "n1", "n2"):
            if getattr(self, name) == 0:
                raise ValueError(f"{name} must be nonzero (a zero needs K = 0: give physical input instead)")
        if self.coupling_sign not in (1, -1):
            raise ValueError("coupling_sign must be 1 or -1")
        return self


class TwoBodyRequest(Strict):
    """Either both bodies' physical parameters, or the dimensionless four."""

    body1: HingedBodyIn | None = None
    body2: HingedBodyIn | None = None
    dimensionless: DimensionlessIn | None = None

    @model_validator(mode="after")
    def _one_form(self):
        physical = self.body1 is not None or self.body2 is not None
        if physical and self.dimensionless is not None:
            raise ValueError("give either body1 and body2, or dimensionless, not both")
        if physical and (self.body1 is None or self.body2 is None):
            raise ValueError("physical input needs both body1 and body2")
        if not physical and self.dimensionless is None:
            raise ValueError("give body1 and body2, or dimensionless")
        return self


class DirectionCosines(BaseModel):
    body1: Matrix3
    body2: Matrix3


class TwoBodyEquilibriumOut(BaseModel):
    direction_cosines: DirectionCosines = Field(description="rows X, Y, Z (orbital); columns x, y, z (body)")
    radius: DirectionCosines = Field(
        description="each true direction cosine lies within this distance of the given one"
    )
    exact_zeros: list[str] = Field(description="direction cosines proven to be exactly zero")
    multiplicity: int | None = Field(
        1,
        description="multiplicity of this solution of (2.1)-(2.2): 1 = simple (det J proven nonzero); null = not determined",
    )
    angles: dict[str, AnglesOut]
    alignment: AlignmentOut
    stability: Stability


class ParametersOut(BaseModel):
    """The exact parameters solved for (canonical rationals)."""

    D1: list[str]
    D2: list[str]
    D3: list[str]
    K: str
    m: list[str | None] = Field(description="m_i = K / D1_i (null where D1_i = 0)")
    n: list[str | None] = Field(description="n_i = K / D2_i (null where D2_i = 0)")
    input: dict


class TwoBodyResponse(BaseModel):
    model: str = "two-body"
    parameters: ParametersOut
    count: int = Field(description="number of real isolated equilibria")
    complete: bool = Field(description="true only when it is proven that no real equilibrium is missing")
    complex_count: int = Field(description="certified complex solutions of (2.1)-(2.2), real ones included")
    degree: int | None = Field(
        description="dimension of the quotient ring: complex solutions with multiplicity"
    )
    certificate: Certificate
    equilibria: list[TwoBodyEquilibriumOut]
    families: list[FamilyOut]
    notes: list[str]
    seconds: float

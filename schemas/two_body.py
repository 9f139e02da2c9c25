"""Two-body model: request (physical or dimensionless) and response."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, StrictBool, StrictInt, model_validator
from pydantic.json_schema import JsonDict

from schemas.common import (
    DIRECTION_COSINES,
    FEASIBLE,
    FEASIBLE_ONLY,
    QUATERNION,
    SELECT,
    SHAPE,
    AlignmentOut,
    AnglesOut,
    Certificate,
    FamilyOut,
    FeasibilityOut,
    HingedBodyIn,
    Matrix3,
    Quaternion,
    Select,
    ShapeIn,
    Stability,
    Strict,
    equivalent_sides,
)
from schemas.exact import Exact

SATELLITE: JsonDict = {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 1}
STABILISER: JsonDict = {"mass": 10, "inertia": {"A": 2, "B": 12, "C": 13}, "hinge": -2}
PHYSICAL_EXAMPLE: JsonDict = {"body1": SATELLITE, "body2": STABILISER}
"""A 100 kg satellite and a 10 kg stabiliser hinged 1 m and 2 m from their centres on their x axes (about 1 s)."""

DESIGNER_EXAMPLE: JsonDict = {
    "body1": {**SATELLITE, "shape": {"box": ["1.9", "1.5", "1.1"]}},
    "body2": {
        **STABILISER,
        "shape": {"cylinder": {"radius": "0.4", "length": "3.6", "axis": "x"}},
    },
    "select": "stable",
    "feasible_only": True,
}
"""The same two bodies with their outer shapes (a box bus, a cylindrical boom): only the stable, feasible equilibria."""

DIMENSIONLESS_EXAMPLE: JsonDict = {
    "dimensionless": {"m1": "3/10", "m2": "-7/10", "n1": "1/2", "n2": "17/10", "coupling_sign": 1}
}
"""SPEC.md's point: 480 real equilibria of 960 (verdicts need physical input: the kinetic energy is not fixed)."""


class DimensionlessIn(Strict):
    """The paper's parameters m_i = K/D1_i, n_i = K/D2_i (seed 001, section 2), and the sign of K."""

    m1: Exact = Field(
        description="m_1 = K / D1_1, dimensionless: D1_i = A_i - C_i - M a_i^2, K = M a1 a2, "
        "M = M1 M2 / (M1 + M2) (seed 001, section 2); nonzero"
    )
    m2: Exact = Field(description="m_2 = K / D1_2, dimensionless; nonzero")
    n1: Exact = Field(description="n_1 = K / D2_1, dimensionless: D2_i = B_i - A_i + M a_i^2; nonzero")
    n2: Exact = Field(description="n_2 = K / D2_2, dimensionless; nonzero")
    coupling_sign: StrictInt = Field(
        1,
        description="sign of K = M a1 a2 (1 or -1, a JSON integer): +1 when both hinges lie on the same side "
        "(a1 a2 > 0); it fixes V, and the answer's Hessian is then in units of |K|",
    )

    @model_validator(mode="after")
    def _check(self):
        for name in ("m1", "m2", "n1", "n2"):
            if getattr(self, name) == 0:
                raise ValueError(f"{name} must be nonzero (a zero needs K = 0: give physical input instead)")
        if self.coupling_sign not in (1, -1):
            raise ValueError("coupling_sign must be 1 or -1")
        return self


class TwoBodyBodyIn(HingedBodyIn):
    """A body of the two-body model: mass, moments, hinge on its x axis, and optionally its outer shape."""

    shape: ShapeIn | None = Field(None, description=SHAPE)


class TwoBodyRequest(Strict):
    """Either both bodies' physical parameters (SI: kg, m, kg m^2), or the dimensionless four; not both."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={"examples": [PHYSICAL_EXAMPLE, DESIGNER_EXAMPLE, DIMENSIONLESS_EXAMPLE]},
    )

    body1: TwoBodyBodyIn | None = Field(
        None, description="body 1 (the satellite): mass kg, principal moments kg m^2, hinge at (a1, 0, 0) m"
    )
    body2: TwoBodyBodyIn | None = Field(
        None, description="body 2 (the stabiliser): mass kg, principal moments kg m^2, hinge at (a2, 0, 0) m"
    )
    dimensionless: DimensionlessIn | None = Field(
        None,
        description="instead of body1 and body2: seed 001's m1, m2, n1, n2 and the sign of K (verdicts then "
        "use the energy test only: the kinetic energy is not fixed)",
    )
    select: Select = Field("all", description=SELECT)
    feasible_only: StrictBool = Field(False, description=FEASIBLE_ONLY)

    def bodies(self) -> tuple[TwoBodyBodyIn, TwoBodyBodyIn] | None:
        """body1 and body2 of physical input (the validator lets through both or neither), None for dimensionless."""
        if self.body1 is None or self.body2 is None:
            return None
        return self.body1, self.body2

    @model_validator(mode="after")
    def _one_form(self):
        physical = self.body1 is not None or self.body2 is not None
        if physical and self.dimensionless is not None:
            raise ValueError("give either body1 and body2, or dimensionless, not both")
        if physical and (self.body1 is None or self.body2 is None):
            raise ValueError("physical input needs both body1 and body2")
        if not physical and self.dimensionless is None:
            raise ValueError("give body1 and body2, or dimensionless")
        if self.feasible_only and not physical:
            raise ValueError("feasible_only needs physical input: dimensionless input has no geometry")
        for i, b in enumerate((self.body1, self.body2), 1):
            if self.feasible_only and b is not None and b.shape is None:
                i_ = b.inertia
                if equivalent_sides(b.mass, i_.A, i_.B, i_.C) is None:
                    raise ValueError(
                        f"feasible_only: body{i} has no equivalent box (a side would be zero: a rod or plate); "
                        "give its shape"
                    )
        return self


class DirectionCosines(BaseModel):
    body1: Matrix3 = Field(
        description="body 1 (the satellite): rows X, Y, Z (orbital), columns x, y, z (body)"
    )
    body2: Matrix3 = Field(
        description="body 2 (the stabiliser): rows X, Y, Z (orbital), columns x, y, z (body)"
    )


class TwoBodyEquilibriumOut(BaseModel):
    direction_cosines: DirectionCosines = Field(description="per body: " + DIRECTION_COSINES)
    radius: DirectionCosines = Field(
        description="each true direction cosine lies within this distance of the given one"
    )
    exact_zeros: list[str] = Field(description="direction cosines proven to be exactly zero")
    multiplicity: int | None = Field(
        1,
        description="multiplicity of this solution of (2.1)-(2.2): 1 = simple (det J proven nonzero); null = not determined",
    )
    angles: dict[str, AnglesOut] = Field(description="per body: pitch, yaw, roll of seed 001 (1.1), radians")
    quaternion: dict[str, Quaternion] = Field(description="per body: " + QUATERNION)
    alignment: AlignmentOut
    stability: Stability
    feasible: bool | None = Field(description=FEASIBLE)


class ParametersOut(BaseModel):
    """The exact parameters solved for (canonical rationals)."""

    D1: list[str] = Field(
        description="D1_i = A_i - C_i - M a_i^2, kg m^2 (exact); for dimensionless input, K / m_i"
    )
    D2: list[str] = Field(description="D2_i = B_i - A_i + M a_i^2, kg m^2 (exact)")
    D3: list[str] = Field(description="D3_i = C_i - B_i, kg m^2 (exact)")
    K: str = Field(description="K = M a1 a2, kg m^2 (exact); for dimensionless input the sign of K")
    m: list[str | None] = Field(description="m_i = K / D1_i (null where D1_i = 0)")
    n: list[str | None] = Field(description="n_i = K / D2_i (null where D2_i = 0)")
    input: dict = Field(
        description="the request's parameters as read, exact (masses kg, moments kg m^2, hinges m)"
    )


class TwoBodyResponse(BaseModel):
    model: str = Field("two-body", description="the model answered: two-body")
    parameters: ParametersOut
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
    complex_count: int = Field(description="certified complex solutions of (2.1)-(2.2), real ones included")
    degree: int | None = Field(
        description="dimension of the quotient ring: complex solutions with multiplicity"
    )
    certificate: Certificate
    feasibility: FeasibilityOut | None = Field(
        description="the shapes `feasible` used and how many equilibria are feasible; null for dimensionless input "
        "(no geometry: every `feasible` is null)"
    )
    equilibria: list[TwoBodyEquilibriumOut]
    families: list[FamilyOut]
    notes: list[str] = Field(description="what the answer does not settle, and why")
    seconds: float = Field(description="wall time of the computation on the server, s")

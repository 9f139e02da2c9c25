"""Three-body chain (seed 000): request (physical bodies) and the answer's pieces."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, field_validator
from pydantic.json_schema import JsonDict

from schemas.common import (
    QUATERNION,
    SELECT,
    HingedBodyIn,
    InertiaIn,
    Matrix3,
    Quaternion,
    Select,
    Stability,
    Strict,
    positive_mass,
)
from schemas.exact import Exact

ROD: JsonDict = {"A": 0, "B": 1, "C": 1}
EXAMPLE: JsonDict = {
    "body1": {"mass": 1, "inertia": ROD, "hinge": 1},
    "body2": {"mass": 1, "inertia": ROD, "hinge": -1},
    "body3": {"mass": 1, "inertia": ROD, "hinges": [-1, 1]},
}
"""Three equal thin rods (A = 0), bodies 1 and 2 hung at the ends of body 3 (seed 000's worked example is rods)."""

EndBodyIn = HingedBodyIn
"""Body 1 or 2: hinge P_i at a_i on its principal x-axis (O_i P_i = a_i e1)."""


class MiddleBodyIn(Strict):
    """Body 3: hinges P1, P2 at s1, s2 on its principal x-axis (O_3 P_i = s_i e1)."""

    mass: Exact = Field(description="mass m_3 of the middle body, kg (positive)")
    inertia: InertiaIn = Field(
        description="principal central moments A_3, B_3, C_3 about its axes x, y, z, kg m^2"
    )
    hinges: tuple[Exact, Exact] = Field(
        description="[s1, s2], m: bodies 1 and 2 hang at the points (s1, 0, 0) and (s2, 0, 0) of body 3's frame "
        "(signed distances from its centre of mass along its principal x axis)"
    )

    _mass = field_validator("mass")(positive_mass)


class ChainRequest(Strict):
    """Bodies 1 and 2 hang on body 3 at hinges on the principal x-axes (seed 000, Fig. 1); SI units (kg, m, kg m^2).

    Planar equilibria: every body's y axis along the orbit normal Y, each turned by its pitch alpha_i about Y.
    """

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [EXAMPLE]})

    body1: EndBodyIn = Field(
        description="end body 1: mass kg, moments kg m^2, hinge P1 at (a1, 0, 0) m of its frame"
    )
    body2: EndBodyIn = Field(
        description="end body 2: mass kg, moments kg m^2, hinge P2 at (a2, 0, 0) m of its frame"
    )
    body3: MiddleBodyIn = Field(description="the middle body, carrying both hinges")
    select: Select = Field("all", description=SELECT + "; `by_group` counts the whole set too")


class FigureRequest(ChainRequest):
    """The chain, and how to lay out its picture."""

    columns: int = Field(4, ge=1, le=8, description="panels per row")
    merge: bool = Field(True, description="one panel per distinct picture (identical bodies interchangeable)")
    families: bool = Field(True, description="also draw one member of each family")


class DirectionCosines3(BaseModel):
    """Rows X, Y, Z (orbital), columns x, y, z (body); X velocity, Y orbit normal (r x v), Z radius vector."""

    body1: Matrix3 = Field(description="body 1's matrix")
    body2: Matrix3 = Field(description="body 2's matrix")
    body3: Matrix3 = Field(description="body 3's (the middle body's) matrix")


class ChainEquilibriumOut(BaseModel):
    group: str = Field(description="the paper's solution group, '11'..'18' (which cos alpha_i vanish)")
    alpha: list[float] = Field(
        description="pitch angles alpha_1..3, radians in [-pi, pi]: body i is turned by alpha_i about the orbit "
        "normal Y (R_i = [[cos a, 0, sin a], [0, 1, 0], [-sin a, 0, cos a]], seed 001 (1.1) with yaw = roll = 0)"
    )
    alpha_degrees: list[float] = Field(description="the pitch angles alpha_1..3 in degrees")
    sin_alpha: list[str] = Field(description="sin alpha_i exactly (rationals)")
    cos_alpha: list[str] = Field(description="cos alpha_i exactly (+- square roots of rationals)")
    direction_cosines: DirectionCosines3 = Field(
        description="per body, rows X, Y, Z (orbital), columns x, y, z (body)"
    )
    quaternion: dict[str, Quaternion] = Field(
        description="per body (body1, body2, body3): " + QUATERNION + "; here a turn by alpha_i about Y: "
        "[cos(alpha_i/2), 0, sin(alpha_i/2), 0] up to sign"
    )
    certified_radius: float = Field(
        description="radius of the Krawczyk box holding the solution (s_i, c_i) (dimensionless: sines and cosines)"
    )
    stability: Stability


class ChainFamilyOut(BaseModel):
    group: str = Field(description="the paper's solution group, '11'..'18' (which cos alpha_i vanish)")
    dimension: int = Field(description="dimension of the family (1: one free pitch angle)")
    equations: list[str] = Field(description="defining equations in the sines (with sin^2 + cos^2 = 1)")
    parametrisation: dict = Field(description="how the family's pitch angles depend on its parameter")
    cos_signs: list[int] = Field(
        description="sign of cos alpha_i where the sine is constant; 0 where it varies"
    )
    sample: list[float] = Field(description="pitch angles of one member, radians")
    sample_direction_cosines: DirectionCosines3 = Field(
        description="the sample member's matrices (rows X, Y, Z; columns x, y, z)"
    )
    stability: Stability = Field(
        description="the family's verdict (as every equilibria answer's families): undetermined here, the reason in "
        "evidence.reason"
    )


class GroupOut(BaseModel):
    group: str = Field(description="the paper's solution group, '11'..'18' (which cos alpha_i vanish)")
    determinant: str = Field(
        description="det of the group's block of system (10): zero means a family or nothing"
    )
    degree: int | None = Field(
        description="number of complex solutions of the group's subsystem (None: families)"
    )
    complete: bool = Field(description="the group's solutions are proven complete")
    isolated: int = Field(description="real isolated equilibria in this group")
    families: int = Field(description="one-parameter families in this group")
    notes: list[str] = Field(default_factory=list, description="what is special about the group")


class CoefficientsOut(BaseModel):
    L: list[str] = Field(description="L_1..3 of (5)")
    N: list[str] = Field(description="N_1..3 of (5)")
    P: list[str] = Field(description="A_i - C_i - L_i, the diagonal of system (10)")


class ChainResponse(BaseModel):
    coefficients: CoefficientsOut
    count: int = Field(
        description="number of real isolated planar equilibria: all of them, whatever `select` (see `listed`)"
    )
    select: str = Field(description="the request's `select`: which equilibria are listed, by verdict")
    listed: int = Field(
        description="number of equilibria in `equilibria`: those of the `count` that pass `select`"
    )
    complete: bool = Field(description="true only when completeness is proven")
    by_group: dict[str, int] = Field(description="real isolated equilibria per group '11'..'18'")
    equilibria: list[ChainEquilibriumOut]
    families: list[ChainFamilyOut]
    groups: list[GroupOut]
    decomposition: dict = Field(description="degree of (10) against the sum of the groups' degrees")
    certificate: dict = Field(description="what is proven and how")
    notes: list[str] = Field(description="what the answer does not settle, and why")
    seconds: float = Field(description="wall time of the computation on the server, s")

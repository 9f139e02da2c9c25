"""Three-body chain (seed 000): request (physical bodies) and the answer's pieces."""

from __future__ import annotations

from pydantic import BaseModel, Field, field_validator

from schemas.common import HingedBodyIn, InertiaIn, Matrix3, Stability, Strict, positive_mass
from schemas.exact import Exact

EndBodyIn = HingedBodyIn
"""Body 1 or 2: hinge P_i at a_i on its principal x-axis (O_i P_i = a_i e1)."""


class MiddleBodyIn(Strict):
    """Body 3: hinges P1, P2 at s1, s2 on its principal x-axis (O_3 P_i = s_i e1)."""

    mass: Exact = Field(description="mass m_3, positive")
    inertia: InertiaIn
    hinges: tuple[Exact, Exact] = Field(description="[s1, s2]: where bodies 1 and 2 hang on body 3's x-axis")

    _mass = field_validator("mass")(positive_mass)


class ChainRequest(Strict):
    """Bodies 1 and 2 hang on body 3 at hinges on the principal x-axes (seed 000, Fig. 1)."""

    body1: EndBodyIn
    body2: EndBodyIn
    body3: MiddleBodyIn


class FigureRequest(ChainRequest):
    """The chain, and how to lay out its picture."""

    columns: int = Field(4, ge=1, le=8, description="panels per row")
    merge: bool = Field(True, description="one panel per distinct picture (identical bodies interchangeable)")
    families: bool = Field(True, description="also draw one member of each family")


class DirectionCosines3(BaseModel):
    """Rows X, Y, Z (orbital), columns x, y, z (body)."""

    body1: Matrix3
    body2: Matrix3
    body3: Matrix3


class ChainEquilibriumOut(BaseModel):
    group: str = Field(description="the paper's solution group, '11'..'18' (which cos alpha_i vanish)")
    alpha: list[float] = Field(description="pitch angles alpha_1..3, radians in [-pi, pi]")
    alpha_degrees: list[float]
    sin_alpha: list[str] = Field(description="sin alpha_i exactly (rationals)")
    cos_alpha: list[str] = Field(description="cos alpha_i exactly (+- square roots of rationals)")
    direction_cosines: DirectionCosines3
    certified_radius: float = Field(description="radius of the Krawczyk box holding the solution (s_i, c_i)")
    stability: Stability


class ChainFamilyOut(BaseModel):
    group: str
    dimension: int
    equations: list[str] = Field(description="defining equations in the sines (with sin^2 + cos^2 = 1)")
    parametrisation: dict
    cos_signs: list[int] = Field(
        description="sign of cos alpha_i where the sine is constant; 0 where it varies"
    )
    sample: list[float] = Field(description="pitch angles of one member, radians")
    sample_direction_cosines: DirectionCosines3


class GroupOut(BaseModel):
    group: str
    determinant: str = Field(
        description="det of the group's block of system (10): zero means a family or nothing"
    )
    degree: int | None = Field(
        description="number of complex solutions of the group's subsystem (None: families)"
    )
    complete: bool
    isolated: int
    families: int
    notes: list[str] = []


class CoefficientsOut(BaseModel):
    L: list[str] = Field(description="L_1..3 of (5)")
    N: list[str] = Field(description="N_1..3 of (5)")
    P: list[str] = Field(description="A_i - C_i - L_i, the diagonal of system (10)")


class ChainResponse(BaseModel):
    coefficients: CoefficientsOut
    count: int = Field(description="number of real isolated planar equilibria")
    complete: bool = Field(description="true only when completeness is proven")
    by_group: dict[str, int]
    equilibria: list[ChainEquilibriumOut]
    families: list[ChainFamilyOut]
    groups: list[GroupOut]
    decomposition: dict = Field(description="degree of (10) against the sum of the groups' degrees")
    certificate: dict
    notes: list[str]
    seconds: float

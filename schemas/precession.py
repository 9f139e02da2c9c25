"""Request and response models of /v1/cylindrical-precession (seed 002)."""

from __future__ import annotations

from fractions import Fraction
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator
from pydantic.json_schema import JsonDict

from schemas.exact import Exact

MAX_ECCENTRICITY = Fraction(99, 100)
"""Largest e accepted for one point: beyond it the system is stiff near apogee and 1e-10 symplecticity is lost."""

MAX_CHART_ECCENTRICITY = Fraction(95, 100)
"""Largest e of a chart: the fixed-step grid integrator keeps ~1e-4 accuracy up to here with 256 steps."""


BETA_DESCRIPTION = (
    "beta = r0 / omega0, dimensionless: the projection r0 of the satellite's absolute angular velocity on its "
    "symmetry axis (which stays along the orbit normal Y in the cylindrical precession), divided by the mean "
    "motion omega0 of the orbit; positive r0 turns the body the way the orbit goes round (about +Y). The paper's "
    "case is -1: after one orbit the satellite is back at its initial attitude in absolute space. |beta| <= 100"
)
ALPHA_DESCRIPTION = (
    "alpha = C / A, dimensionless: the polar moment of inertia C (about the symmetry axis) over the equatorial one "
    "A (= B); 0 < alpha <= 2 (a rigid body has C <= A + B = 2 A); alpha = 1 is a sphere-like body"
)

EXAMPLE: JsonDict = {"alpha": "6/5", "eccentricity": "0.1"}
"""C = 1.2 A on an orbit of eccentricity 0.1, beta = -1 (the default): region III of Figure 1, stable in the first
approximation and for most initial conditions (alpha = 1 itself lies on a resonance line, a boundary)."""

CHART_EXAMPLE: JsonDict = {"e_max": "0.5", "e_points": 20, "alpha_points": 20}
"""A coarse chart (20 x 20 points, about 3 s): eccentricity 0 to 0.5, alpha 0.8 to 2."""


def _check_alpha(value: Fraction) -> Fraction:
    if not (0 < value <= 2):
        raise ValueError("alpha = C/A must satisfy 0 < alpha <= 2 (a rigid body has C <= A + B = 2A)")
    return value


def _check_beta(value: Fraction) -> Fraction:
    if abs(value) > 100:
        raise ValueError("beta must satisfy |beta| <= 100")
    return value


class StabilityRequest(BaseModel):
    """One point (alpha, e) of the parameter plane, with beta = r0/omega0 (the paper's case is -1).

    Seed 002: an axisymmetric satellite (A = B) on an elliptic orbit whose symmetry axis stays along the orbit
    normal Y while it spins about it (cylindrical precession). All inputs are dimensionless; the independent
    variable of the linear system is the true anomaly nu, so the monodromy X(2 pi) is over one orbit.
    """

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [EXAMPLE]})

    alpha: Exact = Field(description=ALPHA_DESCRIPTION)
    eccentricity: Exact = Field(description="orbit eccentricity e, dimensionless, 0 <= e <= 0.99")
    beta: Exact = Field(default=Fraction(-1), description=BETA_DESCRIPTION)

    _alpha = field_validator("alpha")(_check_alpha)
    _beta = field_validator("beta")(_check_beta)

    @field_validator("eccentricity")
    @classmethod
    def _eccentricity(cls, value: Fraction) -> Fraction:
        if not (0 <= value < 1):
            raise ValueError("eccentricity must satisfy 0 <= e < 1")
        if value > MAX_ECCENTRICITY:
            raise ValueError(
                f"eccentricity above {float(MAX_ECCENTRICITY)} is refused: the linear system becomes stiff "
                "near apogee and the monodromy matrix cannot be certified symplectic to 1e-10"
            )
        return value


class FirstApproximationOut(BaseModel):
    """Section 2.3: stable iff -2 < a2 < 6 and 4(a2 - 2) < a1^2 < (a2 + 2)^2/4."""

    stable: bool = Field(
        description="stable in the first approximation (the four strict inequalities hold beyond their error bounds)"
    )
    a1: float = Field(description="a1 = trace of the monodromy matrix X(2 pi), dimensionless")
    a2: float = Field(description="a2 = sum of the principal 2 x 2 minors of X(2 pi), dimensionless")
    margin: float = Field(description="smallest slack of the four strict inequalities")
    on_boundary: bool = Field(
        description="a slack within its integration-error bound: undecidable, reported not stable"
    )


class Multiplier(BaseModel):
    """A Floquet multiplier, an eigenvalue of X(2 pi)."""

    re: float = Field(description="real part, dimensionless (a multiplier over one orbit)")
    im: float = Field(description="imaginary part")
    modulus: float = Field(
        description="|rho|: 1 on the unit circle (stable in the first approximation needs all four there)"
    )


class IntegrationOut(BaseModel):
    """How X(2 pi) was computed and how good it is."""

    method: str = Field(description="the integrator")
    rtol: float = Field(description="relative tolerance of the integration")
    error_estimate: float = Field(description="max |X(rtol) - X(1000 rtol)|")
    symplectic_defect: float = Field(description="max |X^T J X - J|")


class LambdasOut(BaseModel):
    """Table 2: lambda_1, lambda_2 of the normal form H2 = lambda_1 r_1 + lambda_2 r_2, and the region."""

    lambda1: float = Field(
        description="lambda_1 of the normal form H2 = lambda_1 r_1 + lambda_2 r_2: a frequency per radian of true anomaly nu (the independent variable: one orbit is 2 pi), dimensionless"
    )
    lambda2: float = Field(description="lambda_2, the same units; lambda_1 > lambda_2")
    z1: float = Field(
        description="z1 of Table 2 (lambda_k = n_k + s_k arccos(z_i) / 2 pi; z1 >= z2, the cosine of the nearer one)"
    )
    z2: float = Field(description="z2 of Table 2")
    region: str | None = Field(description="I..X as on Figure 1; null when no row of Table 2 fits")
    region_note: str | None = Field(None, description="why the region is ambiguous or absent, when it is")


class ResonanceOut(BaseModel):
    """A resonance n1 lambda_1 + n2 lambda_2 = N near the point."""

    n1: int = Field(description="coefficient of lambda_1")
    n2: int = Field(description="coefficient of lambda_2")
    N: int = Field(description="the integer the combination is near")
    order: int = Field(description="|n1| + |n2|")
    detuning: float = Field(description="n1 lambda_1 + n2 lambda_2 - N")


class NonlinearOut(BaseModel):
    """Section 3: the normal form of H2 + H4 and the verdict it supports."""

    verdict: Literal[
        "formally_stable",
        "stable_for_most_initial_conditions",
        "unstable_fourth_order_resonance",
        "stable_fourth_order_resonance",
        "undetermined",
    ] = Field(description="what the fourth-order normal form proves (section 3); `explanation` says why")
    c20: float = Field(
        description="c20 of G(r1, r2) = c20 r1^2 + c11 r1 r2 + c02 r2^2 (8), the torus mean of the fourth-order terms"
    )
    c11: float = Field(description="c11 of G (8)")
    c02: float = Field(description="c02 of G (8)")
    D: float = Field(description="D = c11^2 - 4 c20 c02 (9)")
    G_sign_definite: bool = Field(description="G keeps one strict sign on r1, r2 >= 0 (section 3)")
    resonance: ResonanceOut | None = None
    resonance_G: float | None = Field(default=None, description="|G(n1, n2)| of (8)")
    resonance_bound: float | None = Field(
        default=None, description="n1^(n1/2) n2^(n2/2) sqrt(beta^2 + gamma^2)"
    )
    explanation: str = Field(description="why the verdict follows, in words")


class StabilityResponse(BaseModel):
    """Everything seed 002 says about one point (alpha, e)."""

    alpha: Exact = Field(description="alpha = C / A, exact as read, dimensionless")
    eccentricity: Exact = Field(description="orbit eccentricity e, exact as read")
    beta: Exact = Field(description="beta = r0 / omega0, exact as read")
    monodromy: list[list[float]] = Field(
        description="X(2 pi): the fundamental matrix of the linear system of H2 over one orbit (true anomaly 0 to "
        "2 pi), dimensionless; rows and columns q1, q2, p1, p2"
    )
    first_approximation: FirstApproximationOut
    multipliers: list[Multiplier] = Field(description="the four Floquet multipliers, eigenvalues of X(2 pi)")
    integration: IntegrationOut
    lambdas: LambdasOut | None = None
    resonances: list[ResonanceOut] = Field(default_factory=list)
    nonlinear: NonlinearOut | None = None


class ChartRequest(BaseModel):
    """A stability chart over a rectangle of the (e, alpha) plane, like Figures 1-3 (all inputs dimensionless)."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [CHART_EXAMPLE]})

    e_min: Exact = Field(
        default=Fraction(0), description="smallest orbit eccentricity of the chart, 0 <= e <= 0.95"
    )
    e_max: Exact = Field(default=Fraction(9, 10), description="largest orbit eccentricity, >= e_min, <= 0.95")
    alpha_min: Exact = Field(default=Fraction(4, 5), description="smallest alpha = C / A, 0 < alpha <= 2")
    alpha_max: Exact = Field(default=Fraction(2), description="largest alpha = C / A, >= alpha_min, <= 2")
    beta: Exact = Field(default=Fraction(-1), description=BETA_DESCRIPTION)
    e_points: int = Field(default=200, ge=2, le=400, description="grid points along e (columns)")
    alpha_points: int = Field(default=200, ge=2, le=400, description="grid points along alpha (rows)")
    steps: int = Field(default=256, ge=32, le=1024, description="RK4 steps per orbit")
    format: Literal["json", "png", "svg"] = Field(
        "json",
        description="json: the grid (stable, region, a1, a2) and the figure as SVG text; png, svg: the figure alone",
    )
    resonance_curves: bool = Field(default=True, description="draw the 4th-order resonance curves of Table 3")

    _beta = field_validator("beta")(_check_beta)

    @field_validator("alpha_min", "alpha_max")
    @classmethod
    def _alpha(cls, value: Fraction) -> Fraction:
        return _check_alpha(value)

    @field_validator("e_min", "e_max")
    @classmethod
    def _e(cls, value: Fraction) -> Fraction:
        if not (0 <= value <= MAX_CHART_ECCENTRICITY):
            raise ValueError(
                f"eccentricity of a chart must satisfy 0 <= e <= {float(MAX_CHART_ECCENTRICITY)}"
            )
        return value

    @model_validator(mode="after")
    def _ordered(self):
        """A chart's ranges run from min to max: e_min <= e_max and alpha_min <= alpha_max."""
        if self.e_min > self.e_max:
            raise ValueError("e_min must not exceed e_max")
        if self.alpha_min > self.alpha_max:
            raise ValueError("alpha_min must not exceed alpha_max")
        return self


def stability_response(request: StabilityRequest, analysis) -> StabilityResponse:
    """The response model of a `mechanics.precession.StabilityAnalysis`."""
    linear = analysis.linear
    fa = linear.first_approximation
    lambdas = analysis.lambdas
    nonlinear = analysis.nonlinear
    return StabilityResponse(
        alpha=request.alpha,
        eccentricity=request.eccentricity,
        beta=request.beta,
        monodromy=linear.monodromy.tolist(),
        first_approximation=FirstApproximationOut(
            stable=fa.stable, a1=fa.a1, a2=fa.a2, margin=fa.margin, on_boundary=fa.on_boundary
        ),
        multipliers=[Multiplier(re=m.real, im=m.imag, modulus=abs(m)) for m in linear.multipliers],
        integration=IntegrationOut(
            method="DOP853 in the eccentric anomaly",
            rtol=linear.solution.rtol,
            error_estimate=linear.error_estimate,
            symplectic_defect=linear.symplectic_defect,
        ),
        lambdas=None if lambdas is None else LambdasOut(**_fields(lambdas)),
        resonances=[ResonanceOut(**_fields(r)) for r in analysis.resonances],
        nonlinear=None if nonlinear is None else NonlinearOut(**_fields(nonlinear)),
    )


def _fields(obj) -> dict:
    """The dataclass fields of `obj` as a dict, nested dataclasses included."""
    from dataclasses import asdict

    return asdict(obj)


class ChartResponse(BaseModel):
    """The grid data of the chart and the figure (SVG text or base64 PNG)."""

    e: list[float] = Field(description="the eccentricities of the grid's columns")
    alpha: list[float] = Field(description="the alpha = C / A of the grid's rows")
    stable: list[list[bool]] = Field(description="stable[i][j] at alpha[i], e[j] (section 2.3 test)")
    region: list[list[str | None]] = Field(
        description="region[i][j]: I..X of Figure 1 (Table 2); null where unstable, and everywhere without resonance_curves"
    )
    a1: list[list[float]] = Field(description="a1[i][j] = trace of X(2 pi) at alpha[i], e[j]")
    a2: list[list[float]] = Field(
        description="a2[i][j] = sum of the principal 2 x 2 minors of X(2 pi) at alpha[i], e[j]"
    )
    figure_format: Literal["png", "svg"] = Field(description="the format of `figure`")
    figure: str = Field(description="SVG source, or PNG bytes in base64")
    seconds: float = Field(description="wall time of the computation on the server, s")

"""Request and response pieces shared by the models: inertia, bodies, matrices, verdicts, families.

Units: SI throughout (kg, m, kg m^2); any consistent units give the same equilibria and verdicts, since scaling
every mass times length^2 and every moment by one factor scales V, M, G and K of the linearisation alike.
Frames (SPEC.md, seed 001 fig. 1): the orbital frame OXYZ has X along the orbital velocity, Z along the radius
vector (from the Earth's centre to the system's centre of mass, pointing away from the Earth) and Y = Z x X along
the orbit normal, i.e. along the orbital angular momentum r x v (the frame turns about +Y at the orbital rate
omega0). A body frame xyz is the body's principal central axes of inertia.
"""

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

    A: Exact = Field(description="principal central moment of inertia about the body x axis, kg m^2 (>= 0)")
    B: Exact = Field(description="principal central moment of inertia about the body y axis, kg m^2 (>= 0)")
    C: Exact = Field(description="principal central moment of inertia about the body z axis, kg m^2 (>= 0)")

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

    mass: Exact = Field(description="mass M_i of the body, kg (positive)")
    inertia: InertiaIn = Field(
        description="principal central moments A_i, B_i, C_i about the body axes x, y, z, kg m^2"
    )
    hinge: Exact = Field(
        description="a_i, m: the hinge is the point (a_i, 0, 0) of the body frame, i.e. on the body's principal x "
        "axis at signed distance a_i from its centre of mass (the sign says which end; K = M a1 a2 with "
        "M = M1 M2 / (M1 + M2))"
    )

    _mass = field_validator("mass")(positive_mass)


Matrix3 = list[list[float]]
"""A direction-cosine matrix: entry [m][n] is the cosine between orbital axis m (X, Y, Z) and body axis n (x, y, z)."""

FRAMES = (
    "orbital frame: X along the orbital velocity, Y along the orbit normal (the orbital angular momentum r x v), "
    "Z along the radius vector, away from the Earth; body frame: principal central axes x, y, z"
)
DIRECTION_COSINES = (
    "rows X, Y, Z (orbital), columns x, y, z (body): entry [m][n] is the cosine between orbital axis m and body "
    "axis n, so a vector with body components v has orbital components R v; det R = +1. " + FRAMES
)

HESSIAN_UNITS = (
    "Hessian eigenvalues are second derivatives of V (the energy integral divided by omega0^2) per rad^2 of small "
    "rotations about the body axes: kg m^2 for physical input (times omega0^2 they are J/rad^2), units of |K| for "
    "dimensionless input"
)
PENCIL_UNITS = (
    "eigenvalues lambda of lambda^2 M + lambda G + K and frequencies omega are in units of the orbital rate omega0 "
    "(time tau = omega0 t): a growth rate 0.1 means perturbations grow like exp(0.1 omega0 t), a frequency 1 is "
    "once per orbit in the orbital frame; multiply by omega0 (rad/s) for SI"
)

Verdict = Literal["stable", "unstable", "linearly_stable", "undetermined"]


class ScopeOut(BaseModel):
    """What a verdict judges: the motion, the hinge model and the coordinates (docs/verdicts.md)."""

    motion: Literal["spatial", "in-plane"] = Field(
        description="spatial: every body free to turn in space, perturbations out of the orbital plane included; "
        "in-plane: the pitch angles only (a statement about motion in the orbital plane, none about leaving it)"
    )
    hinges: Literal["spherical", "cylindrical", "none"] = Field(
        description="the hinge model judged: spherical (each body turns freely about its hinge), cylindrical "
        "(axes normal to the orbital plane) or none (one rigid body)"
    )
    coordinates: list[str] = Field(
        description="the small rotations the Hessian and the pencil are over, e.g. 'body2 about y' "
        "(empty for a family that was not judged)"
    )
    removed: list[str] = Field(
        description="coordinates taken out before the test: a rod's spin about its own axis, a free body's "
        "cyclic turn (Routh-reduced)"
    )
    statement: str = Field(description="the scope in one sentence")


class Stability(BaseModel):
    """A verdict and the evidence that decided it (SPEC.md, 'What a stability verdict means')."""

    verdict: Verdict = Field(
        description="stable (energy test), unstable (a growing mode), linearly_stable (all modes on the imaginary axis) or undetermined; docs/verdicts.md"
    )
    rule: str = Field(description="the rule that decided the verdict")
    scope: ScopeOut = Field(description="what the verdict judges: motion, hinge model, coordinates")
    margin: dict | None = Field(
        None,
        description="how far the verdict is from changing: stable -> smallest Hessian eigenvalue and its mode; "
        "linearly_stable -> frequencies, Krein signatures, smallest gap between opposite signatures; "
        "unstable -> largest growth rate (certified intervals [lo, hi]). Units: "
        + HESSIAN_UNITS
        + "; "
        + PENCIL_UNITS,
    )
    evidence: dict = Field(
        default_factory=dict,
        description="what decided the verdict: Hessian eigenvalues (certified intervals, per rad^2), pencil "
        "eigenvalues (units of omega0), removed coordinates, exact equilibrium points, zero modes; for linearly_stable "
        "equilibria of one or two bodies `normal_form`: the fourth-order Birkhoff normal form, its resonances and "
        "formal stability to order 4 (never Lyapunov stability; docs/verdicts.md)",
    )


class AnglesOut(BaseModel):
    """Pitch alpha, yaw beta, roll gamma (seed 001 (1.1)), radians: the body frame is the orbital frame turned
    by alpha about Y, then by beta about the turned z axis, then by gamma about the body x axis (R = R_Y(alpha)
    R_z(beta) R_x(gamma), right-handed; all zero: x || X, y || Y, z || Z)."""

    pitch: float = Field(
        description="alpha, rad: rotation about the orbit normal Y, in the orbital plane; the body x axis is "
        "(cos alpha cos beta, sin beta, -sin alpha cos beta) in X, Y, Z, so alpha > 0 turns x from X towards -Z"
    )
    yaw: float = Field(
        description="beta, rad in [-pi/2, pi/2]: elevation of the body x axis out of the orbital plane towards "
        "+Y (a21 = sin beta)"
    )
    roll: float = Field(
        description="gamma, rad: rotation about the body's own x axis (a22 = cos beta cos gamma, "
        "a23 = -cos beta sin gamma); at beta = +-pi/2 (gimbal lock) gamma is set to 0"
    )


class AlignmentOut(BaseModel):
    """Which body axes lie along which orbital axes; `case` is the paper's 1-9, 'mixed' or 'general'."""

    case: str = Field(
        description="seed 001's alignment case 1-9 (which body axes lie along which orbital axes), 'mixed' "
        "(some axes aligned, not one of the nine) or 'general' (no axis aligned)"
    )
    description: str = Field(description="the aligned axes in words, e.g. 'body 1: z || X, x || Y, y || Z'")
    axes: dict[str, list[str]] = Field(
        description="per body, pairs 'orbital||body' such as 'Y||y' (body axis y along the orbit normal)"
    )


FAMILY_STABILITY = (
    "the family's verdict, judged on the directions normal to it: where a symmetry generates the family (a body "
    "turning freely about its axis of symmetry, B = C) the spin is Routh-reduced and `stable` means stable modulo "
    "that spin (every motion starting near the family stays near the family, not near one member); `undetermined` "
    "with evidence.reason where the family is not judged (e.g. a bifurcation family). docs/verdicts.md"
)


class FamilyOut(BaseModel):
    """A positive-dimensional set of equilibria."""

    dimension: int = Field(
        description="dimension of the family: 1 is a curve of equilibria (e.g. a free turn about an axis of symmetry)"
    )
    equations: list[str] = Field(description="defining equations and conditions of the branch")
    zero_coordinates: list[str] = Field(description="direction cosines that are zero on the whole family")
    member: list[float] | None = Field(
        None,
        description="one member's direction cosines, flattened row by row (9 per body; or rows 2, 3 only where no "
        "full member is known); the same member as `member_direction_cosines`",
    )
    member_direction_cosines: dict[str, Matrix3] | None = Field(
        None,
        description="one member of the family, per body ('body1', ...): its direction-cosine matrix (exact where "
        "rational, e.g. 3/5, 4/5 entries, given as floats). " + DIRECTION_COSINES,
    )
    stability: Stability = Field(description=FAMILY_STABILITY)


class CompletenessOut(BaseModel):
    """How completeness was settled: a bound N on the isolated solutions, how N is known, how many are certified."""

    method: str = Field(
        description="'bezout' (N is the product of the equations' degrees: a proof), 'generic-count' (N is the "
        "number of solutions of a random member of the system's family, found by continuation and monodromy: "
        "evidence, not a proof)"
    )
    bound: int | None = Field(
        description="N: no input of this structure has more isolated solutions, counted with multiplicity "
        "(Morgan-Sommese), if N is right"
    )
    certified: int = Field(description="distinct solutions certified (pairwise disjoint Krawczyk boxes)")
    proven: bool = Field(description="certified == N and N is proven: then no solution is missing")
    evidence: str = Field(description="how N and the certified count were established")


class Certificate(BaseModel):
    """What is proven about the answer, and how."""

    method: str = Field(
        description="how the answer was computed (exact Groebner bases over Q, or certified homotopy continuation; "
        "certified balls)"
    )
    statement: str = Field(description="what is proven, in words: e.g. that no equilibrium is missing")
    completeness: CompletenessOut | None = Field(
        None,
        description="the homotopy engine's record of how completeness was settled (absent: by the degree)",
    )


Quaternion = list[float]
"""A unit quaternion [w, x, y, z], scalar first."""

QUATERNION = (
    "unit quaternion [w, x, y, z] (scalar first, Hamilton convention i j = k) of the rotation whose matrix is the "
    "listed direction-cosine matrix R (rows X, Y, Z; columns x, y, z): R = R(q), so q carries the orbital axes "
    "X, Y, Z onto the body axes x, y, z (q e_k q* = column k of R, the body axis k in orbital components) and maps "
    "body components to orbital ones, v_orbital = q v_body q*: the body-to-orbital attitude quaternion. Sign: "
    "w > 0 (q and -q are one rotation; when w = 0 the first nonzero component is positive). Floats rounded from "
    "the certified midpoints of the matrix (Shepperd's method, then normalised), not themselves certified"
)

Select = Literal["all", "stable", "not-unstable"]

SELECT = (
    "which equilibria the answer lists, by verdict: 'all' (default), 'stable' (verdict stable: the energy test), "
    "'not-unstable' (every verdict but unstable: stable, linearly_stable, undetermined). Only the list is "
    "shortened: `count`, `complete` and the certificate still speak of the whole set, `listed` says how many are "
    "in this answer"
)


def selected(verdict: str, select: str) -> bool:
    """Does an equilibrium with this verdict pass `select`?"""
    if select == "stable":
        return verdict == "stable"
    if select == "not-unstable":
        return verdict != "unstable"
    return True


class CylinderIn(Strict):
    """A solid circular cylinder centred on the body's centre of mass, its axis along a body axis."""

    radius: Exact = Field(description="radius, m (positive)")
    length: Exact = Field(description="length along its axis, m (positive)")
    axis: Literal["x", "y", "z"] = Field(description="the body axis the cylinder's axis lies along")

    @model_validator(mode="after")
    def _positive(self):
        if self.radius <= 0 or self.length <= 0:
            raise ValueError("a cylinder's radius and length must be positive")
        return self


class ShapeIn(Strict):
    """The body's outer shape, for feasibility only (the moments of inertia stay those given): a box or a cylinder,
    centred on the centre of mass, edges (axis) along the body axes."""

    box: list[Exact] | None = Field(
        None, description="[a, b, c], m: full side lengths along the body axes x, y, z (positive)"
    )
    cylinder: CylinderIn | None = Field(None, description="a cylinder: radius m, length m, axis x, y or z")

    @model_validator(mode="after")
    def _one(self):
        if (self.box is None) == (self.cylinder is None):
            raise ValueError("give exactly one of box and cylinder")
        if self.box is not None and (len(self.box) != 3 or any(v <= 0 for v in self.box)):
            raise ValueError("box must be three positive side lengths [a, b, c]")
        return self


SHAPE = (
    "optional outer shape for feasibility (box sides along x, y, z, or a cylinder along one body axis), centred on "
    "the centre of mass; without it the equivalent box is used: the uniform box with this mass and these moments, "
    "a^2 = 6 (B + C - A) / mass and cyclically (flagged 'equivalent box' in the answer; none when a side would be "
    "zero, e.g. a thin rod or plate)"
)

FEASIBLE_ONLY = (
    "true: list only the equilibria proven feasible (bodies not interpenetrating, see `feasible`), combined with "
    "`select`; physical input only, and every body needs a shape or an equivalent box"
)

FEASIBLE = (
    "false where the bodies interpenetrate in this orientation: some point lies deeper than the tolerance (1e-6 "
    "times the largest half size of the pair) inside two bodies at once, the bodies placed by their hinges "
    "(each hinge point of one body is its neighbour's); bodies that only touch (at the hinge point, face on face, "
    "along an edge) are feasible. Boxes exact (separating-axis test), cylinders to 1e-5 of the radius. Null when "
    "there is no geometry: dimensionless input, or a body without a shape and no equivalent box"
)


def equivalent_sides(mass, A, B, C) -> tuple | None:
    """Side lengths squared of the uniform box with this mass and moments, a^2 = 6 (B + C - A) / m cyclically;
    None when one is not positive."""
    squares = tuple(6 * s / mass for s in (B + C - A, A + C - B, A + B - C))
    return None if min(squares) <= 0 else squares


class ShapeOut(BaseModel):
    """The shape feasibility used for one body."""

    kind: Literal["box", "cylinder", "equivalent box"] | None = Field(
        description="'box' or 'cylinder' as given, 'equivalent box' from the mass and moments, null: none"
    )
    box: list[float] | None = Field(None, description="side lengths along x, y, z, m (box, equivalent box)")
    cylinder: dict | None = Field(None, description="radius m, length m, axis (cylinder)")
    note: str | None = Field(None, description="why there is no shape, when there is none")


class FeasibilityOut(BaseModel):
    """What `feasible` was decided with."""

    shapes: list[ShapeOut] = Field(description="per body, in order: the shape used")
    feasible_count: int | None = Field(
        description="how many of all `count` equilibria are feasible (null when not decided)"
    )
    feasible_only: bool = Field(description="the request's `feasible_only`")
    rule: str = Field(description="what interpenetration means here")

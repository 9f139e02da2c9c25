"""Any chain of hinged bodies: the model description (request) and the answer.

Conventions: bodies are listed in chain order; body i's `prev` is the point it shares with body i - 1, its `next` the
point it shares with body i + 1, both from its own centre of mass in its own axes (the first body has no `prev`,
the last no `next`). Orbital frame X (velocity), Y (orbit normal), Z (radius vector); each answer matrix has rows
X, Y, Z and columns x, y, z of the body. Seed 001's bodies are `next: [a1, 0, 0]` and `prev: [a2, 0, 0]`; seed
000's chain is body 1, body 3, body 2 with body 3's `prev: [s1, 0, 0]`, `next: [s2, 0, 0]`.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import TYPE_CHECKING

from pydantic import BaseModel, ConfigDict, Field, StrictBool, field_validator, model_validator
from pydantic.json_schema import JsonDict

from mechanics.core.geometry.parameters import determinant, is_a_body, second_moment
from schemas.common import (
    DIRECTION_COSINES,
    FEASIBLE,
    FEASIBLE_ONLY,
    QUATERNION,
    SELECT,
    SHAPE,
    AlignmentOut,
    Certificate,
    FamilyOut,
    FeasibilityOut,
    InertiaIn,
    Matrix3,
    Quaternion,
    Select,
    ShapeIn,
    Stability,
    Strict,
    positive_mass,
)
from schemas.exact import Exact
from schemas.figures import WHICH_DESCRIPTION, DrawingOptions, Which

if TYPE_CHECKING:
    from mechanics.chain.model import Tensor, Vector

MAX_BODIES = 6

WORKED_EXAMPLE: JsonDict = {
    "bodies": [
        {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "next": [1, 0, 0]},
        {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-1, 0, 0]},
    ],
    "planar": True,
}
"""Two equal rods hinged end to end along their x axes (docs/models.md, "Chains of hinged bodies", checks it by hand)."""


def physical_tensor(J: list[list[Fraction]]) -> str | None:
    """Why J is not the inertia tensor of a body, or None: symmetric, and tr(J)/2 I - J positive semidefinite.

    tr(J)/2 I - J is the body's second moment of mass (sum m x x^T); it is positive semidefinite exactly when all its
    principal minors are >= 0, which also gives J >= 0 and the triangle inequalities of the principal moments.
    """
    if any(J[a][b] != J[b][a] for a in range(3) for b in range(3)):
        return "inertia_tensor must be symmetric"
    if not is_a_body(J):
        return "inertia_tensor is not physical: tr(J)/2 I - J (the second moment of mass) must be positive semidefinite"
    return None


def vector(v: Sequence[Fraction]) -> Vector:
    """Three coordinates (a row of a 3 x 3 tensor, a hinge point) as a vector; the request checked the length."""
    x, y, z = v
    return (x, y, z)


def has_equivalent_box(J: tuple[tuple[Fraction, ...], ...]) -> bool:
    """Is there a uniform box of nonzero sides with this inertia tensor? Its sides squared are 12 / mass times the
    eigenvalues of the second moment tr(J)/2 I - J (positive semidefinite), so exactly when that is invertible."""
    return determinant(second_moment(J)) != 0


class ChainBodyIn(Strict):
    """One body of the chain: mass, inertia (principal moments or a full tensor in body axes), hinge points."""

    mass: Exact = Field(description="mass, kg (positive)")
    inertia: InertiaIn | None = Field(
        None, description="principal central moments A, B, C about the body axes x, y, z, kg m^2"
    )
    inertia_tensor: list[list[Exact]] | None = Field(
        None,
        description="full symmetric 3 x 3 inertia tensor about the centre of mass in body axes, kg m^2 "
        "(instead of inertia)",
    )
    prev: list[Exact] | None = Field(
        None,
        description="[x, y, z], m: the hinge with the previous body, from this body's centre of mass, in body axes",
    )
    next: list[Exact] | None = Field(
        None,
        description="[x, y, z], m: the hinge with the next body, from this body's centre of mass, in body axes",
    )

    shape: ShapeIn | None = Field(
        None,
        description=SHAPE + "; for a full inertia_tensor the equivalent box lies along its principal axes",
    )

    _mass = field_validator("mass")(positive_mass)

    @model_validator(mode="after")
    def _check(self):
        if (self.inertia is None) == (self.inertia_tensor is None):
            raise ValueError("give exactly one of inertia (principal moments) and inertia_tensor")
        if self.inertia_tensor is not None:
            J = self.inertia_tensor
            if len(J) != 3 or any(len(row) != 3 for row in J):
                raise ValueError("inertia_tensor must be a 3 x 3 matrix")
            why = physical_tensor(J)
            if why:
                raise ValueError(why)
        for name in ("prev", "next"):
            v = getattr(self, name)
            if v is not None and len(v) != 3:
                raise ValueError(f"{name} must be a vector [x, y, z]")
        return self

    def tensor(self) -> Tensor:
        """The inertia tensor in body axes: the one given, or the diagonal of the principal moments."""
        if self.inertia_tensor is not None:
            a, b, c = (vector(row) for row in self.inertia_tensor)
            return (a, b, c)
        i = self.inertia
        if i is None:
            raise ValueError("give exactly one of inertia (principal moments) and inertia_tensor")
        z = Fraction(0)
        return ((i.A, z, z), (z, i.B, z), (z, z, i.C))

    def hinges(self) -> tuple[Vector | None, Vector | None]:
        """The hinge points prev and next, body axes (None where the chain ends)."""
        return (
            None if self.prev is None else vector(self.prev),
            None if self.next is None else vector(self.next),
        )


class ChainRequest(Strict):
    """A chain of 1..6 rigid bodies joined by ideal spherical hinges (or cylindrical ones normal to the orbit plane).

    SI units (kg, m, kg m^2). Orbital frame: X along the velocity, Y along the orbit normal (r x v), Z along the
    radius vector; body frame x, y, z: the axes in which each body's inertia and hinge points are given.
    """

    bodies: list[ChainBodyIn] = Field(description="bodies in chain order")
    planar: StrictBool = Field(
        False,
        description="true: every body's y axis on the orbit normal (cylindrical hinges), as in seed 000",
    )
    select: Select = Field("all", description=SELECT)
    feasible_only: StrictBool = Field(False, description=FEASIBLE_ONLY)

    model_config = {"extra": "forbid", "json_schema_extra": {"examples": [WORKED_EXAMPLE]}}

    @model_validator(mode="after")
    def _chain(self):
        n = len(self.bodies)
        if not 1 <= n <= MAX_BODIES:
            raise ValueError(f"a chain has 1 to {MAX_BODIES} bodies, got {n}")
        for i, b in enumerate(self.bodies, 1):
            if i == 1 and b.prev is not None:
                raise ValueError("the first body has no prev hinge")
            if i > 1 and b.prev is None:
                raise ValueError(f"body {i} needs prev (its hinge with body {i - 1})")
            if i == n and b.next is not None:
                raise ValueError("the last body has no next hinge")
            if i < n and b.next is None:
                raise ValueError(f"body {i} needs next (its hinge with body {i + 1})")
            if self.feasible_only and b.shape is None and not has_equivalent_box(b.tensor()):
                raise ValueError(
                    f"feasible_only: body {i} has no equivalent box (a side would be zero: a rod or plate); give its shape"
                )
        return self

    def leaves(self) -> dict[str, Fraction]:
        """Every numeric field by its path (what an atlas sweeps): bodies[i].mass, bodies[i].inertia.A|B|C or
        bodies[i].inertia_tensor[a][b] (a <= b), bodies[i].prev[k], bodies[i].next[k]; and planar as 1 or 0."""
        out = {"planar": Fraction(int(self.planar))}
        for i, b in enumerate(self.bodies):
            p = f"bodies[{i}]"
            out[f"{p}.mass"] = b.mass
            if b.inertia is not None:
                out.update({f"{p}.inertia.{k}": getattr(b.inertia, k) for k in "ABC"})
            else:
                J = b.tensor()
                out.update({f"{p}.inertia_tensor[{a}][{c}]": J[a][c] for a in range(3) for c in range(a, 3)})
            for name in ("prev", "next"):
                v = getattr(b, name)
                if v is not None:
                    out.update({f"{p}.{name}[{k}]": v[k] for k in range(3)})
        return out


def check_chain_sweep(chain: ChainRequest, swept: list[str]) -> None:
    """The fields an atlas of `chain` sweeps must be numeric fields of it, each once (ValueError otherwise)."""
    fields = [k for k in chain.leaves() if k != "planar"]
    for name in swept:
        if name in fields:
            continue
        a, _, rest = name.partition(".inertia_tensor[")
        if rest and rest[:1] > rest[3:4] and f"{a}.inertia_tensor[{rest[3]}][{rest[0]}]" in fields:
            raise ValueError(
                f"{name!r}: the tensor is symmetric, sweep {a}.inertia_tensor[{rest[3]}][{rest[0]}]"
            )
        raise ValueError(
            f"{name!r} is not a numeric field of the chain (fields: {', '.join(fields[:12])}"
            + (", ...)" if len(fields) > 12 else ")")
        )
    if len(set(swept)) != len(swept):
        raise ValueError("a field is swept twice")


class ChainEquilibriumOut(BaseModel):
    direction_cosines: list[Matrix3] = Field(
        description="one 3x3 matrix per body, in chain order: " + DIRECTION_COSINES
    )
    radius: list[Matrix3] = Field(
        description="each true direction cosine lies within this distance of the given one"
    )
    exact_zeros: list[str] = Field(description="unknowns proven to be exactly zero")
    quaternion: list[Quaternion] = Field(description="one per body, in chain order: " + QUATERNION)
    alignment: AlignmentOut
    feasible: bool | None = Field(description=FEASIBLE)
    pitch: list[float] | None = Field(
        None,
        description="planar chains: pitch angles alpha_i = atan2(s_i, c_i), radians: body i turned by alpha_i "
        "about the orbit normal Y (R_i = [[cos a, 0, sin a], [0, 1, 0], [-sin a, 0, cos a]])",
    )
    stability: Stability = Field(
        description="the verdict; for a planar chain the spatial test (every body's three angles, spherical hinges: "
        "perturbations out of the orbital plane included) whenever its planar equilibria are spatial ones; "
        "`stability.scope` says which"
    )
    in_plane_stability: Stability | None = Field(
        None,
        description="planar chains judged in space: the in-plane verdict beside it (the N pitch angles only, "
        "cylindrical hinges), a statement about motion in the orbital plane and none about leaving it",
    )


class ChainFamilyOut(FamilyOut):
    """A family of equilibria of the chain, its member also as one direction-cosine matrix per body."""

    direction_cosines: list[Matrix3] | None = Field(
        None, description="the member given: one 3x3 matrix per body, in chain order: " + DIRECTION_COSINES
    )


class SymmetriesOut(BaseModel):
    order: int = Field(
        description="order of the group of sign symmetries of the system (found over GF(2), verified)"
    )
    generators: list[list[str]] = Field(description="each generator as the unknowns it negates")
    orbital_rotations: list[list[str]] = Field(
        description="the rotations by pi about the orbital axes, always present"
    )


class ChainResponse(BaseModel):
    model: str = Field("chain", description="the model answered: chain")
    bodies: int = Field(description="number of bodies in the chain")
    planar: bool = Field(
        description="the chain was solved in the orbital plane (every body's y axis on the orbit normal Y)"
    )
    unknowns: list[str] = Field(
        description="rows 2, 3 of each body (a21..a33, b21.., ...), or s_i, c_i if planar"
    )
    input: dict = Field(description="the request as read, exact (masses kg, moments kg m^2, hinge points m)")
    count: int = Field(
        description="number of real isolated equilibria: all of them, whatever `select` (see `listed`)"
    )
    select: str = Field(description="the request's `select`: which equilibria are listed, by verdict")
    listed: int = Field(
        description="number of equilibria in `equilibria`: those of the `count` that pass `select`"
    )
    complete: bool = Field(description="true only when it is proven that no equilibrium is missing")
    isolated_complete: bool = Field(
        description="true when it is proven that every real isolated equilibrium is listed; unlike `complete` it "
        "can hold with families (a body symmetric about an axis through its hinge points turns freely: then no "
        "equilibrium is isolated, and the families are listed)"
    )
    complex_count: int = Field(description="certified complex solutions, real ones included")
    degree: int | None = Field(
        description="dimension of the quotient ring: complex solutions with multiplicity (null: families)"
    )
    certificate: Certificate
    feasibility: FeasibilityOut = Field(
        description="the shapes `feasible` used and how many equilibria are feasible"
    )
    equilibria: list[ChainEquilibriumOut]
    families: list[ChainFamilyOut]
    symmetries: SymmetriesOut
    notes: list[str] = Field(description="what the answer does not settle, and why")
    seconds: float = Field(description="wall time of the computation on the server, s")


class ChainFigureRequest(ChainRequest, DrawingOptions):
    """A chain's equilibria (the /v1/chain/equilibria request) and the drawing options.

    The default draws the equilibria that are not proven unstable: the candidates for a design.
    """

    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"examples": [{**WORKED_EXAMPLE, "which": "all"}]}
    )

    which: Which = Field("not-unstable", description=WHICH_DESCRIPTION)

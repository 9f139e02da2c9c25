"""Parameter atlas: request (model, fixed parameters, one or two sweeps) and response (SPEC.md, POST /v1/atlas)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, StrictInt, model_validator
from pydantic.json_schema import JsonDict

from schemas.chain import ChainRequest, check_chain_sweep
from schemas.common import HingedBodyIn, Strict
from schemas.exact import Exact

MAX_POINTS = 10_000
"""Largest grid (a 100 x 100 atlas); larger ones are refused with a message."""

EXAMPLE: JsonDict = {
    "model": "rigid-body",
    "fixed": {"A": 30, "C": 50},
    "sweep": [{"name": "B", "from": 25, "to": 55, "steps": 7}],
    "refine": 2,
}
"""One body, B swept across A and C: the counts change where two moments are equal (families), about 1 s."""

PHYSICAL_EXAMPLE: JsonDict = {
    "model": "two-body",
    "base": {
        "body1": {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 1},
        "body2": {"mass": 10, "inertia": {"A": 2, "B": 12, "C": 13}, "hinge": -2},
    },
    "sweep": [{"name": "body2.hinge", "from": -3, "to": -1, "steps": 2}],
    "refine": 0,
    "probe": False,
}
"""The stabiliser's hinge moved from 3 m to 1 m on the other side of its centre: 480 equilibria at -3 m, 576 at -1 m,
and the conditions met in between named with their exact hinge values (physical verdicts at each point; refine
bisects further, past the synchronous budget: as a job)."""

PHYSICAL_PATHS = tuple(
    f"body{i}.{leaf}" for i in (1, 2) for leaf in ("mass", "inertia.A", "inertia.B", "inertia.C", "hinge")
)
"""The fields of a physical two-body request (`base`) an atlas may sweep, by path: kg, kg m^2, m."""

MODEL_PARAMETERS = {
    "two-body": ("m1", "m2", "n1", "n2"),
    "rigid-body": ("A", "B", "C"),
}
"""The parameters each model's atlas sweeps or fixes (two-body: seed 001's m_i = K/D1_i, n_i = K/D2_i)."""


class SweepIn(BaseModel):
    """One swept parameter: `steps` equally spaced values from `from` to `to`, both included."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)

    name: str = Field(
        description="a parameter of the model: two-body m1, m2, n1, n2 (dimensionless, seed 001); rigid-body "
        "A, B, C (kg m^2)",
        examples=["m1"],
    )
    start: Exact = Field(alias="from", description="first value, in the parameter's units")
    stop: Exact = Field(alias="to", description="last value, in the parameter's units")
    steps: int = Field(ge=1, le=500, description="number of values from `from` to `to`, both included")

    @model_validator(mode="after")
    def _range(self):
        if self.steps > 1 and self.start == self.stop:
            raise ValueError("from and to must differ when steps > 1")
        return self


class PhysicalBaseIn(Strict):
    """A physical two-body request (SI: kg, m, kg m^2): the point the swept fields start from."""

    body1: HingedBodyIn = Field(
        description="body 1: mass kg, principal moments kg m^2, hinge at (a1, 0, 0) m"
    )
    body2: HingedBodyIn = Field(
        description="body 2: mass kg, principal moments kg m^2, hinge at (a2, 0, 0) m"
    )

    def leaves(self) -> dict:
        """Every numeric field by its path: body1.mass, body1.inertia.A, ..., body2.hinge."""
        out = {}
        for i, b in ((1, self.body1), (2, self.body2)):
            out[f"body{i}.mass"] = b.mass
            for k in "ABC":
                out[f"body{i}.inertia.{k}"] = getattr(b.inertia, k)
            out[f"body{i}.hinge"] = b.hinge
        return out


class AtlasRequest(BaseModel):
    """A model, its fixed parameters, one or two sweeps; `refine` bisections of each boundary."""

    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [EXAMPLE, PHYSICAL_EXAMPLE]})

    model: Literal["two-body", "rigid-body", "chain"] = Field(
        description="two-body: seed 001's dimensionless m1, m2, n1, n2 (and coupling_sign); rigid-body: the "
        "principal moments A, B, C, kg m^2; chain: the numeric fields of `chain`, by path"
    )
    fixed: dict[str, Exact] = Field(
        default_factory=dict,
        description="the parameters not swept, by name, in their units (none with `base`: it fixes them)",
    )
    base: PhysicalBaseIn | None = Field(
        None,
        description="two-body only: a physical request whose fields are swept by path instead of m1, m2, n1, n2: "
        "sweep names body1.mass, body1.inertia.A|B|C, body1.hinge, the same for body2 (kg, kg m^2, m); the "
        "fields not swept keep their base values, verdicts are physical, bifurcation values are in the swept "
        "field's units (exact roots of seed 001's conditions composed with m_i = K/D1_i, n_i = K/D2_i)",
    )
    chain: ChainRequest | None = Field(
        None,
        description="model chain: the chain description of /v1/chain/equilibria whose numeric fields are swept by "
        "path (bodies counted from 0): bodies[i].mass, bodies[i].inertia.A|B|C or bodies[i].inertia_tensor[a][b] "
        "(a <= b), bodies[i].prev[k], bodies[i].next[k] (kg, kg m^2, m); the fields not swept keep their values",
    )
    sweep: list[SweepIn] = Field(min_length=1, max_length=2, description="one or two swept parameters")
    coupling_sign: StrictInt = Field(
        1, description="two-body: the sign of K = M a1 a2, 1 or -1 (verdicts depend on it)"
    )
    refine: int = Field(3, ge=0, le=12, description="bisections of each edge where the count changes")
    margins: bool = Field(
        False,
        description="also map margins: each point gets `margins` (and the CSV its columns) with certified intervals "
        "[lo, hi]: smallest_stable_hessian_eigenvalue (the smallest Hessian eigenvalue among the stable equilibria, "
        "where the energy test is closest to failing), largest_growth_rate (among the unstable ones; null if one "
        "has no certified rate, e.g. dimensionless input), smallest_krein_gap (the smallest gap between frequencies "
        "of opposite Krein signature among the linearly_stable ones); null where no equilibrium has that margin. "
        "Units as in the equilibria answers' `stability.margin`",
    )
    probe: bool = Field(
        True,
        description="also solve at each rational root of a known bifurcation condition between grid neighbours "
        "(finds values where the count changes only at the value itself, such as m1 m2 = 4)",
    )

    @model_validator(mode="after")
    def _parameters(self):
        swept = [s.name for s in self.sweep]
        if self.model == "chain" or self.chain is not None:
            return self._chain(swept)
        if self.base is not None:
            return self._physical(swept)
        names = MODEL_PARAMETERS[self.model]
        for n in list(self.fixed) + swept:
            if n not in names:
                raise ValueError(
                    f"{n!r} is not a parameter of {self.model} (its parameters: {', '.join(names)})"
                )
        if len(set(swept)) != len(swept):
            raise ValueError("a parameter is swept twice")
        both = set(swept) & set(self.fixed)
        if both:
            raise ValueError(f"{sorted(both)[0]!r} is both fixed and swept")
        missing = [n for n in names if n not in self.fixed and n not in swept]
        if missing:
            raise ValueError(f"give a value (fixed) or a sweep for {', '.join(missing)}")
        if self.coupling_sign not in (1, -1):
            raise ValueError("coupling_sign must be 1 or -1")
        if self.model != "two-body" and self.coupling_sign != 1:
            raise ValueError("coupling_sign belongs to the two-body model")
        return self._within_size()

    def _within_size(self):
        """At most MAX_POINTS grid points."""
        size = 1
        for s in self.sweep:
            size *= s.steps
        if size > MAX_POINTS:
            raise ValueError(f"{size} grid points: at most {MAX_POINTS}")
        return self

    def _chain(self, swept: list[str]):
        if self.model != "chain" or self.chain is None:
            raise ValueError("chain (a chain description) and model chain go together")
        if self.fixed or self.base is not None or self.coupling_sign != 1:
            raise ValueError(
                "with chain, give no fixed, base or coupling_sign: the description fixes every field"
            )
        check_chain_sweep(self.chain, swept)
        return self._within_size()

    def _physical(self, swept: list[str]):
        if self.model != "two-body":
            raise ValueError("base (a physical request) belongs to the two-body model")
        if self.fixed:
            raise ValueError(
                "with base, give no fixed parameters: the base request fixes every field not swept"
            )
        if self.coupling_sign != 1:
            raise ValueError("with base, the sign of K follows from the hinges: give no coupling_sign")
        for n in swept:
            if n not in PHYSICAL_PATHS:
                raise ValueError(
                    f"{n!r} is not a field of the physical request (fields: {', '.join(PHYSICAL_PATHS)})"
                )
        if len(set(swept)) != len(swept):
            raise ValueError("a parameter is swept twice")
        return self._within_size()


class AtlasFigureRequest(AtlasRequest):
    """The atlas as a picture: a heat map of one count (one sweep: a step plot), bifurcation curves drawn."""

    format: Literal["svg", "png"] = Field("svg", description="the picture's format")
    show: Literal[
        "count",
        "stable",
        "linearly_stable",
        "unstable",
        "undetermined",
        "smallest_stable_hessian_eigenvalue",
        "largest_growth_rate",
        "smallest_krein_gap",
    ] = Field(
        "count",
        description="what the colour shows: the count of all real isolated equilibria or of one verdict, or a "
        "margin (the midpoint of its certified interval; blank where no equilibrium has it; see `margins`)",
    )


class CrossingOut(BaseModel):
    name: str = Field(description="the condition, e.g. 'm1 m2 = 1', or the swept parameter's name")
    source: str = Field(description="where the condition comes from (the paper's case and equation)")
    value: str = Field(description="the exact root of the condition on the boundary's segment")
    approx: float = Field(description="the root as a float, in the swept parameter's units")


class BoundaryOut(BaseModel):
    kind: Literal["change", "point"] = Field(
        description="change: the counts at the interval's ends differ; point: one exact value whose counts differ "
        "from both grid neighbours'"
    )
    axis: str = Field(description="the swept parameter the interval runs along")
    at: dict[str, str] = Field(description="the other swept parameter, fixed along this edge")
    interval: list[str] = Field(description="exact ends of an interval holding a change of count")
    interval_approx: list[float] = Field(description="the interval's ends as floats")
    counts: list[int] = Field(description="the real counts at the two ends")
    complex_counts: list[int] = Field(description="the complex counts (certified solutions) at the two ends")
    families: list[int] = Field(description="the numbers of positive-dimensional families at the two ends")
    crossings: list[CrossingOut] = Field(description="known conditions vanishing in the interval")
    solves: int = Field(description="solves spent bisecting this boundary")


class BifurcationOut(BaseModel):
    """A known condition met by at least one boundary, with every root found."""

    name: str = Field(description="the condition, e.g. 'm1 m2 = 1', or the swept parameter's name")
    source: str = Field(description="where the condition comes from (the paper's case and equation)")
    values: list[str] = Field(description="exact values (rationals as strings), in the parameter's units")
    approx: list[float] = Field(description="the values as floats")
    axes: list[str] = Field(
        default_factory=list, description="for each value, the swept parameter it is a value of (its units)"
    )


class SweepOut(BaseModel):
    name: str = Field(
        description="the swept parameter's name (a path such as body2.hinge for a physical atlas)"
    )
    units: str = Field(description="its units: kg, kg m^2, m, or dimensionless")
    values: list[str] = Field(description="exact values (rationals as strings), in the parameter's units")


class AtlasResponse(BaseModel):
    model: str = Field(description="two-body or rigid-body")
    fixed: dict[str, str] = Field(description="the fixed parameters, exact")
    sweep: list[SweepOut]
    shape: list[int] = Field(description="grid size along each swept parameter")
    points: list[dict] = Field(
        description="one per grid point: the swept values under their names (numbers), `exact` (strings), `count`, "
        "`complete`, `complex_count`, `degree`, `families`, `by_verdict`, `by_alignment`, `excluded`; with "
        "`margins: true` also `margins` (certified intervals, see the request's `margins`)"
    )
    boundaries: list[BoundaryOut]
    bifurcations: list[BifurcationOut]
    unexplained_boundaries: int = Field(description="boundaries no known condition explains")
    complete: bool = Field(description="every point's solve was proven complete")
    computed: int = Field(description="solves run for this answer")
    cached: int = Field(description="points read from the store")
    notes: list[str] = Field(description="what the answer does not settle, and why")
    seconds: float = Field(description="wall time of the computation on the server, s")

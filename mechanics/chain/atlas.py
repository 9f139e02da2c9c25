"""Chains swept by the atlas: any numeric field of a chain description, by its path, one point one chain solve.

Paths follow the request (schemas.chain.ChainRequest): `bodies[i].mass` (kg), `bodies[i].inertia.A|B|C` or
`bodies[i].inertia_tensor[a][b]` with a <= b (kg m^2; the tensor is symmetric, [b][a] is the same field),
`bodies[i].prev[k]`, `bodies[i].next[k]` (m), bodies counted from 0 in chain order; `planar` (1 or 0) is fixed by the
description. A point is `solve_chain` with the chain's verdicts (kinetic energy of the chain), counted as
mechanics.atlas.spec.point_count does; a point whose values are not a body (a mass <= 0, moments breaking the
triangle inequalities) is excluded, not solved. The only closed-form conditions known for chains are a body's two
equal moments (a free turn when its hinge points lie on that axis); other changes of count are located by bisection.
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction

import sympy

from mechanics.atlas.spec import Condition, Params, PointCount, excluded, point_count
from mechanics.chain.cost import chain_cost
from mechanics.chain.model import MAX_BODIES, ChainBody, ChainModel, Tensor, Vector
from mechanics.chain.solve import solve_chain
from mechanics.chain.stability import chain_verdicts
from mechanics.core.geometry.parameters import is_a_body

PATH = re.compile(
    r"bodies\[(?P<i>\d)\]\.(?:(?P<mass>mass)|inertia\.(?P<moment>[ABC])|inertia_tensor\[(?P<a>\d)\]\[(?P<b>\d)\]"
    r"|(?P<hinge>prev|next)\[(?P<k>\d)\])"
)
"""One numeric field of a chain description, by its path."""

UNITS = {"mass": "kg", "moment": "kg m^2", "a": "kg m^2", "hinge": "m"}

UNMEASURED_POINT_SECONDS = 1.0e6
"""A point of a structure no measured solve of which has finished (mechanics.chain.cost: inf), as a finite cost:
over any synchronous budget and any job time limit, and printable in a 413."""


def parse(path: str) -> re.Match | None:
    """The parts of a field's path, or None when it is not one (indices checked by `chain_model`)."""
    return PATH.fullmatch(path)


def units(path: str) -> str:
    """kg, kg m^2 or m: the units of a field of the description."""
    m = parse(path)
    if m is None:
        return "dimensionless"
    return next(UNITS[g] for g in ("mass", "moment", "a", "hinge") if m.group(g) is not None)


def not_a_body(J: tuple[tuple[Fraction, ...], ...]) -> str | None:
    """Why J is no body's inertia tensor: tr(J)/2 I - J (the second moment of mass) has a negative principal minor."""
    return None if is_a_body(J) else "is not a body's (negative moments, or the triangle inequalities broken)"


def chain_model(p: Params) -> ChainModel | str:
    """The chain a point describes, or why it describes none."""
    fields: dict[int, dict] = {}
    for path, v in p.items():
        if path == "planar":
            continue
        m = parse(path)
        if m is None:
            raise KeyError(f"{path!r} is not a field of a chain description")
        f = fields.setdefault(int(m["i"]), {"prev": [None] * 3, "next": [None] * 3, "J": {}})
        if m["mass"]:
            f["mass"] = v
        elif m["moment"]:
            f["J"][("ABC".index(m["moment"]),) * 2] = v
        elif m["a"] is not None:
            a, b = int(m["a"]), int(m["b"])
            f["J"][(a, b)] = f["J"][(b, a)] = v
        else:
            f[m["hinge"]][int(m["k"])] = v
    n = len(fields)
    if sorted(fields) != list(range(n)) or not 1 <= n <= MAX_BODIES:
        raise KeyError(f"a chain's bodies are numbered 0 to N - 1 (N <= {MAX_BODIES}), got {sorted(fields)}")
    bodies = []
    for i in range(n):
        f = fields[i]
        if f["mass"] <= 0:
            return f"bodies[{i}].mass = {f['mass']}: a mass must be positive"
        J = _tensor(f["J"])
        why = not_a_body(J)
        if why:
            return f"bodies[{i}]'s inertia {why}"
        vec = lambda v: None if v[0] is None else tuple(v)  # noqa: E731
        bodies.append(ChainBody(f["mass"], J, vec(f["prev"]), vec(f["next"])))
    return ChainModel(tuple(bodies), bool(p.get("planar", 0)))


def _tensor(entries: dict[tuple[int, int], Fraction]) -> Tensor:
    """The inertia tensor from its swept or fixed entries (a missing one is 0)."""

    def row(a: int) -> Vector:
        return (
            entries.get((a, 0), Fraction(0)),
            entries.get((a, 1), Fraction(0)),
            entries.get((a, 2), Fraction(0)),
        )

    return (row(0), row(1), row(2))


def count_chain(p: Params) -> PointCount:
    """One chain (fields of the description by path): solve, verdicts, counts."""
    start = time.perf_counter()
    model = chain_model(p)
    if isinstance(model, str):
        return excluded(model)
    answer = solve_chain(model)
    return point_count(answer, [v.verdict for v in chain_verdicts(answer)], start)


def point_seconds(p: Params) -> float:
    """The model's seconds of one point: the cost of the same chain request (mechanics.chain.cost), finite."""
    model = chain_model(p)
    if isinstance(model, str):
        return 0.01
    seconds = chain_cost(model).seconds
    return UNMEASURED_POINT_SECONDS if math.isinf(seconds) else seconds


def _equal_moments() -> tuple[Condition, ...]:
    """Two equal principal moments of one body (bodies[i].inertia.*): with its hinge points on the axis between them
    the body turns freely about it (families: mechanics.chain.model.symmetry_axis)."""
    out = []
    for i in range(MAX_BODIES):
        s = {k: sympy.Symbol(f"bodies[{i}].inertia.{k}") for k in "ABC"}
        for a, b, axis in (("B", "C", "x"), ("C", "A", "y"), ("A", "B", "z")):
            out.append(
                Condition(
                    f"bodies[{i}].inertia.{a} = bodies[{i}].inertia.{b}",
                    s[a] - s[b],
                    f"two equal moments: with its hinge points on its {axis} axis the body turns freely about it "
                    "(families)",
                )
            )
    return tuple(out)


CHAIN_CONDITIONS = _equal_moments()


@dataclass(frozen=True)
class ChainAtlas:
    """Chains as the atlas sweeps them (mechanics.atlas.spec.AtlasModel); the fields are the description's paths."""

    name: str = "chain"
    parameters: tuple[str, ...] = ()
    defaults: Mapping[str, Fraction] = field(default_factory=dict)
    seconds_per_point: Callable[[Params], float] = point_seconds
    conditions: tuple[Condition, ...] = CHAIN_CONDITIONS

    def count(self, p: Params) -> PointCount:
        return count_chain(p)


CHAIN_ATLAS = ChainAtlas()

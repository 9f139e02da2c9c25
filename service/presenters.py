"""Library results -> response models (the one place that knows both).

An equilibrium of an answer is validated in one call from plain values (`angles_fields`, `alignment_fields`,
`matrix`, ...): its parts as models of their own, each validated apart, cost most of building a large answer (issue
29). One verdict is one `Stability`, shared by the equilibria of its orbit, and one alignment one `AlignmentOut`
(`shared`). The two-body pipeline builds its equilibria from values of their fields' types by construction,
not validated again (`angles_out`, `schemas.trusted`; issue 29, item 7).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Sequence
from fractions import Fraction
from functools import lru_cache
from typing import TypeVar

import numpy as np

from groebner import Component
from mechanics.core.geometry import feasibility as F
from mechanics.core.geometry.alignment import Alignment
from mechanics.core.geometry.orientation import Angles
from mechanics.core.geometry.quaternion import quaternion
from mechanics.core.numbers.intervals import mid
from mechanics.core.verdicts.families import FamilyJudgement, NotJudged
from mechanics.core.verdicts.scope import Scope
from schemas.common import (
    AlignmentOut,
    AnglesOut,
    Certificate,
    CompletenessOut,
    FamilyOut,
    FeasibilityOut,
    ScopeOut,
    ShapeOut,
    Stability,
    equivalent_sides,
    selected,
)
from schemas.trusted import trusted

T = TypeVar("T")
M = TypeVar("M")

CERTIFICATE_METHOD = (
    "exact reduced Groebner basis over Q (degrevlex, FLINT) -> deg I = dim Q[x]/I; "
    "eigenvectors of a multiplication matrix -> Newton -> Krawczyk test in ball arithmetic (arb/acb)"
)
EXACT_METHOD = (
    "solutions split by zero pattern (every solution in exactly one stratum); each stratum in invariant "
    "coordinates of its sign group, reduced Groebner basis over Q (FLINT), rational univariate representation, "
    "roots isolated by FLINT; coordinates as arb/acb balls; simplicity by det J in ball arithmetic"
)


def _itself(x: Hashable) -> Hashable:
    """An item that is its own key (`shared`)."""
    return x


def matrix(m) -> list[list[float]]:
    """A 3 x 3 matrix as nested lists of floats, -0.0 written 0.0."""
    return (np.asarray(m, dtype=float) + 0.0).tolist()


def matrices(ms: Sequence) -> list[list[list[float]]]:
    """`matrix` of each of these 3 x 3 matrices, converted at once (an answer's thousands in one numpy call): each
    distinct matrix is listed once and its lists are shared by the equal ones (a two-body answer's 2304 matrices
    hold about 250 distinct ones), as the verdicts' models are (`stabilities`); nothing writes to them."""
    # + 0.0: no -0.0 left, so equal matrices have equal bytes
    flat = np.asarray(ms, dtype=float).reshape(len(ms), 3, 3) + 0.0
    seen: dict[bytes, list[list[float]]] = {}
    out = []
    for m in flat:
        key = m.tobytes()
        listed = seen.get(key)
        if listed is None:
            listed = seen[key] = m.tolist()
        out.append(listed)
    return out


def quaternion_out(R) -> list[float]:
    """The unit quaternion [w, x, y, z] (w > 0) of a listed direction-cosine matrix R: R(q) = R (v_orbital = q v_body q*)."""
    return list(quaternion(R))


def quaternions_out(listed: Sequence[list[list[float]]]) -> list[list[float]]:
    """`quaternion_out` of each listed matrix (`matrix`: floats, no -0.0), each distinct matrix computed once: the
    equilibria of an answer share few matrices (a signed permutation is one body's matrix at many of them), and
    `matrices` lists each once (so a matrix met again is first looked up by its lists' identity)."""
    seen: dict[tuple[float, ...], tuple[float, float, float, float]] = {}
    by_id: dict[int, tuple[float, float, float, float]] = {}  # ids of lists `listed` holds: alive throughout
    out = []
    for R in listed:
        q = by_id.get(id(R))
        if q is None:
            key = (*R[0], *R[1], *R[2])  # equal floats are equal matrices: no -0.0 (`matrix`)
            q = seen.get(key)
            if q is None:
                q = seen[key] = quaternion(R)
            by_id[id(R)] = q
        out.append(list(q))
    return out


def angles_fields(a: Angles) -> dict[str, float]:
    """Pitch, yaw and roll, the fields of an `AnglesOut`."""
    return {"pitch": a.pitch, "yaw": a.yaw, "roll": a.roll}


def angles_out(a: Angles) -> AnglesOut:
    """`angles_fields` as an `AnglesOut`, not validated again (`schemas.trusted`): three floats made floats here."""
    return trusted(AnglesOut, {"pitch": float(a.pitch), "yaw": float(a.yaw), "roll": float(a.roll)})


@lru_cache(maxsize=1024)
def _alignment_text(a: Alignment) -> tuple[str, tuple[tuple[str, tuple[str, ...]], ...]]:
    """An alignment's description and its pairs 'orbital||body' per body (few distinct ones per answer)."""
    axes = tuple((f"body{i}", tuple(f"{o}||{b}" for o, b in pairs)) for i, pairs in enumerate(a.axes, 1))
    return a.describe(), axes


def alignment_fields(a: Alignment) -> dict[str, object]:
    """The case, the description and the aligned pairs per body: the fields of an `AlignmentOut`."""
    description, axes = _alignment_text(a)
    return {"case": a.case, "description": description, "axes": dict(axes)}


def shared(items: Sequence[T], make: Callable[[T], M], key: Callable[[T], Hashable] = _itself) -> list[M]:
    """make(x) of each item, made once per distinct key(x) and shared by the items with that key: an answer's 576
    equilibria have a few dozen alignments and radii and a few hundred angles, and their models are only read (as
    a verdict's `Stability` is, `stabilities`)."""
    seen: dict[Hashable, M] = {}
    out = []
    for x in items:
        k = key(x)
        m = seen.get(k)
        if m is None:
            m = seen[k] = make(x)
        out.append(m)
    return out


def alignment_out(a: Alignment) -> AlignmentOut:
    """`alignment_fields` as an `AlignmentOut`, validated."""
    return AlignmentOut.model_validate(alignment_fields(a))


NOT_JUDGED = NotJudged("this model does not judge its families yet")


def _member_floats(member) -> dict[str, list[list[float]]]:
    return {f"body{i}": [[float(mid(x)) + 0.0 for x in row] for row in R] for i, R in enumerate(member, 1)}


def family_out(c: Component, scope: Scope, judgement: FamilyJudgement | None = None) -> FamilyOut:
    """A family as answered: its equations, a labelled member and its verdict (NotJudged when none was given)."""
    j = judgement if judgement is not None else FamilyJudgement(None, NOT_JUDGED)
    mats = _member_floats(j.member) if j.member is not None else None
    flat = [v for R in mats.values() for row in R for v in row] if mats is not None else None
    return FamilyOut(
        dimension=c.dimension,
        equations=list(c.equations),
        zero_coordinates=list(c.zero_variables),
        member=flat if flat is not None else (list(c.real_sample) if c.real_sample is not None else None),
        member_direction_cosines=mats,
        stability=stability_out(j.verdict, scope),
    )


HOMOTOPY_METHOD = (
    "certified homotopy continuation: every path's end refined and proven by Krawczyk's test in acb ball arithmetic "
    "on the exact system over Q (a box holding exactly one solution; a conjugation-symmetric box a real one)"
)


def certificate(
    complete: bool,
    count: int,
    complex_count: int,
    degree: int | None,
    method: str = "basis",
    completeness=None,
    members: int = 0,
) -> Certificate:
    if method == "homotopy" and completeness is not None:
        record = CompletenessOut(
            method=completeness.method,
            bound=completeness.bound,
            certified=completeness.certified,
            proven=completeness.proven,
            evidence=completeness.evidence,
        )
        if completeness.proven:
            statement = (
                f"{complex_count} pairwise disjoint boxes each provably hold exactly one solution, and no input of "
                f"this structure has more than {completeness.bound} ({completeness.method}): no solution is missing; "
                f"{count} boxes are real"
            )
        else:
            on_slice = (
                f"; {members} real on the gauge slice, each the member of a family listed" if members else ""
            )
            statement = (
                f"{complex_count} pairwise disjoint boxes each provably hold exactly one solution ({count} real"
                f"{on_slice}): every listed equilibrium is certified; completeness is not proven "
                f"({completeness.certified} of N = {completeness.bound}, N by {completeness.method})"
            )
        return Certificate(method=HOMOTOPY_METHOD, statement=statement, completeness=record)
    if method == "strata" and complete:
        statement = (
            f"every stratum solved exactly: {complex_count} distinct solutions, each in a ball that provably holds it, "
            f"their multiplicities adding up to deg I = {degree}: no solution is missing; {count} are real"
        )
        return Certificate(method=EXACT_METHOD, statement=statement)
    if method == "strata" and degree is None:
        statement = (
            "the solution set is not finite: every stratum by zero pattern is solved exactly; the finite ones give the "
            f"{complex_count} isolated solutions listed ({count} real), the others are the families listed"
        )
        return Certificate(method=EXACT_METHOD, statement=statement)
    if method == "strata":
        statement = (
            f"every stratum solved exactly: all {complex_count} distinct solutions are listed, but the multiplicities "
            "of some are not determined (see notes)"
        )
        return Certificate(method=EXACT_METHOD, statement=statement)
    if complete:
        statement = (
            f"{complex_count} pairwise disjoint boxes each provably hold exactly one solution, and the ideal has "
            f"degree {degree}: no solution is missing, all are simple; {count} boxes are real"
        )
    elif degree is None:
        statement = "the solution set is not finite: the isolated equilibria listed are certified, completeness is not proven"
    else:
        statement = (
            f"{complex_count} certified solutions of {degree} (with multiplicity): "
            "each listed equilibrium is certified, completeness is not proven"
        )
    return Certificate(method=CERTIFICATE_METHOD, statement=statement)


def chosen(items: list, select: str, feasible_only: bool = False) -> list:
    """The equilibria (response models with a `stability`) that pass `select`, in their order: whole equilibria are
    kept or dropped by their own verdict (shared within a symmetry orbit, so an orbit goes as a whole); with
    `feasible_only` also those not proven feasible are dropped."""
    return [
        e
        for e in items
        if selected(e.stability.verdict, select)
        and (not feasible_only or getattr(e, "feasible", None) is True)
    ]


NO_BOX = (
    "no equivalent box: a side would be zero (a thin rod or plate, B + C - A = 0 for an axis); give a shape"
)
INTERPENETRATION = (
    "interpenetration: some point deeper than TOLERANCE x (the larger of the two bodies' largest half sizes) inside "
    "two bodies at once, TOLERANCE = {tol:g}; touching (at a hinge, face on face, along an edge) is feasible. Bodies "
    "placed by their hinge points; every pair is tested, neighbours or not. Boxes: separating-axis test of the boxes "
    "shrunk by the tolerance (exact up to rounding); cylinders: inscribed and circumscribed prisms, to {gap:g} of "
    "the radius"
)


def _box(sides: list[float]) -> F.Box:
    """The box of these full side lengths along x, y, z."""
    a, b, c = sides
    return F.Box((a / 2, b / 2, c / 2))


def shape_of(shape, mass, A, B, C, principal_axes=None) -> tuple[F.Shape | None, ShapeOut]:
    """The library shape of a body (its request `shape`, else the equivalent box of its mass and principal moments
    A, B, C about `principal_axes`, the body axes when None), and how the answer reports it."""
    if shape is not None and shape.box is not None:
        sides = [float(v) for v in shape.box]
        return _box(sides), ShapeOut(kind="box", box=sides)
    if shape is not None and shape.cylinder is not None:
        c = shape.cylinder
        out = ShapeOut(
            kind="cylinder", cylinder={"radius": float(c.radius), "length": float(c.length), "axis": c.axis}
        )
        return F.Cylinder(float(c.radius), float(c.length) / 2, "xyz".index(c.axis)), out
    squares = equivalent_sides(mass, A, B, C)
    if squares is None:
        return None, ShapeOut(kind=None, note=NO_BOX)
    sides = [math.sqrt(float(s)) for s in squares]
    note = None if principal_axes is None else "sides along the principal axes of the inertia tensor"
    return _box(sides), ShapeOut(kind="equivalent box", box=sides, note=note)


def feasibility_out(
    shapes: list[ShapeOut], feasible: Sequence[bool | None], feasible_only: bool
) -> FeasibilityOut:
    decided = all(s.kind is not None for s in shapes)
    return FeasibilityOut(
        shapes=shapes,
        feasible_count=sum(1 for f in feasible if f) if decided else None,
        feasible_only=feasible_only,
        rule=INTERPENETRATION.format(tol=F.TOLERANCE, gap=F.CYLINDER_GAP),
    )


def solution_fields(
    result, scope: Scope, count: int, listed: int | None = None, select: str = "all", judgements=None
) -> dict:
    """The fields every equilibria answer shares: counts (`count` of the whole set, `listed` of the answer's list),
    the proof, families (with `judgements`, one FamilyJudgement per family, else each NotJudged, judged in `scope`)
    and notes; checked against FIELD_RULES before they leave (`check_fields`).

    With families the solution set is not finite: `degree` (of a zero-dimensional ideal) is then null, and the degree
    of the system the engine solved (a gauge slice, or an ideal with positive-dimensional components) is a note."""
    notes = list(result.notes)
    degree = result.degree
    if result.families and degree is not None:
        notes.append(
            f"the system solved has degree {degree} (a gauge slice or the isolated part of an ideal with families): "
            "not a count of the equilibria, so `degree` is null"
        )
        degree = None
    completeness = getattr(result, "completeness", None)
    fields = dict(
        count=count,
        listed=count if listed is None else listed,
        select=select,
        complete=result.complete,
        isolated_complete=result.complete
        if getattr(result, "isolated_complete", None) is None
        else result.isolated_complete,
        complex_count=result.complex_count,
        degree=degree,
        certificate=certificate(
            result.complete,
            count,
            result.complex_count,
            degree,
            getattr(result, "method", "basis"),
            completeness,
            len(getattr(result, "family_members", ())) - getattr(result, "in_slice", 0),
        ),
        families=[
            family_out(f, scope, j)
            for f, j in zip(result.families, judgements or [None] * len(result.families), strict=True)
        ],
        notes=notes,
    )
    check_fields(fields)
    return fields


FIELD_RULES = (
    "listed <= count <= complex_count",
    "families -> degree is null and complete is false (the solution set is not finite)",
    "degree not null -> complex_count <= degree (distinct solutions against their count with multiplicity)",
    "complete -> isolated_complete",
    "complete without a completeness record -> degree not null (proven by the degree of the ideal)",
    "completeness record -> certified = complex_count and proven = complete",
)
"""The written rules that the counts, the proof flags and the families of every equilibria answer obey."""


class InconsistentAnswer(ArithmeticError):
    """An answer whose fields contradict each other (FIELD_RULES): a bug, never sent."""


def field_violations(fields: dict) -> list[str]:
    """The FIELD_RULES that `fields` (the shared fields of an answer) break; empty when it obeys them all."""
    count, listed, cc, degree = fields["count"], fields["listed"], fields["complex_count"], fields["degree"]
    complete, families, record = fields["complete"], fields["families"], fields["certificate"].completeness
    broken = []
    if not listed <= count <= cc:
        broken.append(FIELD_RULES[0])
    if families and (degree is not None or complete):
        broken.append(FIELD_RULES[1])
    if degree is not None and cc > degree:
        broken.append(FIELD_RULES[2])
    if complete and not fields["isolated_complete"]:
        broken.append(FIELD_RULES[3])
    if complete and record is None and degree is None:
        broken.append(FIELD_RULES[4])
    if record is not None and (record.certified != cc or record.proven != complete):
        broken.append(FIELD_RULES[5])
    return broken


def check_fields(fields: dict) -> None:
    """Raise InconsistentAnswer when the answer's fields break a rule of FIELD_RULES."""
    broken = field_violations(fields)
    if broken:
        raise InconsistentAnswer("the answer's fields contradict each other: " + "; ".join(broken))


def exact_text(v: Fraction | None) -> str | None:
    return None if v is None else str(v)


def scope_out(scope: Scope, coordinates, removed=()) -> ScopeOut:
    """What a verdict judges, over the coordinates its Hessian and pencil were formed in."""
    return ScopeOut(**scope.to_dict(list(coordinates), list(removed)))


def stability_out(v, scope: Scope) -> Stability:
    """A verdict as answered, with its scope (a NotJudged family verdict judges no coordinates)."""
    d = v.to_dict()
    rule = d.pop("rule")
    verdict = d.pop("verdict")
    margin = d.pop("margin", None)
    judged = scope_out(scope, d.get("coordinates", ()), d.get("removed_coordinates", ()))
    return Stability(verdict=verdict, rule=rule, scope=judged, margin=margin, evidence=d)


def stabilities(verdicts, scope: Scope) -> list[Stability]:
    """The response model of each verdict (a model's `verdicts`: one per equilibrium, shared within an orbit): one
    model per distinct verdict, shared as the verdict is."""
    out: dict[int, Stability] = {}
    for v in verdicts:
        if id(v) not in out:
            out[id(v)] = stability_out(v, scope)
    return [out[id(v)] for v in verdicts]

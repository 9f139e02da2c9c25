"""Library results -> response models (the one place that knows both)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from groebner import Component
from mechanics.core.alignment import Alignment
from mechanics.core.orientation import Angles
from mechanics.core.quaternion import quaternion
from schemas.common import AlignmentOut, AnglesOut, Certificate, FamilyOut, Stability, selected

CERTIFICATE_METHOD = (
    "exact reduced Groebner basis over Q (degrevlex, FLINT) -> deg I = dim Q[x]/I; "
    "eigenvectors of a multiplication matrix -> Newton -> Krawczyk test in ball arithmetic (arb/acb)"
)
EXACT_METHOD = (
    "solutions split by zero pattern (every solution in exactly one stratum); each stratum in invariant "
    "coordinates of its sign group, reduced Groebner basis over Q (FLINT), rational univariate representation, "
    "roots isolated by FLINT; coordinates as arb/acb balls; simplicity by det J in ball arithmetic"
)


def matrix(m: np.ndarray) -> list[list[float]]:
    return [[float(v) + 0.0 for v in row] for row in m]


def quaternion_out(R) -> list[float]:
    """The unit quaternion [w, x, y, z] (w > 0) of a listed direction-cosine matrix R: R(q) = R (v_orbital = q v_body q*)."""
    return list(quaternion(R))


def angles_out(a: Angles) -> AnglesOut:
    return AnglesOut(pitch=a.pitch, yaw=a.yaw, roll=a.roll)


def alignment_out(a: Alignment) -> AlignmentOut:
    return AlignmentOut(
        case=a.case,
        description=a.describe(),
        axes={f"body{i}": [f"{o}||{b}" for o, b in pairs] for i, pairs in enumerate(a.axes, 1)},
    )


def family_out(c: Component) -> FamilyOut:
    return FamilyOut(
        dimension=c.dimension,
        equations=list(c.equations),
        zero_coordinates=list(c.zero_variables),
        member=list(c.real_sample) if c.real_sample is not None else None,
    )


def certificate(
    complete: bool, count: int, complex_count: int, degree: int | None, method: str = "basis"
) -> Certificate:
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


def chosen(items: list, select: str) -> list:
    """The equilibria (response models with a `stability`) that pass `select`, in their order: whole equilibria are
    kept or dropped by their own verdict (shared within a symmetry orbit, so an orbit goes as a whole)."""
    return [e for e in items if selected(e.stability.verdict, select)]


def solution_fields(result, count: int, listed: int | None = None, select: str = "all") -> dict:
    """The fields every equilibria answer shares: counts (`count` of the whole set, `listed` of the answer's list),
    the proof, families and notes."""
    return dict(
        count=count,
        listed=count if listed is None else listed,
        select=select,
        complete=result.complete,
        isolated_complete=result.complete
        if getattr(result, "isolated_complete", None) is None
        else result.isolated_complete,
        complex_count=result.complex_count,
        degree=result.degree,
        certificate=certificate(
            result.complete, count, result.complex_count, result.degree, getattr(result, "method", "basis")
        ),
        families=[family_out(f) for f in result.families],
        notes=list(result.notes),
    )


def exact_text(v: Fraction | None) -> str | None:
    return None if v is None else str(v)


def stability_out(v) -> Stability:
    d = v.to_dict()
    rule = d.pop("rule")
    verdict = d.pop("verdict")
    margin = d.pop("margin", None)
    return Stability(verdict=verdict, rule=rule, margin=margin, evidence=d)


def stabilities(verdicts) -> list[Stability]:
    """The response model of each verdict (a model's `verdicts`: one per equilibrium, shared within an orbit)."""
    out: dict[int, Stability] = {}
    return [out.setdefault(id(v), stability_out(v)) for v in verdicts]

"""The two-body pipeline (seed 001): the request checked against the budget, solved, judged once per orbit, answered.

Free of the web framework, so that the CLI (`orbeq call`) runs it as the route does.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from fractions import Fraction

from mechanics.core.geometry import feasibility as F
from mechanics.core.geometry.orientation import Angles
from mechanics.two_body.equilibria import VARIABLES, TwoBodyEquilibria, TwoBodyEquilibrium, solve_two_body
from mechanics.two_body.family_verdicts import two_body_family_judgements
from mechanics.two_body.verdicts import SCOPE, two_body_verdicts
from schemas.common import AlignmentOut, AnglesOut, ShapeOut, Stability
from schemas.trusted import trusted
from schemas.two_body import (
    DirectionCosines,
    ParametersOut,
    TwoBodyEquilibriumOut,
    TwoBodyRequest,
    TwoBodyResponse,
)
from service import presenters as P
from service.budget import Budget
from service.cost import two_body_estimate
from service.inputs import coefficients_of, two_bodies
from service.progress import current_progress

Request = TwoBodyRequest
"""The request this pipeline answers."""

ANSWER_OPTIONS = {"select", "feasible_only"}
"""Request fields that choose what the answer lists, not what is solved: not part of `parameters.input`."""


HINGE_INSIDE = (
    "the hinge (a_i, 0, 0) lies inside this shape: where it lies inside the other body too, every orientation "
    "interpenetrates"
)


def shapes_of(req: TwoBodyRequest) -> list[tuple[F.Shape | None, ShapeOut]] | None:
    """Each body's shape for feasibility (given, or its equivalent box), and how the answer reports it; None for
    dimensionless input (it has no geometry)."""
    bodies = req.bodies()
    if bodies is None:
        return None
    out = []
    for b in bodies:
        shape, shown = P.shape_of(b.shape, b.mass, b.inertia.A, b.inertia.B, b.inertia.C)
        if shape is not None and F.inside(shape, (float(b.hinge), 0.0, 0.0)):
            shown = shown.model_copy(update={"note": HINGE_INSIDE})
        out.append((shape, shown))
    return out


def feasible_of(
    req: TwoBodyRequest, shapes: list[tuple[F.Shape | None, ShapeOut]] | None, equilibria
) -> Sequence[bool | None]:
    """`feasible` of each equilibrium: the two bodies (shapes) joined at the hinge, body i's at (a_i, 0, 0)."""
    bodies = req.bodies()
    s1, s2 = (None, None) if shapes is None else (shapes[0][0], shapes[1][0])
    if bodies is None or s1 is None or s2 is None:
        return [None] * len(equilibria)
    b1, b2 = bodies
    hinges = ((float(b1.hinge), 0.0, 0.0), (float(b2.hinge), 0.0, 0.0))
    return F.hinged_pairs_feasible((s1, s2), [e.R1 for e in equilibria], [e.R2 for e in equilibria], hinges)


def _ratio(K: Fraction, D: Fraction) -> Fraction | None:
    return None if D == 0 else K / D


def equilibrium_out(
    e: TwoBodyEquilibrium,
    verdict: Stability,
    feasible: bool | None,
    cosines: DirectionCosines,
    radius: DirectionCosines,
    quaternions: Sequence[list[float]],
    angles: Sequence[AnglesOut],
    alignment: AlignmentOut,
) -> TwoBodyEquilibriumOut:
    """One equilibrium as answered, from its parts made for the whole answer at once (`equilibria_out`): its
    direction cosines and radii, the quaternions of R1, R2, the angles of both bodies and its alignment's model.

    Not validated again (`schemas.trusted`, issue 29 item 7), since every value is of its field's type by
    construction: the matrices lists of lists of Python floats (`P.matrices`: numpy's `tolist`), the quaternions
    lists of floats (`P.quaternions_out`), the angles floats (`P.angles_out`), the zeros names from VARIABLES, the
    multiplicity an int or None, `feasible` a bool or None, and the verdict and alignment models validated when
    made. The answer is compared byte for byte with the validated one (tests/service/test_answer_cost.py) and read
    back by its schema (tests/service/test_answer_trusted.py)."""
    q1, q2 = quaternions
    a1, a2 = angles
    m = e.point.multiplicity
    return trusted(
        TwoBodyEquilibriumOut,
        {
            "direction_cosines": cosines,
            "radius": radius,
            "exact_zeros": [VARIABLES[i] for i in e.point.zeros],
            "multiplicity": None if m is None else int(m),
            "angles": {"body1": a1, "body2": a2},
            "quaternion": {"body1": q1, "body2": q2},
            "alignment": alignment,
            "stability": verdict,
            "feasible": None if feasible is None else bool(feasible),
        },
    )


def angles_key(a: Angles) -> tuple[float, ...]:
    """Angles that are written alike: equal floats with equal signs (0.0 == -0.0, but the JSON tells them apart)."""
    return (
        a.pitch,
        a.yaw,
        a.roll,
        math.copysign(1.0, a.pitch),
        math.copysign(1.0, a.yaw),
        math.copysign(1.0, a.roll),
    )


def _cosines(listed: Sequence[list[list[float]]]) -> DirectionCosines:
    """Two listed matrices (`P.matrices`) as the bodies' `DirectionCosines`, not validated again (`schemas.trusted`)."""
    return trusted(DirectionCosines, {"body1": listed[0], "body2": listed[1]})


def equilibria_out(
    eqs: Sequence[TwoBodyEquilibrium], verdicts: Sequence[Stability], feasible: Sequence[bool | None]
) -> list[TwoBodyEquilibriumOut]:
    """`equilibrium_out` of each equilibrium, their matrices converted in one call, each distinct matrix's
    quaternion computed once, and each distinct pair of radii, angle triple and alignment made into a model once
    (`P.matrices`, `P.quaternions_out`, `P.shared`)."""
    if not eqs:
        return []
    n = len(eqs)
    mats = P.matrices([m for e in eqs for m in (e.R1, e.R2, e.radius1, e.radius2)])
    quats = P.quaternions_out([R for k in range(n) for R in mats[4 * k : 4 * k + 2]])
    pairs = [mats[4 * k : 4 * k + 2] for k in range(n)]
    radii = P.shared(  # equal matrices are one list (`P.matrices`): a pair of radii by its lists' identities
        [mats[4 * k + 2 : 4 * k + 4] for k in range(n)], _cosines, key=lambda r: (id(r[0]), id(r[1]))
    )
    angles = P.shared([a for e in eqs for a in (e.angles1, e.angles2)], P.angles_out, key=angles_key)
    alignments = P.shared([e.alignment for e in eqs], P.alignment_out)
    return [
        equilibrium_out(
            e, v, f, _cosines(pairs[k]), radii[k], quats[2 * k : 2 * k + 2], angles[2 * k : 2 * k + 2], a
        )
        for k, (e, v, f, a) in enumerate(zip(eqs, verdicts, feasible, alignments, strict=True))
    ]


def response_of(req: TwoBodyRequest, result: TwoBodyEquilibria, seconds: float) -> TwoBodyResponse:
    c = result.coefficients
    params = ParametersOut(
        D1=[str(v) for v in c.D1],
        D2=[str(v) for v in c.D2],
        D3=[str(v) for v in c.D3],
        K=str(c.K),
        m=[P.exact_text(_ratio(c.K, d)) for d in c.D1],
        n=[P.exact_text(_ratio(c.K, d)) for d in c.D2],
        input=req.model_dump(mode="json", exclude_none=True, exclude=ANSWER_OPTIONS),
    )
    bodies = two_bodies(req)
    eqs = result.equilibria
    verdicts = P.stabilities(two_body_verdicts(result, bodies), SCOPE)
    shapes = shapes_of(req)
    feasible = feasible_of(req, shapes, eqs)
    items = equilibria_out(eqs, verdicts, feasible)
    listed = P.chosen(items, req.select, req.feasible_only)
    return TwoBodyResponse(
        parameters=params,
        feasibility=None
        if shapes is None
        else P.feasibility_out([o for _, o in shapes], feasible, req.feasible_only),
        equilibria=listed,
        **P.solution_fields(
            result, SCOPE, len(items), len(listed), req.select, two_body_family_judgements(result, bodies)
        ),
        seconds=round(seconds, 3),
    )


def answer(req: TwoBodyRequest, budget: Budget) -> TwoBodyResponse:
    """The two-body pipeline: the budget checked against the estimate, solve, one verdict per orbit, the answer."""
    coefficients = coefficients_of(req)
    cost = two_body_estimate(coefficients)
    budget.require(cost.seconds, f"a two-body solve at {cost.case}")
    start = time.perf_counter()
    result = solve_two_body(coefficients, progress=current_progress())
    return response_of(req, result, time.perf_counter() - start)

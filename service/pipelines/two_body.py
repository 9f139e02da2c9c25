"""The two-body pipeline (seed 001): the request checked against the budget, solved, judged once per orbit, answered.

Free of the web framework, so that the CLI (`orbeq call`) runs it as the route does.
"""

from __future__ import annotations

import time
from fractions import Fraction

from mechanics.core import feasibility as F
from mechanics.two_body.equilibria import VARIABLES, TwoBodyEquilibria, solve_two_body
from mechanics.two_body.family_verdicts import two_body_family_judgements
from mechanics.two_body.verdicts import SCOPE, two_body_verdicts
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


def shapes_of(req: TwoBodyRequest):
    """Each body's shape for feasibility (given, or its equivalent box), and how the answer reports it."""
    out = []
    for b in (req.body1, req.body2):
        shape, shown = P.shape_of(b.shape, b.mass, b.inertia.A, b.inertia.B, b.inertia.C)
        if shape is not None and F.inside(shape, (float(b.hinge), 0.0, 0.0)):
            shown = shown.model_copy(update={"note": HINGE_INSIDE})
        out.append((shape, shown))
    return out


def feasible_of(req: TwoBodyRequest, shapes, equilibria) -> list[bool | None]:
    """`feasible` of each equilibrium: the two bodies (shapes) joined at the hinge, body i's at (a_i, 0, 0)."""
    if shapes is None or any(s is None for s, _ in shapes):
        return [None] * len(equilibria)
    pair = (shapes[0][0], shapes[1][0])
    hinges = ((float(req.body1.hinge), 0.0, 0.0), (float(req.body2.hinge), 0.0, 0.0))
    return F.hinged_pairs_feasible(pair, [e.R1 for e in equilibria], [e.R2 for e in equilibria], hinges)


def _ratio(K: Fraction, D: Fraction) -> Fraction | None:
    return None if D == 0 else K / D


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
    shapes = shapes_of(req) if req.dimensionless is None else None
    feasible = feasible_of(req, shapes, eqs)
    items = [
        TwoBodyEquilibriumOut(
            direction_cosines=DirectionCosines(body1=P.matrix(e.R1), body2=P.matrix(e.R2)),
            radius=DirectionCosines(body1=P.matrix(e.radius1), body2=P.matrix(e.radius2)),
            exact_zeros=[VARIABLES[i] for i in e.point.zeros],
            multiplicity=e.point.multiplicity,
            angles={"body1": P.angles_out(e.angles1), "body2": P.angles_out(e.angles2)},
            quaternion={"body1": P.quaternion_out(e.R1), "body2": P.quaternion_out(e.R2)},
            alignment=P.alignment_out(e.alignment),
            stability=v,
            feasible=f,
        )
        for e, v, f in zip(eqs, verdicts, feasible)
    ]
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

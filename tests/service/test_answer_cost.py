"""What building an answer costs beyond its solve (issue 29): each verdict converted once, the parts of an equilibrium
as plain values validated in one call, and the answer still its schema's."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import pytest
from pydantic import ValidationError

from mechanics.core.geometry.alignment import Alignment
from mechanics.core.verdicts.families import NotJudged
from mechanics.rigid_body.verdicts import SCOPE
from schemas.common import AlignmentOut
from schemas.rigid_body import EXAMPLE, RigidBodyRequest, RigidBodyResponse
from service import presenters as P
from service.jobs.in_process import run_aside
from service.pipelines.rigid_body import answer


@dataclass
class CountedVerdict:
    """A verdict that counts how often it is converted."""

    reason: str
    calls: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        self.calls.append(self.reason)
        return NotJudged(self.reason).to_dict()


def test_each_verdict_is_converted_once_and_shared():
    """The verdicts of an orbit are one object: one Stability for them all, converted once, not once per member."""
    a, b = CountedVerdict("a"), CountedVerdict("b")
    out = P.stabilities([a, a, b, a, b], SCOPE)
    assert (a.calls, b.calls) == (["a"], ["b"])
    assert out[0] is out[1] is out[3] and out[2] is out[4] and out[0] is not out[2]
    assert [s.evidence["reason"] for s in out] == ["a", "a", "b", "a", "b"]


def test_matrix_is_floats_without_negative_zero():
    m = np.array([[-0.0, 1.0, 0.5], [0.0, -0.0, -1.0], [2.0, 3.0, 4.0]])
    out = P.matrix(m)
    assert out == [[0.0, 1.0, 0.5], [0.0, 0.0, -1.0], [2.0, 3.0, 4.0]]
    assert all(type(v) is float for row in out for v in row)
    assert "-0.0" not in json.dumps(out)
    assert P.matrix([[Fraction(1, 2), 0, 0], [0, 1, 0], [0, 0, 1]])[0][0] == 0.5


def test_alignment_fields_are_fresh_and_validate():
    a = Alignment(axes=((("Y", "y"), ("Z", "z")), ()), case="mixed")
    first = P.alignment_fields(a)
    first["axes"]["body1"] = ("X||x",)
    again = AlignmentOut.model_validate(P.alignment_fields(a))
    assert again.axes == {"body1": ["Y||y", "Z||z"], "body2": []}
    assert again.description == a.describe() and again.case == "mixed"


def test_an_equilibrium_is_still_validated(monkeypatch):
    """Built from plain values in one call, each equilibrium is still checked against its schema."""
    monkeypatch.setattr(P, "quaternion_out", lambda R: ["not a number", 0.0, 0.0, 0.0])
    with pytest.raises(ValidationError, match="quaternion"):
        answer(RigidBodyRequest.model_validate(EXAMPLE))


def test_the_answer_round_trips_through_its_schema():
    """The answer's JSON read back by its schema is the same JSON (no field built outside the schema's types)."""
    text = answer(RigidBodyRequest.model_validate(EXAMPLE)).model_dump_json()
    assert RigidBodyResponse.model_validate_json(text).model_dump_json() == text


class Loud:
    """A result that counts how often it is formatted with repr."""

    def __init__(self) -> None:
        self.reprs = 0

    def __repr__(self) -> str:
        self.reprs += 1
        return "Loud()"


def test_an_answer_posted_in_process_is_never_formatted():
    """asyncio.run in the main thread (a forked child's) formats its main task, result included, with repr when it
    restores SIGINT: a large answer cost 0.05 s of CPU per request that way."""
    loud = Loud()

    async def main() -> Loud:
        return loud

    assert run_aside(main) is loud and loud.reprs == 0


def test_the_two_body_answer_is_the_plain_one():
    """Matrices converted in one call and each distinct matrix's quaternion computed once (issue 29, item 7): the
    answer's equilibria are, byte for byte, those built one by one from the verdict judged at each of them."""
    from mechanics.core.geometry.orientation import ball_matrix
    from mechanics.two_body.equilibria import VARIABLES, solve_two_body
    from mechanics.two_body.verdicts import SCOPE as TWO_BODY_SCOPE
    from mechanics.two_body.verdicts import physical_verdict
    from schemas.two_body import PHYSICAL_EXAMPLE, TwoBodyEquilibriumOut, TwoBodyRequest
    from service.inputs import coefficients_of, two_bodies
    from service.pipelines.two_body import feasible_of, response_of, shapes_of

    req = TwoBodyRequest.model_validate(PHYSICAL_EXAMPLE)
    result = solve_two_body(coefficients_of(req))
    bodies = two_bodies(req)
    assert bodies is not None
    got = response_of(req, result, 0.0)
    first: dict[
        int, object
    ] = {}  # one direct verdict per orbit (test_verdict_orbits: they are every member's)
    for e in result.equilibria:
        if e.point.orbit not in first:
            balls = ball_matrix(e.R1, e.radius1), ball_matrix(e.R2, e.radius2)
            first[e.point.orbit] = P.stability_out(physical_verdict(*bodies, *balls), TWO_BODY_SCOPE)
    feasible = feasible_of(req, shapes_of(req), result.equilibria)
    plain = [
        TwoBodyEquilibriumOut.model_validate(
            {
                "direction_cosines": {"body1": P.matrix(e.R1), "body2": P.matrix(e.R2)},
                "radius": {"body1": P.matrix(e.radius1), "body2": P.matrix(e.radius2)},
                "exact_zeros": [VARIABLES[i] for i in e.point.zeros],
                "multiplicity": e.point.multiplicity,
                "angles": {"body1": P.angles_fields(e.angles1), "body2": P.angles_fields(e.angles2)},
                "quaternion": {
                    "body1": P.quaternion_out(P.matrix(e.R1)),
                    "body2": P.quaternion_out(P.matrix(e.R2)),
                },
                "alignment": P.alignment_fields(e.alignment),
                "stability": first[e.point.orbit],
                "feasible": f,
            }
        )
        for e, f in zip(result.equilibria, feasible, strict=True)
    ]
    assert len(got.equilibria) == len(plain) == 576
    for a, b in zip(got.equilibria, plain, strict=True):
        assert a.model_dump_json() == b.model_dump_json()


def test_quaternions_of_equal_matrices_are_fresh_lists():
    R = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    out = P.quaternions_out([R, [list(row) for row in R], P.matrix(np.eye(3))])
    assert out[0] == out[1] == P.quaternion_out(R) and out[0] is not out[1]
    assert out[2] == [1.0, 0.0, 0.0, 0.0]
    assert P.matrices([np.array([[-0.0, 1, 0], [0, 0, 1], [1, 0, 0]])]) == [
        P.matrix([[-0.0, 1, 0], [0, 0, 1], [1, 0, 0]])
    ]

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

"""Models built from values the server made, not validated again (`schemas.trusted`; issue 29, item 7): the same
models and the same JSON as validated ones, every field required, and the two-body answer still its schema's."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import BaseModel, Field, PrivateAttr

from mechanics.core.geometry.alignment import Alignment
from mechanics.core.geometry.orientation import Angles
from mechanics.two_body.equilibria import solve_two_body
from schemas.common import AnglesOut
from schemas.trusted import trusted
from schemas.two_body import PHYSICAL_EXAMPLE, DirectionCosines, TwoBodyRequest, TwoBodyResponse
from service import presenters as P
from service.inputs import coefficients_of
from service.pipelines.two_body import response_of

MATRIX = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]


def test_a_trusted_model_is_the_validated_one():
    values = {"body1": MATRIX, "body2": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]}
    made, checked = trusted(DirectionCosines, dict(values)), DirectionCosines.model_validate(values)
    assert made == checked and type(made) is DirectionCosines
    assert made.model_dump_json() == checked.model_dump_json()
    assert made.model_fields_set == checked.model_fields_set == {"body1", "body2"}
    again = trusted(DirectionCosines, dict(values))
    assert made.model_fields_set is not again.model_fields_set  # each its own set


def test_every_field_and_no_other_is_required():
    with pytest.raises(TypeError, match="body2"):
        trusted(DirectionCosines, {"body1": MATRIX})
    with pytest.raises(TypeError, match="extra"):
        trusted(DirectionCosines, {"body1": MATRIX, "body2": MATRIX, "extra": 1})


class WithPrivate(BaseModel):
    x: int
    _seen: int = PrivateAttr(0)


class WithAlias(BaseModel):
    x: int = Field(alias="X")


@pytest.mark.parametrize("cls", [WithPrivate, WithAlias])
def test_models_it_cannot_build_as_model_construct_are_refused(cls):
    with pytest.raises(TypeError, match="model_validate"):
        trusted(cls, {"x": 1})


def test_a_value_of_another_type_warns_when_serialized():
    """What the round trip below relies on: pydantic warns of a trusted value that is not of its field's type."""
    with pytest.warns(UserWarning, match="Expected"):
        trusted(AnglesOut, {"pitch": "0.5", "yaw": 1.0, "roll": 0.0}).model_dump_json()


def test_angles_out_are_floats():
    out = P.angles_out(Angles(np.float64(0.5), 1, -0.25))
    assert out == AnglesOut(pitch=0.5, yaw=1.0, roll=-0.25)
    assert all(type(v) is float for v in (out.pitch, out.yaw, out.roll))


def test_equal_matrices_share_their_lists_and_stay_matrix():
    ms = [np.array(MATRIX), np.array([[-0.0, 1, 0], [-1, 0, 0], [0, 0, 1]]), np.eye(3)]
    out = P.matrices(ms)
    assert out == [P.matrix(m) for m in ms]
    assert out[0] is out[1] and out[2] is not out[0]  # -0.0 is 0.0: one matrix, listed once
    assert P.quaternions_out(out) == [P.quaternion_out(R) for R in out]


def test_each_distinct_alignment_is_one_model():
    a = Alignment(axes=((("Y", "y"),), ()), case="mixed")
    b = Alignment(axes=((("Z", "z"),), ()), case="mixed")
    out = P.shared([a, b, Alignment(axes=((("Y", "y"),), ()), case="mixed"), b], P.alignment_out)
    assert out[0] is out[2] and out[1] is out[3] and out[0] is not out[1]
    assert out[0].axes == {"body1": ["Y||y"], "body2": []}


@pytest.mark.filterwarnings("error")  # a value of another type than its field's warns as it is serialized
def test_the_two_body_answer_round_trips_through_its_schema():
    """Its JSON read back by its schema, every value checked, is the same JSON, and serializing it warns of no
    value of another type than its field's."""
    req = TwoBodyRequest.model_validate(PHYSICAL_EXAMPLE)
    text = response_of(req, solve_two_body(coefficients_of(req)), 0.0).model_dump_json()
    assert TwoBodyResponse.model_validate_json(text).model_dump_json() == text


def test_angles_are_shared_only_when_written_alike():
    """0.0 == -0.0, but the JSON tells them apart: angle triples are shared by their floats and signs."""
    from service.pipelines.two_body import angles_key

    angles = [Angles(0.0, 0.5, 1.0), Angles(-0.0, 0.5, 1.0), Angles(0.0, 0.5, 1.0)]
    out = P.shared(angles, P.angles_out, key=angles_key)
    assert out[0] is out[2] and out[0] is not out[1]
    assert [m.model_dump_json() for m in out[:2]] == [
        '{"pitch":0.0,"yaw":0.5,"roll":1.0}',
        '{"pitch":-0.0,"yaw":0.5,"roll":1.0}',
    ]

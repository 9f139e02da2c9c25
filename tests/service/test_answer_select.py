"""`select` and `quaternion` in every equilibria answer.

select: the listed equilibria are exactly those of select = all whose verdict passes, in the same order, while
`count`/`complete` keep speaking of the whole set; the stored-answer key tells the selections apart.
quaternion: q turns each body axis e_k onto column k of the listed direction-cosine matrix (v_orbital = q v q*),
checked by quaternion multiplication, independently of the matrix formula R(q).
"""

from __future__ import annotations

import hypothesis.strategies as st
import numpy as np
import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings

from schemas.chain import WORKED_EXAMPLE
from schemas.common import selected
from schemas.three_body import EXAMPLE as THREE_BODY_EXAMPLE
from schemas.two_body import PHYSICAL_EXAMPLE
from service.app import create_app
from service.jobs import answer_key

RIGID = "/v1/rigid-body/equilibria"
TWO = "/v1/two-body/equilibria"
THREE = "/v1/three-body-planar/equilibria"
CHAIN = "/v1/chain/equilibria"

ENDPOINTS = [
    (RIGID, {"inertia": {"A": 30, "B": 40, "C": 50}}),
    (TWO, PHYSICAL_EXAMPLE),
    (THREE, THREE_BODY_EXAMPLE),
    (CHAIN, WORKED_EXAMPLE),
]


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(), raise_server_exceptions=False) as c:
        yield c


def _answers(client, path, body):
    out = {}
    for select in ("all", "stable", "not-unstable"):
        r = client.post(path, json={**body, "select": select})
        assert r.status_code == 200, r.text
        out[select] = r.json()
    return out


def _check_selection(answers):
    whole = answers["all"]
    assert whole["listed"] == whole["count"] == len(whole["equilibria"]) and whole["select"] == "all"
    for select in ("stable", "not-unstable"):
        d = answers[select]
        expected = [e for e in whole["equilibria"] if selected(e["stability"]["verdict"], select)]
        assert d["equilibria"] == expected
        assert d["listed"] == len(expected) and d["select"] == select
        assert d["count"] == whole["count"] and d["complete"] == whole["complete"]
        assert d["families"] == whole["families"] and d["notes"] == whole["notes"]


def test_selected_by_verdict():
    verdicts = ("stable", "unstable", "linearly_stable", "undetermined")
    assert [v for v in verdicts if selected(v, "stable")] == ["stable"]
    assert [v for v in verdicts if selected(v, "not-unstable")] == [
        "stable",
        "linearly_stable",
        "undetermined",
    ]
    assert all(selected(v, "all") for v in verdicts)


@pytest.mark.parametrize("path,body", ENDPOINTS, ids=["rigid", "two-body", "three-body", "chain"])
def test_select_lists_the_subset_of_all_by_verdict(client, path, body):
    answers = _answers(client, path, body)
    _check_selection(answers)
    assert 0 < answers["stable"]["listed"] < answers["all"]["listed"]


def test_select_default_is_all_and_bad_select_is_422(client):
    body = {"inertia": {"A": 30, "B": 40, "C": 50}}
    assert client.post(RIGID, json=body).json()["select"] == "all"
    for path, body in ENDPOINTS:
        assert client.post(path, json={**body, "select": "stabel"}).status_code == 422


def test_stored_answer_key_includes_select():
    app = create_app()
    for path, body in ENDPOINTS:
        default = answer_key(app, path, body)
        assert default == answer_key(app, path, {**body, "select": "all"})
        keys = {answer_key(app, path, {**body, "select": s}) for s in ("all", "stable", "not-unstable")}
        assert len(keys) == 3 and default in keys


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.integers(1, 60), min_size=3, max_size=3))
def test_select_on_random_rigid_bodies(client, moments):
    A, B, C = sorted(moments)
    if C > A + B:
        C = A + B
    _check_selection(_answers(client, RIGID, {"inertia": {"A": A, "B": B, "C": C}}))


@pytest.mark.slow
@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.integers(20, 200),
    st.integers(2, 30),
    st.sampled_from([(1, -2), (1, 2), (-1, "3/2"), ("1/2", -1)]),
    st.permutations([30, 40, 50]),
)
def test_select_on_random_physical_two_body_points(client, m1, m2, hinges, moments):
    A, B, C = moments
    body = {
        "body1": {"mass": m1, "inertia": {"A": A, "B": B, "C": C}, "hinge": hinges[0]},
        "body2": {"mass": m2, "inertia": {"A": 2, "B": 12, "C": 13}, "hinge": hinges[1]},
    }
    _check_selection(_answers(client, TWO, body))


def _qmul(p, q):
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def _turn(q, v):
    """q v q* for a vector v (Hamilton product)."""
    conj = np.array([q[0], -q[1], -q[2], -q[3]])
    return _qmul(_qmul(q, np.array([0.0, *v])), conj)[1:]


def _pairs(path, e):
    """(matrix, quaternion) per body of one equilibrium of the answer."""
    if path == CHAIN:
        return list(zip(e["direction_cosines"], e["quaternion"]))
    return [(e["direction_cosines"][b], e["quaternion"][b]) for b in e["direction_cosines"]]


@pytest.mark.parametrize("path,body", ENDPOINTS, ids=["rigid", "two-body", "three-body", "chain"])
def test_quaternion_turns_body_axes_onto_the_matrix_columns(client, path, body):
    d = client.post(path, json=body).json()
    assert d["equilibria"]
    for e in d["equilibria"]:
        pairs = _pairs(path, e)
        assert len(pairs) == {RIGID: 1, TWO: 2, THREE: 3, CHAIN: 2}[path]
        for R, q in pairs:
            q = np.asarray(q)
            assert len(q) == 4 and abs(np.linalg.norm(q) - 1) < 1e-12
            assert q[0] > 0 or (q[0] == 0 and q[np.flatnonzero(q)[0]] > 0)
            R = np.asarray(R)
            for k in range(3):
                axis = np.eye(3)[k]
                assert np.allclose(_turn(q, axis), R[:, k], atol=1e-9)
            # and the orbital components of a body vector: v_orbital = R v_body = q v_body q*
            v = np.array([0.3, -1.2, 0.7])
            assert np.allclose(_turn(q, v), R @ v, atol=1e-9)


def test_three_body_quaternion_is_the_pitch_turn_about_y(client):
    d = client.post(THREE, json=THREE_BODY_EXAMPLE).json()
    for e in d["equilibria"]:
        for i, a in enumerate(e["alpha"]):
            q = np.asarray(e["quaternion"][f"body{i + 1}"])
            half = np.array([np.cos(a / 2), 0.0, np.sin(a / 2), 0.0])
            assert np.allclose(q, half, atol=1e-9) or np.allclose(q, -half, atol=1e-9)

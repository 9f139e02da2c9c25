"""Two-body requests: the estimate names the case; what would exceed the synchronous budget answers 413 and runs as a job.

The cases are stated in the paper's parameters (m_i = K/D1_i, n_i = K/D2_i, seed 001 section 2),
independently of the D-form the estimate is written in: m1 m2 = 1 and n1 n2 = 1 are the
family conditions of (3.1); D3_i = C_i - B_i = 0 is n_i = -m_i (D1 + D2 + D3 = 0). Since the exact
stratified engine, families are strata that are not finite and cost about as much as a generic point,
so they are answered at once; what grows is the coefficients' size (service.cost).
"""

from __future__ import annotations

import time
from fractions import Fraction as F

import pytest
from fastapi.testclient import TestClient
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from mechanics.core.geometry.parameters import (
    HingedBody,
    Inertia,
    dimensionless_coefficients,
    two_body_coefficients,
)
from mechanics.two_body.cost import two_body_cost
from service.app import create_app
from service.settings import Settings

BUDGET = Settings(db_path="unused").sync_budget_seconds  # the default synchronous budget

nonzero = st.fractions(min_value=-6, max_value=6, max_denominator=30).filter(lambda q: q != 0)
signs = st.sampled_from([1, -1])


def dimensionless(m1, m2, n1, n2, coupling_sign: int = 1) -> dict:
    return {
        "dimensionless": {
            "m1": str(m1),
            "m2": str(m2),
            "n1": str(n1),
            "n2": str(n2),
            "coupling_sign": coupling_sign,
        }
    }


def body(mass, A, B, C, hinge) -> HingedBody:
    return HingedBody(F(mass), Inertia(F(A), F(B), F(C)), F(hinge))


def physical_json(b: HingedBody) -> dict:
    i = b.inertia
    return {
        "mass": str(b.mass),
        "inertia": {"A": str(i.A), "B": str(i.B), "C": str(i.C)},
        "hinge": str(b.hinge),
    }


# --- the estimate ---------------------------------------------------------------------------


@settings(max_examples=200, deadline=None)
@given(m1=nonzero, n1=nonzero, n2=nonzero, sign=signs)
def test_m1_m2_equal_one_is_named_and_within_the_budget(m1, n1, n2, sign):
    m2 = 1 / m1
    assume(n1 != -m1 and n2 != -m2)
    cost = two_body_cost(dimensionless_coefficients(m1, m2, n1, n2, sign))
    assert "m1 m2 = 1" in cost.case and cost.seconds <= BUDGET


@settings(max_examples=200, deadline=None)
@given(m1=nonzero, m2=nonzero, n1=nonzero, sign=signs)
def test_n1_n2_equal_one_is_named_and_within_the_budget(m1, m2, n1, sign):
    n2 = 1 / n1
    assume(n1 != -m1 and n2 != -m2)
    cost = two_body_cost(dimensionless_coefficients(m1, m2, n1, n2, sign))
    assert "n1 n2 = 1" in cost.case and cost.seconds <= BUDGET


@settings(max_examples=200, deadline=None)
@given(m1=nonzero, m2=nonzero, n2=nonzero, sign=signs)
def test_an_axisymmetric_body_is_solved_on_the_slice_within_the_budget(m1, m2, n2, sign):
    cost = two_body_cost(dimensionless_coefficients(m1, m2, -m1, n2, sign))  # n1 = -m1: D3_1 = 0
    assert "body 1" in cost.case and "axisymmetric" in cost.case and cost.seconds <= BUDGET


@settings(max_examples=300, deadline=None)
@given(m1=nonzero, m2=nonzero, n1=nonzero, n2=nonzero, sign=signs)
def test_generic_parameters_are_within_the_budget(m1, m2, n1, n2, sign):
    assume(m1 * m2 != 1 and n1 * n2 != 1 and n1 != -m1 and n2 != -m2 and n1 * m2 != -1 and m1 * n2 != -1)
    cost = two_body_cost(dimensionless_coefficients(m1, m2, n1, n2, sign))
    assert cost.case == "generic parameters" and cost.seconds <= BUDGET


@settings(max_examples=100, deadline=None)
@given(m1=nonzero, m2=nonzero, n2=nonzero, sign=signs)
def test_mixed_families_n1_m2_equal_minus_1_are_named_like_m1_m2_equal_1(m1, m2, n2, sign):
    """The families found by the general solver at n1 m2 = -1 (tests/models/two_body/test_two_body.py) cost like m1 m2 = 1."""
    assume(
        m2 != 1 and m1 * m2 != 1 and -1 / m2 != -m1 and n2 != -m2
    )  # no axisymmetric body, not also m1 m2 = 1
    cost = two_body_cost(dimensionless_coefficients(m1, m2, -1 / m2, n2, sign))
    assert "n1 m2 = -1" in cost.case and cost.seconds <= BUDGET


def test_physical_cases():
    other = body(20, 3, 4, 6, "-1/2")
    assert two_body_cost(two_body_coefficients(body(100, 30, 40, 50, 1), other)).case == "generic parameters"
    assert (
        "axisymmetric" in two_body_cost(two_body_coefficients(body(100, 30, 40, 40, 1), other)).case
    )  # B = C
    # masses 2 and 2: M = 1; A - C = M a^2 = 1 makes D1 = 0 (two equal effective moments)
    stiff = two_body_cost(two_body_coefficients(body(2, 3, "5/2", 2, 1), body(2, 3, 4, 6, "-1/2")))
    assert "body 1 with D1 = 0" in stiff.case and stiff.seconds <= BUDGET
    uncoupled = two_body_cost(
        two_body_coefficients(body(100, 30, 40, 50, 0), other)
    )  # hinge at the centre: K = 0
    assert uncoupled.case.startswith("K = 0") and uncoupled.seconds <= BUDGET


# --- the route ------------------------------------------------------------------------------

# m1 m2 = 1 (tests/models/two_body/test_two_body.py solves it too)
FAMILY = dimensionless(F(1, 2), F(2), F(1, 3), F(5, 7))


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("two_body_budget") / "orbeq.sqlite3"
    with TestClient(
        create_app(Settings(db_path=db, dask_threads=1, poll_seconds=0.2)), raise_server_exceptions=False
    ) as c:
        yield c


BIG = "123456789012345678901234567890123456789012345678901234567"
LARGE = dimensionless(F(f"{BIG}7/{BIG}1"), F(f"{BIG}3/{BIG}9"), F(f"{BIG}1/{BIG}3"), F(f"{BIG}9/{BIG}7"))
"""58-digit rationals: the Groebner basis grows with the coefficients' size, and so does the estimate."""


def test_a_request_over_the_budget_is_413_naming_jobs_before_any_solving(client):
    start = time.perf_counter()
    answer = client.post("/v1/two-body/equilibria", json=LARGE)
    assert time.perf_counter() - start < 5
    assert answer.status_code == 413, answer.text
    body = answer.json()
    assert body["use"] == "/v1/jobs" and body["job"] == {"path": "/v1/two-body/equilibria"}
    assert "bit coefficients" in body["detail"] and "POST /v1/jobs" in body["detail"]
    assert body["estimated_seconds"] > body["budget_seconds"] == BUDGET


@pytest.mark.parametrize(
    "request_body, line",
    [
        (
            FAMILY,
            {"a21", "a23", "a32", "b21", "b23", "b32"},
        ),  # seed 001 (3.1): case 1 degenerates to a31 = -m1 b31
        (
            {
                "body1": physical_json(body(2, 3, "5/2", 2, 1)),
                "body2": physical_json(body(2, 3, 4, 6, "-1/2")),
            },
            None,
        ),
    ],
)
def test_family_and_stiff_requests_are_answered_synchronously(client, request_body, line):
    answer = client.post("/v1/two-body/equilibria", json=request_body)
    assert answer.status_code == 200, answer.text
    result = answer.json()
    assert result["equilibria"]
    if line is not None:
        assert not result["complete"]
        assert any(f["dimension"] == 1 and set(f["zero_coordinates"]) == line for f in result["families"])


def test_an_axisymmetric_pair_is_answered_synchronously(client):
    rods = {
        "body1": physical_json(body(100, 30, 40, 40, 1)),
        "body2": physical_json(body(20, 3, 5, 5, "-1/2")),
    }
    answer = client.post("/v1/two-body/equilibria", json=rods)
    assert answer.status_code == 200, answer.text
    assert answer.json()["families"] and not answer.json()["complete"]


@pytest.mark.timeout(180)
def test_a_family_request_runs_as_a_job(client):
    job = client.post("/v1/jobs", json={"path": "/v1/two-body/equilibria", "request": FAMILY})
    assert job.status_code == 202, job.text
    deadline = time.monotonic() + 150
    while (status := client.get(f"/v1/jobs/{job.json()['id']}").json())["state"] not in ("done", "failed"):
        assert time.monotonic() < deadline, status
        time.sleep(0.5)
    assert status["state"] == "done", status
    result = status["result"]
    assert not result["complete"]
    # seed 001 (3.1) at m1 m2 = 1: case 1 degenerates to the line a31 = -m1 b31
    line = {"a21", "a23", "a32", "b21", "b23", "b32"}
    assert any(f["dimension"] == 1 and set(f["zero_coordinates"]) == line for f in result["families"]), (
        result["families"]
    )

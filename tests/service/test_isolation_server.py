"""No computation in the server process (issue 29, item 1): one speed for the gate and the route, every solve in a
killable child whatever the speed factor says.

Before: with the application's measured factor above 1, the gate screened a two-body request as over the budget and
handed it to the route in the server process, expecting its 413; the route estimated with the module's factor (1),
found it within the budget and solved it in the server's threadpool: no child, no slot, no limit, /healthz stalled.
"""

from __future__ import annotations

import json
import os
import threading
import time
from pathlib import Path

import pytest
from chain_strategies import SPATIAL_THREE
from fastapi import APIRouter
from fastapi.testclient import TestClient

import service.gate as gate
import service.pipelines.rigid_body as rigid_body_pipeline
import service.pipelines.two_body as two_body_pipeline
from service.app import create_app
from service.cost import Speed
from service.isolation import STARTED
from service.settings import Settings

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

GENERIC = {"dimensionless": {"m1": "17/10", "m2": "1/2", "n1": "1/3", "n2": "5/7"}}
"""SPEC's generic point: 2 s of the cost model, about half a second of a solve here."""

HIGH, LOW = 50.0, 0.05
"""Speed factors forced on the application: every two-body request over the budget of 10 s, or none."""


def example_paths() -> list[tuple[str, bytes]]:
    """(path, body) of every model route's example (examples/<path with dashes>.json), jobs excepted."""
    paths = {
        "atlas": "/v1/atlas",
        "atlas-csv": "/v1/atlas/csv",
        "atlas-figure": "/v1/atlas/figure",
        "chain-equilibria": "/v1/chain/equilibria",
        "chain-figure": "/v1/chain/figure",
        "cylindrical-precession-chart": "/v1/cylindrical-precession/chart",
        "cylindrical-precession-stability": "/v1/cylindrical-precession/stability",
        "rigid-body-equilibria": "/v1/rigid-body/equilibria",
        "rigid-body-figure": "/v1/rigid-body/figure",
        "three-body-planar-equilibria": "/v1/three-body-planar/equilibria",
        "three-body-planar-figure": "/v1/three-body-planar/figure",
        "two-body-equilibria": "/v1/two-body/equilibria",
        "two-body-figure": "/v1/two-body/figure",
    }
    return [(path, (EXAMPLES / f"{name}.json").read_bytes()) for name, path in paths.items()]


def forced(factor: float) -> Speed:
    """A speed whose machine factor is `factor`, as a calibration measuring it would leave it."""
    speed = Speed()
    speed.record("two-body", 2.0, 2.0 * factor)
    return speed


@pytest.fixture()
def solves_here(monkeypatch) -> list[int]:
    """The processes that ran a two-body or rigid-body solve, as this (the server's) process sees them: a solve in a
    forked child appends to the child's copy of the list, never to this one."""
    seen: list[int] = []
    for module, name in ((two_body_pipeline, "solve_two_body"), (rigid_body_pipeline, "solve_rigid_body")):
        real = getattr(module, name)

        def spy(*args, _real=real, **kwargs):
            seen.append(os.getpid())
            return _real(*args, **kwargs)

        monkeypatch.setattr(module, name, spy)
    return seen


def app_at(tmp_path, factor: float, **changes):
    settings = Settings(
        db_path=tmp_path / "orbeq.sqlite3", run_jobs=False, calibrate=False, store_results=False
    ).with_(**changes)
    app = create_app(settings)
    app.state.speed = forced(factor)
    return app


def post(client: TestClient, path: str, body: bytes):
    return client.post(path, content=body, headers={"content-type": "application/json"})


def test_over_the_budget_at_the_apps_speed_is_refused_by_the_gate_with_no_solve_in_the_server(
    tmp_path, solves_here
):
    with TestClient(app_at(tmp_path, HIGH), raise_server_exceptions=False) as c:
        before = STARTED["request"]
        worst: list[float] = []
        answers = []
        asking = threading.Thread(
            target=lambda: answers.append(c.post("/v1/two-body/equilibria", json=GENERIC))
        )
        asking.start()
        while asking.is_alive() or not worst:
            start = time.perf_counter()
            assert c.get("/healthz").status_code == 200
            worst.append(time.perf_counter() - start)
            time.sleep(0.01)
        asking.join()
    (answer,) = answers
    assert answer.status_code == 413, answer.text[:300]  # before: 200, solved in the server's threadpool
    assert solves_here == [], f"solved in the server process {solves_here}"
    assert STARTED["request"] == before  # a refusal needs no child
    body = answer.json()
    assert body["use"] == "/v1/jobs" and body["job"] == {"path": "/v1/two-body/equilibria"}
    assert body["estimated_seconds"] == pytest.approx(
        2.0 * HIGH
    )  # the model's 2 s at the application's factor
    assert "POST /v1/jobs" in body["detail"] and body["budget_seconds"] == 10
    assert max(worst) < 1.0, worst


@pytest.mark.timeout(300)
@pytest.mark.parametrize("factor", [HIGH, LOW])
def test_every_route_computes_in_a_child_whatever_the_speed(tmp_path, solves_here, factor):
    """One child per computed answer on every model route, none for a refusal, no solve in the server."""
    with TestClient(app_at(tmp_path, factor), raise_server_exceptions=False) as c:
        for path, body in example_paths():
            before = STARTED["request"]
            answer = post(c, path, body)
            children = STARTED["request"] - before
            assert answer.status_code in (200, 413), (path, answer.status_code, answer.text[:300])
            if answer.status_code == 200:
                assert children == 1, (path, children)
            else:
                assert answer.json()["use"] == "/v1/jobs" and children <= 1, (path, children)
            if factor == LOW:
                assert answer.status_code == 200, (path, answer.text[:300])
            if factor == HIGH and path.startswith("/v1/two-body/"):
                assert answer.status_code == 413 and children == 0, (path, children)
            if answer.status_code == 413 and path in gate.PRECHECKED:
                assert children == 0, (path, children)
    assert solves_here == [], f"solved in the server process {solves_here}"


@pytest.mark.parametrize("factor", [HIGH, LOW])
def test_a_chain_over_the_budget_is_refused_by_the_gate_with_the_routes_estimate(tmp_path, factor):
    """The gate answers an over-budget chain's 413 itself (no slot, no child: bench/load.py's hostile mix counted
    a child per refusal), with the estimate the chain pipeline judges the budget by, so that a job's estimate and
    the refusal's agree."""
    from schemas.chain import ChainRequest
    from service.cost import chain_request_estimate

    app = app_at(tmp_path, factor)
    with TestClient(app, raise_server_exceptions=False) as c:
        before = STARTED["request"]
        answer = c.post("/v1/chain/equilibria", json=SPATIAL_THREE)
        assert STARTED["request"] == before
    assert answer.status_code == 413, answer.text[:300]
    body = answer.json()
    expected = chain_request_estimate(ChainRequest.model_validate(SPATIAL_THREE), app.state.speed)
    assert body["use"] == "/v1/jobs" and body["estimated_seconds"] == pytest.approx(expected.seconds)
    assert expected.what in body["detail"]


def test_a_route_that_would_solve_in_the_server_is_refused(tmp_path, solves_here, monkeypatch):
    """A screen that wrongly lets a valid body through to the route in the server process: the solve is refused
    (500, a bug of the gate) instead of running without a child."""
    monkeypatch.setattr(gate, "refused", lambda route, body: True)
    with TestClient(app_at(tmp_path, LOW), raise_server_exceptions=False) as c:
        answer = c.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": 50}})
    assert answer.status_code == 500, answer.text[:300]  # before: 200, solved in the server
    assert solves_here == []


def test_the_route_estimates_with_the_speed_the_gate_screens_with(tmp_path):
    """Inside a request the estimates use the application's speed, not the module's neutral one."""
    from service.cost import current_speed

    app = app_at(tmp_path, HIGH)
    seen: list[Speed] = []
    router = APIRouter()

    @router.get("/speed-seen")
    def speed_seen() -> dict:
        seen.append(current_speed())
        return {}

    app.include_router(router)
    with TestClient(app) as c:
        assert c.get("/speed-seen").status_code == 200
    assert seen == [app.state.speed]
    assert current_speed().factor("two-body") == 1.0  # outside a request: the neutral speed


def test_no_computing_refuses_a_solve_and_only_inside():
    from service.cost import current_speed, serving
    from service.progress import ComputingInServer, current_progress, no_computing

    with no_computing("in a test"):
        with pytest.raises(ComputingInServer, match="in a test"):
            current_progress()
    current_progress()(0.5)
    with serving(forced(3.0)):
        assert current_speed().factor("two-body") == pytest.approx(3.0)


def test_a_screened_refusal_is_only_validation(tmp_path, solves_here):
    """A body the model refuses is answered 422 by the route's validation in the server, with no child, no solve."""
    with TestClient(app_at(tmp_path, HIGH), raise_server_exceptions=False) as c:
        before = STARTED["request"]
        bad = json.dumps({"dimensionless": {"m1": "x"}}).encode()
        answer = post(c, "/v1/two-body/equilibria", bad)
    assert answer.status_code == 422 and STARTED["request"] == before and solves_here == []

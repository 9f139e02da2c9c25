"""Chain jobs get an estimate at submit, or are refused at submit with the reason (issue 29, item 4 of "What to
build").

Before: a chain had no estimate at submit (`request_estimate` knew two-body and atlas paths only): a chain of six
spatial bodies was queued and reached 1.6 GB after 6 minutes, and the size of a chain's numbers counted for nothing.
"""

from __future__ import annotations

import nap_app
import pytest
from fastapi.testclient import TestClient

from service.cost import Speed, request_estimate
from service.settings import Settings

MASS_OF_60_DIGITS = "1" + "3" * 59 + "/" + "7" * 60


def chain(n: int, spatial: bool, mass: object = 1) -> dict:
    """A chain of `n` bodies end to end, off the axes when `spatial`."""
    bodies = []
    for i in range(n):
        body: dict = {"mass": mass, "inertia": {"A": 1, "B": 2, "C": "5/2"}}
        if i > 0:
            body["prev"] = [-1, "1/3", "1/5"] if spatial else [-1, 0, 0]
        if i < n - 1:
            body["next"] = [1, "1/7", "2/9"] if spatial else [1, 0, 0]
        bodies.append(body)
    return {"bodies": bodies, "planar": not spatial}


@pytest.fixture()
def client(tmp_path):
    settings = Settings(
        db_path=tmp_path / "orbeq.sqlite3", app_ref=nap_app.APP_REF, run_jobs=False, calibrate=False
    )
    with TestClient(nap_app.build_app(settings), raise_server_exceptions=False) as c:
        yield c


def test_a_chain_no_engine_reaches_is_refused_at_submit_saying_why(client):
    answer = client.post("/v1/jobs", json={"path": "/v1/chain/equilibria", "request": chain(6, spatial=True)})
    assert answer.status_code == 413, answer.text
    assert "out of reach of every engine" in answer.json()["detail"] and "6 bodies" in answer.json()["detail"]
    assert sum(client.app.state.store.counts().values()) == 0  # nothing was queued


def test_a_chain_job_gets_its_estimate_at_submit(client):
    for path in ("/v1/chain/equilibria", "/v1/chain/figure"):
        answer = client.post("/v1/jobs", json={"path": path, "request": chain(2, spatial=False)})
        assert answer.status_code == 202, answer.text
        assert answer.json()["estimate_seconds"] == pytest.approx(0.5)  # seed 000's planar pair, factor 1


def test_a_chain_job_over_the_job_time_limit_is_refused_at_submit(tmp_path):
    settings = Settings(
        db_path=tmp_path / "orbeq.sqlite3",
        app_ref=nap_app.APP_REF,
        run_jobs=False,
        calibrate=False,
        job_seconds=60,
    )
    with TestClient(nap_app.build_app(settings), raise_server_exceptions=False) as c:
        answer = c.post("/v1/jobs", json={"path": "/v1/chain/equilibria", "request": chain(3, spatial=True)})
    assert answer.status_code == 413 and "job time limit of 60 s" in answer.json()["detail"]


@pytest.mark.parametrize("n, spatial", [(2, False), (4, False), (2, True)])
def test_a_chains_estimate_grows_with_the_size_of_its_numbers(n, spatial):
    small = request_estimate("/v1/chain/equilibria", chain(n, spatial), Speed())
    large = request_estimate("/v1/chain/equilibria", chain(n, spatial, MASS_OF_60_DIGITS), Speed())
    assert small is not None and large is not None and large.seconds > 3 * small.seconds

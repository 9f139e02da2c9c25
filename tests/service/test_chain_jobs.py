"""A chain over the synchronous budget: 413 naming /v1/jobs, then the same request as a job gives the answer."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from servers import ended_job

from service.app import create_app
from service.settings import Settings

PATH = "/v1/chain/equilibria"

SEED_000_GEOMETRY = {
    "bodies": [
        {"mass": 1, "inertia": {"A": "1/10", "B": "1/3", "C": "2/5"}, "next": [1, 0, 0]},
        {"mass": 3, "inertia": {"A": "1/4", "B": 1, "C": "6/5"}, "prev": [-1, 0, 0], "next": ["3/2", 0, 0]},
        {"mass": 2, "inertia": {"A": "1/5", "B": "1/2", "C": "3/5"}, "prev": [-1, 0, 0]},
    ],
    "planar": True,
}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("chain-jobs") / "orbeq.sqlite3"
    settings = Settings(db_path=db, sync_budget_seconds=1.0, poll_seconds=0.2, store_results=False)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def test_over_the_budget_it_runs_as_a_job(client):
    refused = client.post(PATH, json=SEED_000_GEOMETRY)
    assert refused.status_code == 413 and refused.json()["use"] == "/v1/jobs"
    job = client.post("/v1/jobs", json={"path": PATH, "request": SEED_000_GEOMETRY})
    assert job.status_code == 202, job.text
    state = ended_job(client, job.json()["id"], 180)
    assert state["state"] == "done", state
    result = state["result"]
    assert (
        result["count"] == 44
        and result["complete"]
        and len(result["equilibria"][0]["direction_cosines"]) == 3
    )

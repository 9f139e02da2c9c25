"""Jobs: submit, progress, result from the store, validation, budget, store semantics.

`build_app` (the application plus a small test-only router, in tests/nap_app.py) is also what the restart and Dask
tests run in their subprocesses, through ORBEQ_APP=nap_app:build_app and PYTHONPATH=tests:<repo>.
"""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from nap_app import APP_REF, build_app, wait_for

from service.jobs import request_key
from service.settings import Settings
from service.store import Store


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("jobs") / "orbeq.sqlite3"
    settings = Settings(db_path=db, app_ref=APP_REF, sync_budget_seconds=1.0, poll_seconds=0.2)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        yield c


def test_job_runs_reports_progress_and_serves_the_result(client):
    answer = client.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 1.5, "steps": 15}})
    assert answer.status_code == 202
    job = answer.json()
    assert job["state"] in ("queued", "running") and job["id"]
    final, seen = wait_for(client, job["id"])
    assert final["state"] == "done", final
    assert final["progress"] == 100
    assert final["result"] == {"slept": 1.5, "steps": 15}
    assert any(0 < p < 100 for p in seen), seen
    assert seen == sorted(seen)


def test_result_is_the_body_the_path_answers(client):
    request = {"seconds": 0.2, "steps": 2}
    direct = client.post("/v1/test/nap", json=request)
    job = client.post("/v1/jobs", json={"path": "/v1/test/nap", "request": request}).json()
    final, _ = wait_for(client, job["id"])
    assert final["result"] == direct.json()


def test_repeated_request_is_answered_from_the_store(client):
    submission = {"path": "/v1/test/nap", "request": {"seconds": 0.3, "steps": 3}}
    first = client.post("/v1/jobs", json=submission).json()
    wait_for(client, first["id"])
    again = client.post("/v1/jobs", json={"request": {"steps": 3, "seconds": 0.3}, "path": "/v1/test/nap"})
    assert again.status_code == 202
    assert again.json()["id"] == first["id"]
    assert again.json()["state"] == "done" and again.json()["attempts"] == 1


def test_a_failing_path_fails_the_job_with_the_reason(client):
    job = client.post(
        "/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 0, "steps": 1, "fail": True}}
    )
    final, _ = wait_for(client, job.json()["id"])
    assert final["state"] == "failed"
    assert final["status_code"] == 500 and "RuntimeError" in final["error"]["detail"]
    assert final["result"] is None


@pytest.mark.parametrize(
    "submission, loc",
    [
        ({"path": "/v1/no-such-model", "request": {}}, ["body", "path"]),
        ({"path": "/v1/jobs", "request": {"path": "/v1/test/nap", "request": {}}}, ["body", "path"]),
        ({"path": "/v1/test/nap", "request": {"seconds": "long"}}, ["body", "request", "seconds"]),
        ({"path": "/v1/test/nap", "request": {"seconds": 1, "colour": "red"}}, ["body", "request", "colour"]),
        ({"path": "/v1/test/nap", "request": {"seconds": 1}, "priority": 9}, ["body", "priority"]),
        ({"request": {}}, ["body", "path"]),
        ({"path": "relative", "request": {}}, ["body", "path"]),
    ],
)
def test_bad_submissions_get_field_level_422(client, submission, loc):
    answer = client.post("/v1/jobs", json=submission)
    assert answer.status_code == 422, answer.text
    body = answer.json()
    assert loc in [item["loc"] for item in body["detail"]], body
    assert body["message"].startswith("invalid request:")


def test_malformed_json_is_422_not_500(client):
    answer = client.post("/v1/jobs", content=b"{not json", headers={"content-type": "application/json"})
    assert answer.status_code == 422


def test_unknown_job_is_404(client):
    assert client.get("/v1/jobs/0123456789abcdef").status_code == 404
    assert client.get("/v1/jobs/" + "x" * 500).status_code == 404


def test_over_budget_request_is_told_to_use_a_job_and_runs_as_one(client):
    request = {"seconds": 1.2, "steps": 4}
    answer = client.post("/v1/test/nap", json=request)
    assert answer.status_code == 413
    body = answer.json()
    assert body["use"] == "/v1/jobs" and "/v1/jobs" in body["detail"]
    assert body["job"]["path"] == "/v1/test/nap" and body["budget_seconds"] == 1.0
    job = client.post("/v1/jobs", json={"path": "/v1/test/nap", "request": request}).json()
    final, _ = wait_for(client, job["id"])
    assert final["state"] == "done" and final["result"]["slept"] == 1.2


def test_healthz_reports_store_and_runner(client):
    body = client.get("/healthz").json()
    assert body["status"] == "ok" and body["db"] == "ok"
    assert body["jobs"]["runner"] in ("idle", "connected")


# --- the store, without a server ----------------------------------------------------------


def test_key_ignores_key_order_and_sees_version():
    assert request_key("/v1/a", {"x": 1, "y": 2}, "1") == request_key("/v1/a", {"y": 2, "x": 1}, "1")
    assert request_key("/v1/a", {"x": 1}, "1") != request_key("/v1/a", {"x": 1}, "2")
    assert request_key("/v1/a", {"x": 1}, "1") != request_key("/v1/b", {"x": 1}, "1")


def test_claims_lapse_and_gone_owners_are_taken_over(tmp_path):
    now = [1000.0]
    store = Store(tmp_path / "s.sqlite3", clock=lambda: now[0])
    job, fresh = store.submit("k1", "/v1/a", {"x": 1})
    assert fresh
    assert [j.id for j in store.claim("host:1:a", lease_seconds=10)] == [job.id]
    assert store.claim("otherhost:2:b", lease_seconds=10) == []  # held by a live lease
    now[0] += 11
    assert [j.id for j in store.claim("otherhost:2:b", lease_seconds=10)] == [job.id]  # lease lapsed
    import socket
    import subprocess
    import sys

    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    )
    gone_owner = f"{socket.gethostname()}:{int(dead.stdout)}:x"
    job2, _ = store.submit("k2", "/v1/a", {"x": 2})
    store.claim(gone_owner, lease_seconds=1000)
    assert job2.id in [j.id for j in store.claim("otherhost:2:b", lease_seconds=10)]


def test_interrupted_runs_are_retried_then_failed(tmp_path):
    store = Store(tmp_path / "s.sqlite3")
    job, _ = store.submit("k", "/v1/a", {})
    for attempt in (1, 2):
        assert store.begin(job.id, max_attempts=2).attempts == attempt
        assert store.interrupted(job.id, "worker lost", max_attempts=2).state == (
            "queued" if attempt < 2 else "failed"
        )
    final = store.get(job.id)
    assert final.state == "failed" and "worker lost" in final.error["detail"]
    again, fresh = store.submit("k", "/v1/a", {})  # a failed job is run anew when asked again
    assert fresh and again.state == "queued" and again.attempts == 0


def test_progress_never_goes_back_and_finish_is_final(tmp_path):
    store = Store(tmp_path / "s.sqlite3")
    job, _ = store.submit("k", "/v1/a", {})
    store.begin(job.id, max_attempts=3)
    store.report(job.id, 40)
    store.report(job.id, 20)
    assert store.get(job.id).progress == 40
    assert store.finish(job.id, 200, {"ok": True}).state == "done"
    assert store.finish(job.id, 500, {"detail": "late duplicate"}).result == {"ok": True}
    assert store.begin(job.id, max_attempts=3) is None
    assert store.counts() == {"queued": 0, "running": 0, "done": 1, "failed": 0, "cancelled": 0}

"""A job's status says whether its answer came from the store (`from_store`, issue 30): at submit, when the request
was answered before, and when the answer was stored after the job was queued; never for a job that computed it."""

from __future__ import annotations

from fastapi.testclient import TestClient
from nap_app import APP_REF, build_app

from service.jobs import execute_job
from service.settings import Settings
from service.store import Store

NAP = "/v1/test/nap"


def settings_for(db) -> Settings:
    return Settings(db_path=db, app_ref=APP_REF, sync_budget_seconds=1.0, poll_seconds=0.2, run_jobs=False)


def test_the_store_records_where_a_job_answer_came_from(tmp_path):
    store = Store(tmp_path / "orbeq.sqlite3")
    store.save_answer("answer-1", NAP, "application/json", b'{"slept": 0}')
    at_once, fresh = store.submit("job-1", NAP, {"seconds": 0}, answer_key="answer-1")
    assert (at_once.state, at_once.from_store, fresh) == ("done", True, False)
    computed, fresh = store.submit("job-2", NAP, {"seconds": 1}, answer_key="no-such-answer")
    assert (computed.state, computed.from_store, fresh) == ("queued", False, True)
    assert store.finish(computed.id, 200, {"slept": 1}).from_store is False
    late, _ = store.submit("job-3", NAP, {"seconds": 2})
    assert store.finish(late.id, 200, {"slept": 2}, from_store=True).from_store is True
    failed, _ = store.submit("job-4", NAP, {"seconds": 3})
    assert store.finish(failed.id, 500, {"detail": "no"}, from_store=True).from_store is False
    assert store.get(at_once.id).from_store is True  # read back from the file


def test_a_job_submitted_after_the_answer_is_done_from_the_store(tmp_path):
    request = {"seconds": 0, "steps": 1}
    with TestClient(build_app(settings_for(tmp_path / "orbeq.sqlite3"))) as client:
        direct = client.post(NAP, json=request)
        assert direct.status_code == 200 and direct.headers["x-orbeq-stored"] == "false"
        job = client.post("/v1/jobs", json={"path": NAP, "request": request})
        assert job.status_code == 202
        assert job.json()["state"] == "done" and job.json()["from_store"] is True
        assert client.get(f"/v1/jobs/{job.json()['id']}").json()["from_store"] is True


def test_a_queued_job_finished_from_the_store_says_so_and_a_computed_one_does_not(tmp_path):
    db = tmp_path / "orbeq.sqlite3"
    stored_later, computed = {"seconds": 0, "steps": 2}, {"seconds": 0, "steps": 3}
    with TestClient(build_app(settings_for(db))) as client:
        late = client.post("/v1/jobs", json={"path": NAP, "request": stored_later}).json()
        own = client.post("/v1/jobs", json={"path": NAP, "request": computed}).json()
        assert (late["state"], late["from_store"], own["from_store"]) == ("queued", False, False)
        assert client.post(NAP, json=stored_later).status_code == 200  # stored while the job waits
    assert execute_job(late["id"], str(db), APP_REF, max_attempts=3) == "done"
    assert execute_job(own["id"], str(db), APP_REF, max_attempts=3) == "done"
    with TestClient(build_app(settings_for(db))) as client:
        assert client.get(f"/v1/jobs/{late['id']}").json()["from_store"] is True
        after = client.get(f"/v1/jobs/{own['id']}").json()
        assert after["state"] == "done" and after["from_store"] is False
        assert after["result"] == {"slept": 0, "steps": 3}

"""Cancelling jobs and their time limit: POST /v1/jobs/{id}/cancel, ORBEQ_JOB_SECONDS, the cooperative stop.

The facts checked are the store's and the runner's, not the answers' words: a stopped run frees
its Dask task (the runner sees it end), writes no more progress, and never records a result.
"""

from __future__ import annotations

import time

import nap_app
import pytest
from fastapi import APIRouter
from fastapi.testclient import TestClient
from pydantic import BaseModel, ConfigDict, Field

from service.jobs import ProgressWriter, execute_job
from service.progress import Cancelled, TimeLimitExceeded, check_cancelled, current_progress, reporting_to
from service.settings import Settings
from service.store import Store

APP_REF = f"{__name__}:build_app"


class Spin(BaseModel):
    model_config = ConfigDict(extra="forbid")
    seconds: float = Field(ge=0, le=120)


spin_router = APIRouter(tags=["test only"])


@spin_router.post("/v1/test/spin")
def spin(body: Spin) -> dict:
    """Works `seconds` in short steps that report no progress, only calling check_cancelled() between them."""
    deadline = time.monotonic() + body.seconds
    steps = 0
    while time.monotonic() < deadline:
        time.sleep(0.05)
        check_cancelled()
        steps += 1
    return {"steps": steps}


def build_app(settings: Settings | None = None):
    app = nap_app.build_app(settings)
    app.include_router(spin_router)
    return app


def settings_for(db, **changes) -> Settings:
    return Settings(db_path=db, app_ref=APP_REF, sync_budget_seconds=1.0, poll_seconds=0.2).with_(**changes)


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("cancel") / "orbeq.sqlite3"
    with TestClient(build_app(settings_for(db)), raise_server_exceptions=False) as c:
        yield c


def poll(client, job_id: str, until, timeout: float = 30.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        body = client.get(f"/v1/jobs/{job_id}").json()
        if until(body):
            return body
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} never reached the expected state: {body}")


def dispatched(client) -> int:
    return client.get("/healthz").json()["jobs"]["dispatched"]


def wait_until_idle(client, timeout: float = 10.0) -> float:
    """Seconds until the runner has no task under way (every Dask task has returned)."""
    start = time.monotonic()
    while dispatched(client) != 0:
        if time.monotonic() - start > timeout:
            raise AssertionError(f"a task is still running after {timeout} s")
        time.sleep(0.05)
    return time.monotonic() - start


def submit(client, path: str, request: dict) -> dict:
    answer = client.post("/v1/jobs", json={"path": path, "request": request})
    assert answer.status_code == 202, answer.text
    return answer.json()


# --- through the API ------------------------------------------------------------------------


def test_a_running_job_stops_at_its_next_report_and_stays_cancelled(client):
    job = submit(client, "/v1/test/nap", {"seconds": 30, "steps": 300})
    poll(client, job["id"], lambda j: j["state"] == "running" and j["progress"] > 0)
    answer = client.post(f"/v1/jobs/{job['id']}/cancel")
    assert answer.status_code == 200, answer.text
    cancelled = answer.json()
    assert cancelled["state"] == "cancelled" and cancelled["result"] is None
    assert "cancel" in cancelled["error"]["detail"]
    assert wait_until_idle(client) < 3.0  # a 30 s nap, stopped within a check interval or two
    final = client.get(f"/v1/jobs/{job['id']}").json()
    assert final["state"] == "cancelled" and final["attempts"] == 1
    assert final["progress"] == cancelled["progress"] < 100  # no report was written after the cancel


def test_work_that_only_calls_check_cancelled_stops_too(client):
    job = submit(client, "/v1/test/spin", {"seconds": 30})
    poll(client, job["id"], lambda j: j["state"] == "running")
    time.sleep(0.3)
    assert client.post(f"/v1/jobs/{job['id']}/cancel").json()["state"] == "cancelled"
    assert wait_until_idle(client) < 3.0
    assert client.get(f"/v1/jobs/{job['id']}").json()["state"] == "cancelled"


def test_cancelling_a_finished_job_is_409_and_changes_nothing(client):
    job = submit(client, "/v1/test/nap", {"seconds": 0, "steps": 1})
    done = poll(client, job["id"], lambda j: j["state"] == "done")
    answer = client.post(f"/v1/jobs/{job['id']}/cancel")
    assert answer.status_code == 409
    assert (
        "already finished (done)" in answer.json()["detail"]
        and f"GET /v1/jobs/{job['id']}" in answer.json()["detail"]
    )
    assert client.get(f"/v1/jobs/{job['id']}").json() == done


def test_a_cancelled_job_is_finished_too(client):
    job = submit(client, "/v1/test/nap", {"seconds": 20, "steps": 200, "fail": True})
    assert client.post(f"/v1/jobs/{job['id']}/cancel").status_code == 200
    again = client.post(f"/v1/jobs/{job['id']}/cancel")
    assert again.status_code == 409 and "(cancelled)" in again.json()["detail"]
    wait_until_idle(client)


def test_unknown_job_cannot_be_cancelled(client):
    assert client.post("/v1/jobs/0123456789abcdef/cancel").status_code == 404
    assert client.post("/v1/jobs/" + "x" * 500 + "/cancel").status_code == 404


def test_the_same_request_after_a_cancel_runs_anew_and_only_once(client):
    request = {"seconds": 1.5, "steps": 15}
    job = submit(client, "/v1/test/nap", request)
    poll(client, job["id"], lambda j: j["state"] == "running" and j["progress"] > 0)
    assert client.post(f"/v1/jobs/{job['id']}/cancel").status_code == 200
    again = submit(client, "/v1/test/nap", request)  # at once: the cancelled run may not have stopped yet
    assert again["id"] == job["id"] and again["state"] in ("queued", "running") and again["attempts"] == 0
    final, seen = nap_app.wait_for(client, job["id"])
    assert final["state"] == "done" and final["result"] == {"slept": 1.5, "steps": 15}
    assert final["attempts"] == 1  # the new run; the old one was superseded and recorded nothing
    assert seen == sorted(seen)  # the old run's reports did not mix with the new one's


def test_a_queued_job_that_is_cancelled_never_runs(tmp_path):
    db = tmp_path / "queued.sqlite3"
    with TestClient(build_app(settings_for(db, run_jobs=False))) as idle:
        job = submit(idle, "/v1/test/nap", {"seconds": 5, "steps": 5})
        assert job["state"] == "queued"
        assert idle.post(f"/v1/jobs/{job['id']}/cancel").json()["state"] == "cancelled"
    assert (
        execute_job(job["id"], str(db), APP_REF, max_attempts=3) == "cancelled"
    )  # a task that was already on Dask
    with TestClient(build_app(settings_for(db))) as server:  # a server that runs jobs, on the same file
        time.sleep(1.0)
        final = server.get(f"/v1/jobs/{job['id']}").json()
    assert final["state"] == "cancelled" and final["attempts"] == 0 and final["progress"] == 0


def test_a_job_over_its_time_limit_fails_saying_how_to_raise_it(tmp_path):
    with TestClient(build_app(settings_for(tmp_path / "limit.sqlite3", job_seconds=0.75))) as c:
        job = submit(c, "/v1/test/nap", {"seconds": 30, "steps": 300})
        final, _ = nap_app.wait_for(c, job["id"], timeout=15)
        assert wait_until_idle(c) < 3.0
    assert final["state"] == "failed" and final["result"] is None and final["status_code"] is None
    detail = final["error"]["detail"]
    assert "0.75 s" in detail and "ORBEQ_JOB_SECONDS" in detail


def test_the_time_limit_is_a_setting_with_a_default_of_an_hour(tmp_path):
    assert Settings.from_env({}).job_seconds == 3600
    assert Settings.from_env({"ORBEQ_JOB_SECONDS": "90"}).job_seconds == 90
    with pytest.raises(ValueError, match="ORBEQ_JOB_SECONDS"):
        Settings.from_env({"ORBEQ_JOB_SECONDS": "0"})


# --- the store and the progress writer, without a server ------------------------------------


class Clock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


class CountingStore(Store):
    reads = 0

    def run_state(self, job_id):
        self.reads += 1
        return super().run_state(job_id)


def running(store: Store):
    job, _ = store.submit("k", "/v1/a", {})
    return store.begin(job.id, max_attempts=3)


def test_store_cancel_only_touches_unfinished_jobs(tmp_path):
    store = Store(tmp_path / "s.sqlite3")
    job = running(store)
    cancelled, changed = store.cancel(job.id)
    assert changed and cancelled.state == "cancelled" and cancelled.finished is not None
    assert store.cancel(job.id) == (store.get(job.id), False)
    assert store.finish(job.id, 200, {"late": True}).state == "cancelled"  # a late answer is dropped
    assert store.begin(job.id, max_attempts=3) is None
    assert store.counts()["cancelled"] == 1
    again, fresh = store.submit("k", "/v1/a", {})
    assert (
        fresh
        and again.id == job.id
        and again.state == "queued"
        and again.attempts == 0
        and again.error is None
    )


def test_the_writer_reads_the_store_at_most_every_check_interval(tmp_path):
    clock = Clock()
    store = CountingStore(tmp_path / "s.sqlite3")
    job = running(store)
    writer = ProgressWriter(store, job.id, run=job.run, check_interval=0.5, clock=clock)
    for step in range(10):  # 10 reports within 0.45 s
        writer(step / 100)
        clock.now += 0.05
    assert store.reads == 1
    store.cancel(job.id)
    writer(0.2)  # the cancel is not seen before the interval is over
    clock.now += 0.5
    with pytest.raises(Cancelled):
        writer(0.3)
    assert store.reads == 2


def test_a_stopped_writer_keeps_raising(tmp_path):
    store = Store(tmp_path / "s.sqlite3")
    job = running(store)
    writer = ProgressWriter(store, job.id, run=job.run, check_interval=0)
    store.cancel(job.id)
    for _ in range(3):  # work that swallowed the first one still stops at the next report
        with pytest.raises(Cancelled):
            writer(0.5)


def test_the_time_limit_raises_without_reading_the_store(tmp_path):
    clock = Clock()
    store = CountingStore(tmp_path / "s.sqlite3")
    job = running(store)
    writer = ProgressWriter(store, job.id, run=job.run, seconds=10, check_interval=1e9, clock=clock)
    writer(0.1)
    clock.now += 10.5
    with pytest.raises(TimeLimitExceeded, match="10 s.*ORBEQ_JOB_SECONDS"):
        writer(0.2)
    assert issubclass(TimeLimitExceeded, Cancelled) and store.reads == 1


def test_a_superseded_run_stops_and_records_nothing(tmp_path):
    store = Store(tmp_path / "s.sqlite3")
    old = running(store)
    writer = ProgressWriter(store, old.id, run=old.run, check_interval=0)
    store.cancel(old.id)
    store.submit("k", "/v1/a", {})
    new = store.begin(old.id, max_attempts=3)
    assert new.run != old.run
    with pytest.raises(Cancelled, match="superseded"):
        writer(0.5)
    store.report(old.id, 80, run=old.run)
    assert store.finish(old.id, 200, {"from": "old"}, run=old.run).state == "running"
    assert store.get(old.id).progress == 0
    assert store.finish(old.id, 200, {"from": "new"}, run=new.run).result == {"from": "new"}


def test_check_cancelled_is_a_no_op_outside_a_job(tmp_path):
    check_cancelled()
    current_progress()(0.5)
    with reporting_to(lambda f: None):  # a callback without a check
        check_cancelled()
    store = Store(tmp_path / "s.sqlite3")
    job = running(store)
    writer = ProgressWriter(store, job.id, run=job.run, check_interval=0)
    with reporting_to(writer):
        check_cancelled()
        store.cancel(job.id)
        with pytest.raises(Cancelled):
            check_cancelled()
        with pytest.raises(Cancelled):
            current_progress()(0.9)

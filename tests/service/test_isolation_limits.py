"""Limits that hold on every path (issue 29, items 4 and 6): a synchronous request handed off to a job obeys
ORBEQ_MAX_RUNNING and ORBEQ_MAX_QUEUED exactly as POST /v1/jobs does, and the queue limit is counted and inserted in
one transaction.

Before: a handed-off solve became a running job whatever the limits said (three running with MAX_RUNNING = 2; a
second running one while /v1/jobs answered 429 with MAX_QUEUED = 1), and 40 concurrent submissions overshot the
queue limit (114 queued of 100).
"""

from __future__ import annotations

import threading
import time

import nap_app
import pytest
from fastapi.testclient import TestClient
from nap_app import wait_for

from service.settings import Settings
from service.store import Store

NAP = "/v1/test/nap"


def settings_for(db, **changes) -> Settings:
    return Settings(
        db_path=db,
        app_ref=nap_app.APP_REF,
        sync_budget_seconds=60.0,
        poll_seconds=0.2,
        calibrate=False,
        store_results=False,
    ).with_(**changes)


class RunningWatch:
    """Samples, every 20 ms while it runs, how many jobs the store and the runner count as running."""

    def __init__(self, store: Store, runner):
        self.store, self.runner = store, runner
        self.most = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, daemon=True)

    def _watch(self) -> None:
        while not self._stop.is_set():
            running = max(self.store.counts()["running"], self.runner.status().running)
            self.most = max(self.most, running)
            time.sleep(0.02)

    def __enter__(self) -> RunningWatch:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()


def running_states(c: TestClient, ids: list[str], timeout: float = 60.0) -> None:
    """Wait until every job of `ids` is running."""
    deadline = time.monotonic() + timeout
    while [c.get(f"/v1/jobs/{i}").json()["state"] for i in ids] != ["running"] * len(ids):
        assert time.monotonic() < deadline, "the jobs never ran"
        time.sleep(0.05)


@pytest.mark.timeout(240)
def test_a_handed_off_request_obeys_max_running_and_max_queued(tmp_path):
    settings = settings_for(tmp_path / "orbeq.sqlite3", max_running=2, max_queued=1, sync_seconds=0.3)
    app = nap_app.build_app(settings)
    with TestClient(app, raise_server_exceptions=False) as c:
        jobs = []
        for i in range(2):  # one at a time: the queue holds one
            body = {"path": NAP, "request": {"seconds": 6 + i / 10, "steps": 60}}
            jobs.append(c.post("/v1/jobs", json=body).json()["id"])
            running_states(c, jobs)
        with RunningWatch(app.state.store, app.state.runner) as watch:
            handed = c.post(
                NAP, json={"seconds": 3, "steps": 30}
            )  # runs past 0.3 s: a job, but no place is free
            assert handed.status_code == 202, handed.text
            assert handed.json()["state"] == "queued", handed.json()  # before: a third running job
            assert handed.headers["location"] == f"/v1/jobs/{handed.json()['id']}"
            full = c.post(
                NAP, json={"seconds": 3.1, "steps": 30}
            )  # the queue holds one: refused as /v1/jobs is
            assert full.status_code == 429 and int(full.headers["retry-after"]) > 0, full.text
            assert "ORBEQ_MAX_QUEUED" in full.json()["detail"]
            submitted = c.post("/v1/jobs", json={"path": NAP, "request": {"seconds": 3.2}})
            assert submitted.status_code == 429
            finals = [wait_for(c, job_id, timeout=120)[0] for job_id in [*jobs, handed.json()["id"]]]
        assert [f["state"] for f in finals] == ["done"] * 3, finals
        assert finals[-1]["result"] == {"slept": 3.0, "steps": 30}
        assert watch.most <= 2, f"{watch.most} jobs ran at once with ORBEQ_MAX_RUNNING = 2"
        assert app.state.store.counts()["queued"] == 0


@pytest.mark.timeout(240)
def test_a_handed_off_request_runs_at_once_when_a_place_is_free(tmp_path):
    settings = settings_for(tmp_path / "orbeq.sqlite3", max_running=2, max_queued=1, sync_seconds=0.3)
    app = nap_app.build_app(settings)
    with TestClient(app, raise_server_exceptions=False) as c:
        job = c.post("/v1/jobs", json={"path": NAP, "request": {"seconds": 4, "steps": 40}}).json()["id"]
        running_states(c, [job])
        with RunningWatch(app.state.store, app.state.runner) as watch:
            handed = c.post(NAP, json={"seconds": 2, "steps": 20})
            assert handed.status_code == 202 and handed.json()["state"] == "running", handed.text
            other = c.post(NAP, json={"seconds": 2.1, "steps": 20})  # both places taken: it waits, queued
            assert other.status_code == 202 and other.json()["state"] == "queued", other.text
            finals = [wait_for(c, i, timeout=120)[0] for i in (job, handed.json()["id"], other.json()["id"])]
        assert [f["state"] for f in finals] == ["done"] * 3, finals
        assert watch.most <= 2, watch.most


def test_the_queue_limit_holds_under_concurrent_submissions(tmp_path):
    settings = settings_for(tmp_path / "orbeq.sqlite3", run_jobs=False, max_queued=5)
    app = nap_app.build_app(settings)
    statuses: list[int] = []
    with TestClient(app, raise_server_exceptions=False) as c:
        start = threading.Barrier(30)

        def submit(i: int) -> None:
            start.wait()
            body = {"path": NAP, "request": {"seconds": 1 + i / 100}}
            statuses.append(c.post("/v1/jobs", json=body).status_code)

        threads = [threading.Thread(target=submit, args=(i,)) for i in range(30)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert app.state.store.queued() == 5  # before: more than 5 (the count and the insert were two steps)
    assert sorted(statuses) == [202] * 5 + [429] * 25, statuses


def test_the_store_counts_and_inserts_in_one_transaction(tmp_path):
    store = Store(tmp_path / "orbeq.sqlite3")
    outcomes: list[str] = []
    start = threading.Barrier(20)

    def submit(i: int) -> None:
        from service.store import QueueFull

        start.wait()
        try:
            store.submit(f"k{i}", NAP, {"seconds": i}, max_queued=3)
            outcomes.append("queued")
        except QueueFull:
            outcomes.append("full")

    threads = [threading.Thread(target=submit, args=(i,)) for i in range(20)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert outcomes.count("queued") == 3 and store.queued() == 3
    job, fresh = store.submit("k-again", NAP, {"seconds": 1}, max_queued=None)  # no limit asked: queued
    assert fresh and store.queued() == 4

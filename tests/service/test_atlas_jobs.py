"""An atlas job against a real `orbeq serve`: cancelled, it stops and keeps its finished points; killed with
SIGKILL, it runs again after the restart and counts only the points it had not finished."""

from __future__ import annotations

import os
import signal
import time

import httpx
import pytest
from servers import running_server, server_env

from service.atlas_store import PointStore


def poll_job(url: str, job_id: str, until, timeout: float) -> dict:
    """Poll the job; the server computes on its in-process cluster meanwhile, so a slow answer is retried."""
    deadline = time.monotonic() + timeout
    body: dict = {}
    while time.monotonic() < deadline:
        try:
            body = httpx.get(f"{url}/v1/jobs/{job_id}", timeout=30).json()
        except httpx.TimeoutException:
            continue
        if until(body):
            return body
        time.sleep(0.2)
    raise AssertionError(f"job {job_id} never reached the expected state: {body}")


CANCELLED_POINTS = 40
"""Points of the cancelled atlas job: a point here is a two-body solve of 0.1-0.2 s and the atlas sees a cancel within
a second, so with 5 points (as before) the whole job was often done before its cancel took effect (on an idle
machine 3 of 5 runs kept all 5 points: "assert 5 < 5"); with 40 the cancel lands mid-job."""
KILLED_POINTS = 4
"""Points of the job whose server is killed: it is killed once one more point is stored."""


def atlas_job(m1_from: str, m1_to: str, steps: int) -> dict:
    return {
        "path": "/v1/atlas",
        "request": {
            "model": "two-body",
            "fixed": {"m2": "-7/10", "n1": "1/2", "n2": "17/10"},
            "sweep": [{"name": "m1", "from": m1_from, "to": m1_to, "steps": steps}],
            "refine": 0,
            "probe": False,
        },
    }


def wait_points(store: PointStore, at_least: int, timeout: float) -> int:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        n = store.count()
        if n >= at_least:
            return n
        time.sleep(0.2)
    raise AssertionError(f"fewer than {at_least} points stored in {timeout} s")


@pytest.mark.timeout(420)
def test_an_atlas_job_cancelled_or_killed_keeps_its_finished_points(tmp_path):
    db = tmp_path / "jobs.sqlite3"
    env = server_env(db)
    log = tmp_path / "server.log"
    store = PointStore(db, "any")
    cancelled = atlas_job("1/5", "2/5", CANCELLED_POINTS)
    killed = atlas_job("-2/5", "-1/5", KILLED_POINTS)

    with running_server(env, log) as (proc, url):
        job = httpx.post(url + "/v1/jobs", json=cancelled, timeout=30).json()
        wait_points(store, 1, 120)
        answer = httpx.post(f"{url}/v1/jobs/{job['id']}/cancel", timeout=30)
        assert answer.status_code == 200 and answer.json()["state"] == "cancelled"
        time.sleep(3)  # the atlas sees the cancel within a second and cancels its points in flight
        kept = store.count()
        time.sleep(10)
        assert store.count() == kept < CANCELLED_POINTS

        job = httpx.post(url + "/v1/jobs", json=killed, timeout=30).json()
        wait_points(store, kept + 1, 120)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(10)
    before_restart = store.count() - kept

    with running_server(env, log) as (proc, url):
        final = poll_job(url, job["id"], lambda j: j["state"] in ("done", "failed", "cancelled"), 240)
        assert final["state"] == "done", final
        result = final["result"]
        assert len(result["points"]) == KILLED_POINTS
        assert before_restart >= 1, before_restart
        assert (
            result["cached"] >= before_restart and result["computed"] + result["cached"] == KILLED_POINTS
        ), (
            result["cached"],
            result["computed"],
            final["attempts"],
        )

        again = httpx.post(url + "/v1/jobs", json=cancelled, timeout=30).json()  # runs anew after a cancel
        final = poll_job(url, again["id"], lambda j: j["state"] in ("done", "failed", "cancelled"), 240)
        assert final["state"] == "done", final
        assert (
            final["result"]["cached"] >= kept
            and final["result"]["computed"] == CANCELLED_POINTS - final["result"]["cached"]
        )

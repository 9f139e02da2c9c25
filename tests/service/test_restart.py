"""A restart loses nothing: a real `orbeq serve` is killed with SIGKILL while a job runs, and started again."""

from __future__ import annotations

import os
import signal

import httpx
import pytest
from servers import poll_job, running_server, server_env


@pytest.mark.timeout(120)
def test_kill_9_while_a_job_runs_loses_nothing(tmp_path):
    env = server_env(tmp_path / "jobs.sqlite3")
    log = tmp_path / "server.log"
    submission = {"path": "/v1/test/nap", "request": {"seconds": 3, "steps": 30}}

    with running_server(env, log) as (proc, url):
        answer = httpx.post(url + "/v1/jobs", json=submission, timeout=10)
        assert answer.status_code == 202
        job_id = answer.json()["id"]
        running = poll_job(url, job_id, lambda j: j["state"] == "running" and j["progress"] > 0, 30)
        assert running["progress"] < 100
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(10)

    with running_server(env, log) as (proc, url):
        final = poll_job(url, job_id, lambda j: j["state"] in ("done", "failed"), 60)
        assert final["state"] == "done", final
        assert final["result"] == {"slept": 3, "steps": 30}
        assert final["attempts"] == 2  # the run cut short by the kill, and the one that finished
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(10)

    with running_server(env, log) as (proc, url):
        served = httpx.get(f"{url}/v1/jobs/{job_id}", timeout=5).json()
        assert served["state"] == "done" and served["result"] == final["result"]
        again = httpx.post(url + "/v1/jobs", json=submission, timeout=10).json()
        assert again["id"] == job_id and again["state"] == "done" and again["attempts"] == 2

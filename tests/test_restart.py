"""A restart loses nothing: a real `orbeq serve` is killed with SIGKILL while a job runs, and started again."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import httpx
import pytest

if __package__:
    from .processes import stop
    from .test_jobs import APP_REF, TESTS_DIR
else:
    from processes import stop
    from test_jobs import APP_REF, TESTS_DIR


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def orbeq_command() -> list[str]:
    script = Path(sys.executable).with_name("orbeq")
    return [str(script)] if script.exists() else [sys.executable, "-m", "service.cli"]


def server_env(db: Path, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORBEQ_")}
    env.update(
        ORBEQ_DB=str(db),
        ORBEQ_APP=APP_REF,
        PYTHONPATH=os.pathsep.join([TESTS_DIR, os.path.dirname(TESTS_DIR), env.get("PYTHONPATH", "")]).rstrip(
            os.pathsep
        ),
    )
    env.update(extra)
    return env


@contextmanager
def running_server(env: dict[str, str], log: Path, timeout: float = 60.0):
    """`orbeq serve` on a free 127.0.0.1 port; yields (process, base url); always stopped."""
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    with open(log, "ab") as out:
        proc = subprocess.Popen(
            orbeq_command() + ["serve", "--host", "127.0.0.1", "--port", str(port)],
            env=env,
            stdout=out,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    try:
        deadline = time.monotonic() + timeout
        while True:
            if proc.poll() is not None:
                raise AssertionError(f"server exited with {proc.returncode}:\n{log.read_text()[-3000:]}")
            try:
                if httpx.get(url + "/healthz", timeout=2).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                raise AssertionError(f"server not up in {timeout} s:\n{log.read_text()[-3000:]}")
            time.sleep(0.2)
        yield proc, url
    finally:
        stop(proc, grace=10)


def poll_job(url: str, job_id: str, until, timeout: float) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        body = httpx.get(f"{url}/v1/jobs/{job_id}", timeout=5).json()
        if until(body):
            return body
        time.sleep(0.1)
    raise AssertionError(f"job {job_id} never reached the expected state: {body}")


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

"""Jobs on a real Dask cluster: a `dask scheduler` and a `dask worker` on 127.0.0.1, named by the settings."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from contextlib import ExitStack, contextmanager
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from nap_app import APP_REF, build_app, wait_for
from processes import stop
from servers import free_port, server_env

from service.settings import Settings


def dask_command() -> list[str]:
    script = Path(sys.executable).with_name("dask")
    return [str(script)] if script.exists() else [shutil.which("dask") or "dask"]


@contextmanager
def process(args: list[str], env: dict, log: Path):
    with open(log, "ab") as out:
        proc = subprocess.Popen(args, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        yield proc
    finally:
        stop(proc)


def wait_for_worker(address: str, timeout: float = 60.0) -> None:
    from distributed import Client

    deadline = time.monotonic() + timeout
    with Client(address, timeout="20s", set_as_default=False) as client:
        while not client.scheduler_info(n_workers=-1)["workers"]:
            if time.monotonic() > deadline:
                raise AssertionError("no Dask worker joined the scheduler")
            time.sleep(0.2)


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and one worker (which imports the test app) on free loopback ports."""
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = server_env(tmp_path / "unused.sqlite3")
    log = tmp_path / "dask.log"
    with ExitStack() as stack:
        stack.enter_context(
            process(
                dask_command()
                + ["scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard", "--no-show"],
                env,
                log,
            )
        )
        stack.enter_context(
            process(
                dask_command()
                + [
                    "worker",
                    address,
                    "--host",
                    "127.0.0.1",
                    "--nthreads",
                    "2",
                    "--no-dashboard",
                    "--no-nanny",
                    "--memory-limit",
                    "0",
                ],
                env,
                log,
            )
        )
        try:
            wait_for_worker(address)
        except Exception:
            raise AssertionError(f"cluster did not start:\n{log.read_text()[-3000:]}") from None
        yield address


@pytest.mark.timeout(120)
def test_a_job_runs_through_a_real_scheduler_and_worker(tmp_path, cluster):
    settings = Settings(
        db_path=tmp_path / "jobs.sqlite3", dask_scheduler=cluster, app_ref=APP_REF, poll_seconds=0.2
    )
    with TestClient(build_app(settings)) as client:
        job = client.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 1.0, "steps": 10}})
        assert job.status_code == 202
        final, seen = wait_for(client, job.json()["id"], timeout=60)
        assert final["state"] == "done", final
        assert final["result"] == {"slept": 1.0, "steps": 10}
        assert any(0 < p < 100 for p in seen), seen  # progress written by the worker process
        health = client.get("/healthz").json()["jobs"]
        assert health["runner"] == "connected" and health["dask"] == cluster


@pytest.mark.timeout(60)
def test_an_unreachable_scheduler_delays_jobs_but_loses_none(tmp_path):
    address = f"tcp://127.0.0.1:{free_port()}"  # nothing listens there
    settings = Settings(
        db_path=tmp_path / "jobs.sqlite3", dask_scheduler=address, app_ref=APP_REF, poll_seconds=0.2
    )
    with TestClient(build_app(settings)) as client:
        job = client.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 0, "steps": 1}})
        assert job.status_code == 202
        time.sleep(0.5)
        assert client.get(f"/v1/jobs/{job.json()['id']}").json()["state"] == "queued"
        assert client.get("/healthz").status_code == 200

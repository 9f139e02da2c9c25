"""Real `orbeq serve` processes for the tests: a free port, the environment, start and stop, job polling."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import uvicorn
from nap_app import APP_REF, TESTS_DIR
from processes import stop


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
def in_thread(app: Any, **config: Any) -> Iterator[int]:
    """A uvicorn server of the ASGI `app` (with `config`, e.g. http=<protocol>) on a free loopback port, in a thread
    of this process; yields the port."""
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning", **config))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started and time.monotonic() < deadline:
        time.sleep(0.02)
    try:
        yield port
    finally:
        server.should_exit = True
        thread.join(10)


@contextmanager
def running_server(env: dict[str, str], log: Path, timeout: float = 60.0, cwd: Path | None = None):
    """`orbeq serve` on a free 127.0.0.1 port; yields (process, base url); always stopped."""
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    with open(log, "ab") as out:
        proc = subprocess.Popen(
            orbeq_command() + ["serve", "--host", "127.0.0.1", "--port", str(port)],
            env=env,
            cwd=cwd,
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


def ended_job(client, job_id: str, timeout: float = 180.0) -> dict:
    """A job's state once it has ended (done, failed or cancelled), polled through a TestClient; AssertionError
    past the timeout."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        state = client.get(f"/v1/jobs/{job_id}").json()
        if state["state"] in ("done", "failed", "cancelled"):
            return state
        time.sleep(0.2)
    raise AssertionError(f"job {job_id} did not end in {timeout} s: {state}")

"""A hostile solve cannot freeze the server: a real `orbeq serve`, the slowest admitted request we know.

Such a solve holds both cores (compiled path tracking, certification in FLINT) for minutes. Computed in a child
process, it leaves the server free:
`/healthz` answers within 1 s all along; the synchronous request is killed at its limit (413); as a job it
survives `kill -9` of the server only as a job row (its child dies with the server), runs again after the
restart without freezing the new server, and is killed at once when cancelled. A client that disconnects
takes its solve with it.
"""

from __future__ import annotations

import os
import signal
import threading
import time

import httpx
import psutil
import pytest
from chain_strategies import SPATIAL_THREE
from servers import poll_job, running_server, server_env

from service.isolation import child_name

BIG = "12345678901234567890123456789012345678901234567890123456"


PATH = "/v1/chain/equilibria"
HOSTILE = SPATIAL_THREE
"""A spatial chain of three in general position: 9 728 paths from the kept start and certification in acb, minutes
of work (mechanics.chain.cost: 1500 s). Until session 14 the hostile input was the two-body mirror class (m1 m2 =
n1 n2 = 1, m1 = -n2: 35 s), before that two seed-001 bodies with 60-digit rationals; both are answered in about a
second now. When this one is made fast, the test needs the next slowest admitted input."""


def healthz_seconds(url: str) -> float:
    start = time.perf_counter()
    answer = httpx.get(url + "/healthz", timeout=10)
    assert answer.status_code == 200, answer.text
    return time.perf_counter() - start


def worst_healthz(url: str, seconds: float) -> float:
    """The slowest of /healthz answers asked every 0.2 s for `seconds`."""
    worst, deadline = 0.0, time.monotonic() + seconds
    while time.monotonic() < deadline:
        worst = max(worst, healthz_seconds(url))
        time.sleep(0.2)
    return worst


def children(pid: int, purpose: str) -> list[psutil.Process]:
    """The live children of the server `pid` computing for `purpose` (each is named for it: `child_name`). The
    server's calibration solve is a child too, and on a busy machine it can outlast a cancelled job's."""
    try:
        every = psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []
    found = []
    for p in every:
        try:
            if p.status() != psutil.STATUS_ZOMBIE and p.name() == child_name(purpose):
                found.append(p)
        except psutil.NoSuchProcess:
            pass
    return found


def every_child(pid: int) -> str:
    """The server's live children by name, for a failure's message."""
    try:
        return (
            ", ".join(f"{p.pid} {p.name()}" for p in psutil.Process(pid).children(recursive=True)) or "none"
        )
    except psutil.NoSuchProcess:
        return "no server"


def wait_until(condition, timeout: float, what: str, pid: int | None = None) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            seen = f" (the server's children: {every_child(pid)})" if pid is not None else ""
            raise AssertionError(f"not within {timeout} s: {what}{seen}")
        time.sleep(0.1)


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_a_hostile_solve_never_freezes_the_server_nor_survives_it(tmp_path):
    db, log = tmp_path / "orbeq.sqlite3", tmp_path / "server.log"
    env = server_env(db, ORBEQ_SYNC_BUDGET="100000", ORBEQ_SYNC_LIMIT="6", ORBEQ_JOB_SECONDS="3000")
    with running_server(env, log) as (proc, url):
        answer: dict = {}

        def hostile() -> None:
            start = time.perf_counter()
            r = httpx.post(url + PATH, json=HOSTILE, timeout=60)
            answer.update(status=r.status_code, body=r.json(), seconds=time.perf_counter() - start)

        thread = threading.Thread(target=hostile)
        thread.start()
        wait_until(
            lambda: children(proc.pid, "request"), 10, "the hostile request computing in a child", proc.pid
        )
        assert worst_healthz(url, 4.0) < 1.0
        thread.join(30)
        assert answer["status"] == 413 and "synchronous limit of 6 s" in answer["body"]["detail"], answer
        assert answer["seconds"] < 10
        wait_until(lambda: not children(proc.pid, "request"), 5, "the killed child reaped", proc.pid)

        with pytest.raises(
            httpx.ReadTimeout
        ):  # a client that gives up: its solve is killed, not left running
            httpx.post(url + PATH, json=HOSTILE, timeout=1.5)
        wait_until(
            lambda: not children(proc.pid, "request"),
            3,
            "the child of a disconnected client killed",
            proc.pid,
        )

        job = httpx.post(url + "/v1/jobs", json={"path": PATH, "request": HOSTILE}, timeout=10).json()
        poll_job(url, job["id"], lambda b: b["state"] == "running", timeout=30)
        wait_until(lambda: children(proc.pid, "job"), 10, "the job computing in a child", proc.pid)
        assert worst_healthz(url, 3.0) < 1.0
        orphans = children(proc.pid, "job")
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
        wait_until(
            lambda: not any(p.is_running() and p.status() != psutil.STATUS_ZOMBIE for p in orphans),
            5,
            "the job's child dies with the server",
        )

    with running_server(env, log) as (proc, url):
        assert healthz_seconds(url) < 1.0
        again = poll_job(url, job["id"], lambda b: b["state"] == "running" and b["attempts"] == 2, timeout=60)
        wait_until(lambda: children(proc.pid, "job"), 10, "the job running again in a child", proc.pid)
        assert worst_healthz(url, 3.0) < 1.0
        cancelled = httpx.post(f"{url}/v1/jobs/{again['id']}/cancel", timeout=10).json()
        assert cancelled["state"] == "cancelled"
        wait_until(lambda: not children(proc.pid, "job"), 3, "the cancelled job's child killed", proc.pid)
        assert healthz_seconds(url) < 1.0


def test_the_two_body_request_that_froze_the_server_is_answered(tmp_path):
    """Rationals of 60 digits within 1e-59 of m1 = m2 = n1 = n2 = 1 (this test's hostile input until the strata
    refined their eliminated systems): answered in seconds, verdicts included (their exact zero modes have integers
    past the doubles' range)."""
    from fastapi.testclient import TestClient

    from service.app import create_app
    from service.settings import Settings

    digits = BIG + "789"
    body = {
        "dimensionless": {
            "m1": f"{digits}7/{digits}1",
            "m2": f"{digits}3/{digits}9",
            "n1": f"{digits}1/{digits}3",
            "n2": f"{digits}9/{digits}7",
        }
    }
    settings = Settings.from_env().with_(
        db_path=tmp_path / "jobs.sqlite3", store_results=False, sync_budget_seconds=1000.0
    )  # its estimate (mechanics.two_body.cost, 34 s for 787-bit coefficients) is far above the solve's time now
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        answer = c.post("/v1/two-body/equilibria", json=body)
    assert answer.status_code == 200, answer.text
    assert answer.json()["complete"] and answer.json()["count"] > 0

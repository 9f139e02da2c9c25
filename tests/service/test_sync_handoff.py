"""Honest budgets (issue 18): a synchronous solve that runs past its wait goes on as a job, answered 202 + Location.

Real `orbeq serve` processes. With ORBEQ_SYNC_SECONDS shrunk to 0.05 s, well below the solve of a point with 60-digit
rationals close to two bifurcations (about 1.2 s on this 2-core machine), the request is admitted (its estimate is
within the budget, raised for it), runs past the wait and is answered 202 with the job's URL;
the job finishes with exactly the answer a synchronous run gives, after one solve only (the metrics count the child
processes by purpose), and the Python client follows the 202 by itself. A cancel kills the handed-off solve.
"""

from __future__ import annotations

import re
import time

import httpx
import psutil
import pytest
from servers import poll_job, running_server, server_env

from orbeq.client import Client

PATH = "/v1/two-body/equilibria"


DIGITS = ("1234567890" * 6)[:59]
SLOW_POINT = {
    "dimensionless": {
        "m1": f"{DIGITS}7/{DIGITS}1",
        "m2": f"{DIGITS}3/{DIGITS}9",
        "n1": f"{DIGITS}1/{DIGITS}3",
        "n2": "5/7",
    }
}
"""About the slowest point the schema admits: 60-digit rationals (schemas.exact.MAX_DIGITS) within 1e-59 of the
bifurcations m1 = 1 and n1 = 1, where the balls need 1e-240 before the Jacobian proves each point simple. Its solve
takes about 1.2 s here, 25 times WAIT."""
WAIT = "0.05"
"""ORBEQ_SYNC_SECONDS of the servers that hand off: a fresh solve of any point takes longer (0.15 s of CPU at least)."""
BUDGET = "100000"
"""ORBEQ_SYNC_BUDGET: the estimate of a solve with 60-digit rationals passes the default budget."""


def timeless(answer: dict) -> dict:
    """An answer without its `seconds` (the wall time of its solve, different on every run)."""
    return {k: v for k, v in answer.items() if k != "seconds"}


def children_started(url: str) -> dict[str, float]:
    text = httpx.get(url + "/metrics", timeout=10).text
    return {
        m[0]: float(m[1]) for m in re.findall(r'^orbeq_children_total\{purpose="(\w+)"\} (\S+)$', text, re.M)
    }


@pytest.fixture(scope="module")
def synchronous_answer(tmp_path_factory):
    """The point answered synchronously by a server with the default wait."""
    folder = tmp_path_factory.mktemp("sync")
    env = server_env(
        folder / "orbeq.sqlite3", ORBEQ_STORE_RESULTS="0", ORBEQ_CALIBRATE="0", ORBEQ_SYNC_BUDGET=BUDGET
    )
    with running_server(env, folder / "server.log") as (_proc, url):
        answer = httpx.post(url + PATH, json=SLOW_POINT, timeout=120)
        assert answer.status_code == 200, answer.text
        return timeless(answer.json())


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_a_solve_past_the_wait_becomes_a_job_with_the_same_answer_and_one_solve(tmp_path, synchronous_answer):
    env = server_env(
        tmp_path / "orbeq.sqlite3", ORBEQ_SYNC_SECONDS=WAIT, ORBEQ_CALIBRATE="0", ORBEQ_SYNC_BUDGET=BUDGET
    )
    with running_server(env, tmp_path / "server.log") as (_proc, url):
        before = children_started(url)
        start = time.perf_counter()
        answer = httpx.post(url + PATH, json=SLOW_POINT, timeout=60)
        waited = time.perf_counter() - start
        assert answer.status_code == 202, answer.text
        assert waited < 5, waited
        location = answer.headers["location"]
        job_id = answer.json()["id"]
        assert location == f"/v1/jobs/{job_id}" and answer.json()["state"] == "running"
        done = poll_job(url, job_id, lambda b: b["state"] in ("done", "failed", "cancelled"), timeout=120)
        assert done["state"] == "done", done
        assert done["attempts"] == 1 and done["status_code"] == 200
        assert timeless(done["result"]) == synchronous_answer
        after = children_started(url)
        assert after["request"] - before.get("request", 0) == 1, (before, after)
        assert after["job"] == before.get("job", 0), "the job ran the solve a second time"
        # the same request again: the job's answer is served from the store, and as a job it is that job
        again = httpx.post(url + PATH, json=SLOW_POINT, timeout=60)
        assert again.status_code == 200 and again.headers.get("x-orbeq-stored") == "true"
        assert again.json() == done["result"]
        submitted = httpx.post(url + "/v1/jobs", json={"path": PATH, "request": SLOW_POINT}, timeout=30)
        assert submitted.json()["id"] == job_id
        assert children_started(url)["request"] == after["request"]


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_the_client_follows_the_202_to_the_answer(tmp_path, synchronous_answer):
    env = server_env(
        tmp_path / "orbeq.sqlite3",
        ORBEQ_SYNC_SECONDS=WAIT,
        ORBEQ_CALIBRATE="0",
        ORBEQ_STORE_RESULTS="0",
        ORBEQ_SYNC_BUDGET=BUDGET,
    )
    with running_server(env, tmp_path / "server.log") as (_proc, url):
        orbeq = Client(url, poll=0.2)
        assert timeless(orbeq.post(PATH, SLOW_POINT, progress=False)) == synchronous_answer
        started = children_started(url)
        assert started["request"] == 1 and started["job"] == 0, started


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_cancelling_a_handed_off_job_kills_its_solve(tmp_path):
    env = server_env(
        tmp_path / "orbeq.sqlite3", ORBEQ_SYNC_SECONDS=WAIT, ORBEQ_CALIBRATE="0", ORBEQ_SYNC_BUDGET=BUDGET
    )
    with running_server(env, tmp_path / "server.log") as (proc, url):
        answer = httpx.post(url + PATH, json=SLOW_POINT, timeout=60)
        assert answer.status_code == 202, answer.text
        job_id = answer.json()["id"]
        server = psutil.Process(proc.pid)
        assert server.children(recursive=True), "the handed-off solve should still be running"
        cancelled = httpx.post(f"{url}/v1/jobs/{job_id}/cancel", timeout=10)
        assert cancelled.status_code == 200 and cancelled.json()["state"] == "cancelled"
        deadline = time.monotonic() + 5
        while [p for p in server.children(recursive=True) if p.status() != psutil.STATUS_ZOMBIE]:
            assert time.monotonic() < deadline, "the solve outlived its cancelled job"
            time.sleep(0.1)
        assert httpx.get(f"{url}/v1/jobs/{job_id}", timeout=10).json()["state"] == "cancelled"

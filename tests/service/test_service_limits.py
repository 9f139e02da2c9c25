"""Limits of the service (issue 14): killed children, size and queue limits, private Dask, store faults, strict input."""

from __future__ import annotations

import json
import math
import os
import sqlite3
import time
from fractions import Fraction

import nap_app
import psutil
import pytest
from fastapi import APIRouter
from fastapi.testclient import TestClient
from hypothesis import given
from hypothesis import settings as hsettings
from hypothesis import strategies as st
from nap_app import wait_for
from pydantic import BaseModel, ConfigDict

from schemas.exact import Exact
from service.gate import exact_numbers
from service.isolation import ChildFailed, OverMemory, OverTime, StoppedOnRequest, child_name, run_isolated
from service.settings import Settings
from service.store import Store

APP_REF = f"{__name__}:build_app"


class Echo(BaseModel):
    model_config = ConfigDict(extra="forbid")
    q: Exact
    megabytes: int = 0
    pid: bool = False


extra_router = APIRouter(tags=["test only"])


@extra_router.post("/v1/test/echo")
def echo(body: Echo) -> dict:
    """The exact value read; allocates `megabytes` first; with `pid`, the process that computed it."""
    hog = bytearray(body.megabytes * 2**20)
    hog[::4096] = b"x" * len(hog[::4096])
    return {"q": str(body.q), "pid": os.getpid() if body.pid else None}


def build_app(settings: Settings | None = None):
    app = nap_app.build_app(settings)
    app.include_router(extra_router)
    return app


def settings_for(db, **changes) -> Settings:
    return Settings(db_path=db, app_ref=APP_REF, sync_budget_seconds=60.0, poll_seconds=0.2).with_(**changes)


@pytest.fixture()
def db(tmp_path):
    return tmp_path / "orbeq.sqlite3"


# --- killable children ----------------------------------------------------------------------------------


def _sleep(seconds: float) -> str:
    time.sleep(seconds)
    return "woke"


def _allocate(megabytes: int) -> int:
    return len(bytearray(megabytes * 2**20))


def _fail() -> None:
    raise ValueError("x" * 10_000)


def _own_name() -> str:
    with open("/proc/self/comm", encoding="ascii") as f:
        return f.read().strip()


@pytest.mark.skipif(
    not os.path.exists("/proc/self/comm"), reason="no /proc: children keep their parent's name"
)
def test_a_child_is_named_for_its_purpose():
    assert run_isolated(_own_name, seconds=10, purpose="job") == child_name("job") == "orbeq-job"
    assert run_isolated(_own_name, seconds=10, purpose="calibration") == "orbeq-calibrati"  # 15 bytes at most
    assert _own_name() != "orbeq-job"  # the parent keeps its own


def test_a_child_answers_or_is_stopped_saying_why():
    assert run_isolated(_sleep, (0.05,), seconds=10) == "woke"
    start = time.monotonic()
    with pytest.raises(OverTime):
        run_isolated(_sleep, (30,), seconds=0.5)
    assert time.monotonic() - start < 3
    with pytest.raises(StoppedOnRequest, match="enough"):
        run_isolated(_sleep, (30,), seconds=30, stop=lambda: "enough")
    with pytest.raises(OverMemory):
        run_isolated(_allocate, (2048,), seconds=30, memory_bytes=200 * 2**20)
    assert run_isolated(_allocate, (50,), seconds=30, memory_bytes=400 * 2**20) == 50 * 2**20
    with pytest.raises(ChildFailed) as failed:
        run_isolated(_fail, seconds=10)
    assert len(str(failed.value)) < 600


def test_a_synchronous_request_is_killed_at_its_limit_and_at_its_memory(db):
    settings = settings_for(db, run_jobs=False, sync_limit_seconds=1.0, memory_mb=150)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        start = time.monotonic()
        slow = c.post("/v1/test/nap", json={"seconds": 20, "steps": 2})
        assert slow.status_code == 413 and "synchronous limit of 1 s" in slow.json()["detail"]
        assert time.monotonic() - start < 5
        hog = c.post("/v1/test/echo", json={"q": 1, "megabytes": 1024})
        assert hog.status_code == 413 and "memory" in hog.json()["detail"]
        ok = c.post("/v1/test/echo", json={"q": "1/3", "pid": True})
        assert ok.status_code == 200 and ok.json()["pid"] != os.getpid()  # computed in a child


def test_a_job_over_its_time_limit_is_killed_and_failed(db):
    settings = settings_for(db, job_seconds=1.5)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        job = c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 30, "steps": 1}}).json()
        final, _ = wait_for(c, job["id"], timeout=30)
    assert final["state"] == "failed" and "time limit of 1.5 s" in final["error"]["detail"]


def test_runs_cut_short_count_against_the_limit_and_such_a_job_is_not_run_again(db):
    now = [1000.0]
    store = Store(db, clock=lambda: now[0])
    job, _ = store.submit("k", "/v1/test/nap", {"seconds": 1})
    first = store.begin(job.id, max_attempts=3, job_seconds=100)
    assert first is not None and first.spent == 0
    now[0] += 60
    store.heartbeat(job.id, first.run)  # alive at 60 s; then the server is killed
    now[0] += 5
    second = store.begin(job.id, max_attempts=3, job_seconds=100)
    assert second is not None and second.spent == pytest.approx(60)
    now[0] += 50
    store.heartbeat(job.id, second.run)
    assert store.begin(job.id, max_attempts=3, job_seconds=100) is None
    failed = store.get(job.id)
    assert failed.state == "failed" and "not run again" in failed.error["detail"]


# --- quotas -------------------------------------------------------------------------------------------


def test_the_queue_is_bounded_with_retry_after(db):
    settings = settings_for(db, run_jobs=False, max_queued=2)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        submit = lambda s: c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": s}})  # noqa: E731
        assert submit(1).status_code == submit(2).status_code == 202
        full = submit(3)
        assert full.status_code == 429 and int(full.headers["retry-after"]) > 0
        assert submit(1).status_code == 202  # the same request is the same job: the queue does not grow


def test_at_most_max_running_jobs_run_at_once(db):
    settings = settings_for(db, max_running=1)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        ids = [
            c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 1.0 + i / 10}}).json()[
                "id"
            ]
            for i in range(3)
        ]
        most = 0
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            states = [c.get(f"/v1/jobs/{i}").json()["state"] for i in ids]
            most = max(most, states.count("running"))
            if all(s == "done" for s in states):
                break
            time.sleep(0.05)
    assert states == ["done"] * 3 and most == 1


def test_work_beyond_the_job_time_limit_is_refused_at_submit(db):
    settings = settings_for(db, run_jobs=False, job_seconds=8)
    big = "1234567890" * 5
    hostile = {"dimensionless": {"m1": f"{big}7/{big}1", "m2": "1/2", "n1": "1/3", "n2": "5/7"}}
    atlas = {
        "model": "two-body",
        "fixed": {"m2": "1/2", "n1": "1/3", "n2": "5/7"},
        "sweep": [{"name": "m1", "from": "1/10", "to": "3", "steps": 100}],
        "refine": 0,
    }
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        for path, request in (("/v1/two-body/equilibria", hostile), ("/v1/atlas", atlas)):
            answer = c.post("/v1/jobs", json={"path": path, "request": request})
            assert answer.status_code == 413 and "job time limit of 8 s" in answer.json()["detail"], (
                answer.text
            )
        small = {"dimensionless": {"m1": "17/10", "m2": "1/2", "n1": "1/3", "n2": "5/7"}}
        assert (
            c.post("/v1/jobs", json={"path": "/v1/two-body/equilibria", "request": small}).status_code == 202
        )


def test_the_cost_of_a_two_body_solve_grows_with_the_bit_size():
    from mechanics.core.geometry.parameters import dimensionless_coefficients
    from service.cost import two_body_estimate

    def cost(q: int) -> float:
        shift = Fraction(1, q)
        return two_body_estimate(
            dimensionless_coefficients(
                Fraction(17, 10) + shift,
                Fraction(1, 2) + shift,
                Fraction(1, 3) + shift,
                Fraction(5, 7) + shift,
            )
        ).seconds

    costs = [cost(q) for q in (1, 10**8, 10**16, 10**60)]
    assert costs == sorted(costs) and costs[1] > 1.5 * costs[0] and costs[3] > 10 * costs[0]


# --- private Dask ---------------------------------------------------------------------------------------


def test_nothing_listens_on_all_interfaces(db):
    from servers import free_port

    # a dashboard asked for on loopback: the one listener, and not on all interfaces
    settings = settings_for(db, dask_dashboard=f"127.0.0.1:{free_port()}")
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        job = c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 0.1}}).json()
        final, _ = wait_for(c, job["id"])
        assert final["state"] == "done"
        listening = [
            s.laddr for s in psutil.Process().net_connections(kind="inet") if s.status == psutil.CONN_LISTEN
        ]
    assert listening, "the dashboard asked for should be found listening"
    assert all(addr.ip in ("127.0.0.1", "::1") for addr in listening), listening


# --- sizes, labels, keys --------------------------------------------------------------------------------


def test_bodies_over_the_limit_are_refused_before_reading(db):
    settings = settings_for(db, run_jobs=False, max_body_bytes=1000)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        big = c.post(
            "/v1/test/echo",
            content=b'{"q": "' + b"1" * 5000 + b'"}',
            headers={"content-type": "application/json"},
        )
        assert big.status_code == 413 and len(big.content) < 300
        jobs = c.post("/v1/jobs", json={"path": "/v1/test/echo", "request": {"q": "1" * 5000}})
        assert jobs.status_code == 413


@pytest.mark.parametrize("q", ["1" * 61, "1/" + "3" * 61, "1" * 60 + "/" + "7" * 70, "0." + "1" * 200])
def test_a_rational_of_too_many_digits_is_refused_saying_the_limit(db, q):
    settings = settings_for(db, run_jobs=False)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        answer = c.post("/v1/test/echo", json={"q": q})
    assert answer.status_code == 422 and "at most 60 digits" in answer.text, answer.text


def test_errors_quote_a_short_prefix_of_the_input(db):
    settings = settings_for(db, run_jobs=False)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        answer = c.post("/v1/test/echo", json={"q": 1, "k" * 200_000: 1})
        path = c.post("/v1/jobs", json={"path": "/v1/" + "a" * 200, "request": {}})
    assert answer.status_code == 422 and len(answer.content) < 2000
    assert path.status_code == 422 and len(path.content) < 2000


def test_made_up_methods_share_one_metrics_label(db):
    settings = settings_for(db, run_jobs=False)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        for i in range(30):
            c.request(f"BREW{i}", "/healthz")
        text = c.get("/metrics").text
    assert "BREW" not in text and 'method="other"' in text


@hsettings(max_examples=60, deadline=None)
@given(st.integers(-(10**30), 10**30), st.integers(0, 30))
def test_long_json_numbers_are_read_exactly(mantissa, scale):
    digits = str(abs(mantissa)).rjust(scale + 1, "0")
    text = ("-" if mantissa < 0 else "") + (
        f"{digits[:-scale]}.{digits[-scale:]}" if scale else f"{digits}.0"
    )
    value = json.loads(exact_numbers(f'{{"q": {text}}}'.encode()))["q"]
    read = Fraction(value) if isinstance(value, str) else Fraction(repr(value))
    assert read == Fraction(mantissa, 10**scale)


@pytest.mark.parametrize("text", ["1e-400", "1e400", "-2.5e-330", "123456789.123456789"])
def test_numbers_a_float_would_overflow_underflow_or_round_are_kept_as_text(text):
    assert json.loads(exact_numbers(f'{{"q": {text}}}'.encode()))["q"] == text


def test_the_same_rational_in_any_spelling_is_one_stored_answer_and_invalid_bodies_none(db):
    settings = settings_for(db, run_jobs=False)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        first = c.post("/v1/test/echo", json={"q": "1/2"})
        assert first.headers["x-orbeq-stored"] == "false"
        for spelling in (0.5, "0.50", "2/4", " 1/2 "):
            again = c.post("/v1/test/echo", json={"q": spelling})
            assert again.headers["x-orbeq-stored"] == "true" and again.json() == first.json(), spelling
        refused = c.post("/v1/test/echo", json={"q": "1/2", "unknown": 1})
        assert refused.status_code == 422
        long_number = c.post(
            "/v1/test/echo",
            content=b'{"q": 0.12345678901234567891}',
            headers={"content-type": "application/json"},
        )
        assert long_number.json()["q"] == "12345678901234567891/100000000000000000000"


def test_the_answer_store_has_a_size_cap(db):
    store = Store(db, cap_bytes=10_000)
    for i in range(30):
        store.save_answer(f"k{i}", "/v1/x", "application/json", b"x" * 1000)
    assert store.answers_bytes() <= 10_000 and store.answer("k29") is not None and store.answer("k0") is None
    store.save_answer("huge", "/v1/x", "application/json", b"x" * 20_000)
    assert store.answer("huge") is None


def test_job_keys_carry_the_code_fingerprint(db):
    settings = settings_for(db, run_jobs=False)
    one, two = build_app(settings), build_app(settings)
    two.state.answer_version = one.state.answer_version + "-changed-engine"
    body = {"path": "/v1/test/nap", "request": {"seconds": 1}}
    with TestClient(one) as a, TestClient(two) as b:
        assert a.post("/v1/jobs", json=body).json()["id"] != b.post("/v1/jobs", json=body).json()["id"]


@pytest.mark.parametrize(
    "request_body",
    [
        {"dimensionless": {"m1": 2, "m2": 3, "n1": 5, "n2": 7, "coupling_sign": True}},
        {"dimensionless": {"m1": 2, "m2": 3, "n1": 5, "n2": 7, "coupling_sign": "1"}},
    ],
)
def test_coupling_sign_is_an_integer_not_a_boolean_nor_a_string(db, request_body):
    with TestClient(build_app(settings_for(db, run_jobs=False)), raise_server_exceptions=False) as c:
        assert c.post("/v1/two-body/equilibria", json=request_body).status_code == 422


def test_chart_ranges_are_ordered(db):
    with TestClient(build_app(settings_for(db, run_jobs=False)), raise_server_exceptions=False) as c:
        answer = c.post("/v1/cylindrical-precession/chart", json={"e_min": "1/2", "e_max": "1/4"})
    assert answer.status_code == 422 and "e_min" in answer.text


# --- store faults ---------------------------------------------------------------------------------------


def test_a_locked_store_is_answered_fast_and_computations_go_on(db):
    settings = settings_for(db, run_jobs=False, db_busy_seconds=0.3)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        assert c.get("/healthz").json()["db"] == "ok"
        holder = sqlite3.connect(db, isolation_level=None)
        holder.execute("BEGIN EXCLUSIVE")
        try:
            start = time.monotonic()
            jobs = c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 2}})
            assert jobs.status_code == 503 and int(jobs.headers["retry-after"]) > 0
            health = c.get("/healthz")
            assert health.status_code == 503 and health.json()["db"] == "locked"
            computed = c.post("/v1/test/echo", json={"q": "2/3"})
            assert computed.status_code == 200 and computed.headers["x-orbeq-stored"] == "false"
            assert time.monotonic() - start < 8
        finally:
            holder.execute("ROLLBACK")
            holder.close()
        assert c.get("/healthz").json()["db"] == "ok"
        # the answer went out before the store's write, which the lock refused: it was not kept, so it is computed
        # again, and kept this time
        assert c.post("/v1/test/echo", json={"q": "2/3"}).headers["x-orbeq-stored"] == "false"
        assert c.post("/v1/test/echo", json={"q": "2/3"}).headers["x-orbeq-stored"] == "true"


def test_a_store_that_cannot_be_read_is_named_in_the_answer(db, monkeypatch):
    def unreadable(self, key):
        raise sqlite3.OperationalError("disk I/O error")

    with TestClient(build_app(settings_for(db, run_jobs=False)), raise_server_exceptions=False) as c:
        monkeypatch.setattr(Store, "answer", unreadable)
        computed = c.post("/v1/test/echo", json={"q": "4/9"})
    assert computed.status_code == 200 and computed.json()["q"] == "4/9"
    assert computed.headers["x-orbeq-store"].startswith("unavailable")


def test_a_vanished_store_is_made_again(db):
    with TestClient(build_app(settings_for(db, run_jobs=False)), raise_server_exceptions=False) as c:
        assert c.get("/healthz").json()["db"] == "ok"
        for suffix in ("", "-wal", "-shm"):
            if os.path.exists(f"{db}{suffix}"):
                os.unlink(f"{db}{suffix}")
        assert c.get("/healthz").json()["db"] == "ok"
        assert c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 1}}).status_code == 202


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes read-only files")
def test_a_read_only_store_is_reported(db):
    with TestClient(build_app(settings_for(db, run_jobs=False)), raise_server_exceptions=False) as c:
        assert c.get("/healthz").json()["db"] == "ok"
        os.chmod(db, 0o444)
        try:
            health = c.get("/healthz")
            assert health.status_code == 503 and health.json()["db"] != "ok"
            assert c.post("/v1/test/echo", json={"q": "5/7"}).status_code == 200
        finally:
            os.chmod(db, 0o644)


def test_settings_refuse_nonsense():
    with pytest.raises(ValueError):
        Settings(db_path="x", max_queued=0)
    with pytest.raises(ValueError):
        Settings(db_path="x", sync_limit_seconds=-1)
    assert math.isfinite(Settings.from_env({"ORBEQ_MAX_RUNNING": "3"}).max_running)

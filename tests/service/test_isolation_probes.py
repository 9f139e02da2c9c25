"""What the service tells and what it exposes (issue 29, item 6): /healthz tells the present state, Dask's HTTP serves
nothing unless asked, and a claim re-checks its owner inside its transaction.

Before: /healthz kept reporting `jobs.error` after the store had recovered; the in-process cluster's loopback HTTP
answered /sitemap.json and /status; `Store.claim` picked its jobs before `BEGIN IMMEDIATE` and took them whoever
held them by then, so two servers claiming at once could both run one job.
"""

from __future__ import annotations

import sqlite3
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

import httpx
import nap_app
import psutil
from fastapi.testclient import TestClient
from nap_app import wait_for
from servers import free_port

from service.settings import Settings
from service.store import Store


def settings_for(db, **changes) -> Settings:
    return Settings(db_path=db, app_ref=nap_app.APP_REF, poll_seconds=0.1, calibrate=False).with_(**changes)


def listening() -> list:
    """The addresses this process listens on."""
    return [s.laddr for s in psutil.Process().net_connections(kind="inet") if s.status == psutil.CONN_LISTEN]


def until(check: Callable[[], bool], timeout: float) -> bool:
    """Poll `check` every 50 ms until it holds (True) or `timeout` seconds pass (False)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if check():
            return True
        time.sleep(0.05)
    return False


def test_healthz_reports_the_jobs_error_only_while_it_lasts(tmp_path, monkeypatch):
    with TestClient(nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3"))) as c:
        store = c.app.state.store
        real_claim = store.claim

        def broken(*args, **kwargs):
            raise sqlite3.OperationalError("disk I/O error")

        monkeypatch.setattr(store, "claim", broken)
        assert until(lambda: c.get("/healthz").json()["jobs"]["error"] is not None, timeout=5)
        monkeypatch.setattr(store, "claim", real_claim)
        assert until(lambda: c.get("/healthz").json()["jobs"]["error"] is None, timeout=15)
        assert c.get("/healthz").json()["status"] == "ok"


def test_the_in_process_cluster_serves_no_http(tmp_path):
    before = set(listening())  # whatever other tests of this process left open
    with TestClient(nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3"))) as c:
        job = c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 0.1}}).json()
        final, _ = wait_for(c, job["id"])
        assert final["state"] == "done"  # the cluster is up and ran a job
        assert set(listening()) - before == set()


def test_a_dashboard_the_operator_asks_for_is_served_where_asked(tmp_path):
    port = free_port()
    settings = settings_for(tmp_path / "orbeq.sqlite3", dask_dashboard=f"127.0.0.1:{port}")
    before = set(listening())
    with TestClient(nap_app.build_app(settings)) as c:
        job = c.post("/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 0.1}}).json()
        assert wait_for(c, job["id"])[0]["state"] == "done"
        assert [(a.ip, a.port) for a in set(listening()) - before] == [("127.0.0.1", port)]
        assert httpx.get(f"http://127.0.0.1:{port}/sitemap.json", timeout=5).status_code == 200


class _Hooked:
    """A connection that calls `hook` once, just before its first `BEGIN IMMEDIATE`."""

    def __init__(self, conn: sqlite3.Connection, hook: Callable[[], None]):
        self.conn = conn
        self.hook: Callable[[], None] | None = hook

    def execute(self, sql: str, *args):
        if sql == "BEGIN IMMEDIATE" and self.hook is not None:
            hook, self.hook = self.hook, None
            hook()
        return self.conn.execute(sql, *args)


class InterruptedStore(Store):
    """A store whose next write transaction lets `meanwhile` run first: another server's claim, say."""

    meanwhile: Callable[[], None] | None = None

    @contextmanager
    def _db(self) -> Iterator:
        with super()._db() as conn:
            hook, self.meanwhile = self.meanwhile, None
            yield conn if hook is None else _Hooked(conn, hook)


def test_two_servers_claiming_at_once_never_both_hold_a_job(tmp_path):
    db = tmp_path / "orbeq.sqlite3"
    one, two = InterruptedStore(db), Store(db)
    jobs = [one.submit(f"k{i}", "/v1/test/nap", {"seconds": i})[0].id for i in range(3)]
    held_by_two: list[str] = []
    one.meanwhile = lambda: held_by_two.extend(job.id for job in two.claim("two", lease_seconds=60))
    held_by_one = [job.id for job in one.claim("one", lease_seconds=60)]
    assert sorted(held_by_two) == sorted(jobs)  # the other server came first and took them all
    assert held_by_one == []
    assert {row.owner for row in (one.get(j) for j in jobs) if row is not None} == {"two"}

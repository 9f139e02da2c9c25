"""The store's cap bounds the file, job results included (issue 29, item 4 of "What to build").

Before: only the `results` table was capped, by the server's own `Store`; a job opened the file without the cap and
finished jobs were never pruned, so with ORBEQ_STORE_MB = 5 the file grew to 27 MiB.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import nap_app
import pytest
from fastapi import APIRouter
from fastapi.testclient import TestClient
from nap_app import wait_for
from pydantic import BaseModel, ConfigDict, Field

from service.settings import Settings
from service.store import MAX_STORED_BYTES, Store

APP_REF = f"{__name__}:build_app"

SLACK = 96 * 1024
"""What SQLite adds to the bytes the cap counts: pages, indexes, the journal (measured: about 80 KiB)."""


class Bulk(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kilobytes: int = Field(ge=0, le=1024)
    tag: int = 0


bulk_router = APIRouter(tags=["test only"])


@bulk_router.post("/v1/test/bulk")
def bulk(body: Bulk) -> dict:
    """An answer of about `kilobytes` KiB."""
    return {"tag": body.tag, "data": "x" * (body.kilobytes * 1024)}


def build_app(settings: Settings | None = None):
    app = nap_app.build_app(settings)
    app.include_router(bulk_router)
    return app


def file_bytes(db: Path) -> int:
    """The SQLite file and its journal, as they are on disk."""
    return sum(os.path.getsize(f"{db}{suffix}") for suffix in ("", "-wal") if os.path.exists(f"{db}{suffix}"))


def finished_job(store: Store, key: str, result: dict) -> str:
    """A job for `key`, run and done with `result`; its id."""
    job, _ = store.submit(key, "/v1/test/bulk", {"key": key})
    begun = store.begin(job.id, max_attempts=3)
    assert begun is not None
    store.finish(job.id, 200, result, run=begun.run)
    return job.id


def all_finished(store: Store, timeout: float) -> None:
    """Wait until no job is queued or running."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        counts = store.counts()
        if counts["queued"] + counts["running"] == 0:
            return
        time.sleep(0.1)
    raise AssertionError(f"jobs still unfinished after {timeout} s: {store.counts()}")


@pytest.fixture()
def db(tmp_path):
    return tmp_path / "orbeq.sqlite3"


def test_many_job_results_keep_the_file_under_the_cap(db):
    cap = 256 * 1024
    store = Store(db, cap_bytes=cap)
    ids = []
    for i in range(300):
        ids.append(finished_job(store, f"k{i}", {"i": i, "data": "x" * 8000}))
        store.save_answer(f"a{i}", "/v1/test/bulk", "application/json", b"y" * 3000)
        assert store.stored_bytes() <= cap
    assert file_bytes(db) <= cap + SLACK
    newest = store.get(ids[-1])
    assert newest is not None and newest.result["i"] == 299 and store.answer("a299") is not None
    assert store.get(ids[0]) is None and store.answer("a0") is None  # the oldest went first


def test_unfinished_jobs_are_never_pruned(db):
    store = Store(db, cap_bytes=40_000)
    waiting, _ = store.submit("waiting", "/v1/test/bulk", {"pad": "p" * 20_000})
    for i in range(10):
        finished_job(store, f"k{i}", {"data": "x" * 8000})
    kept = store.get(waiting.id)
    assert kept is not None and kept.state == "queued" and store.stored_bytes() <= 40_000


def test_a_result_larger_than_the_cap_fails_its_job_saying_so(db):
    store = Store(db, cap_bytes=10_000)
    job_id = finished_job(store, "big", {"data": "x" * 20_000})
    job = store.get(job_id)
    assert job is not None and job.state == "failed" and job.result is None
    assert "ORBEQ_STORE_MB" in job.error["detail"] and file_bytes(db) <= 10_000 + SLACK


def test_a_stored_answer_over_the_cap_or_the_answer_limit_is_not_kept(db):
    store = Store(db, cap_bytes=10_000, answer_limit_bytes=5_000)
    assert not store.save_answer("over-limit", "/v1/x", "application/json", b"x" * 6_000)
    assert Store(db).answer_limit_bytes == MAX_STORED_BYTES  # every store has the limit, whoever opens it
    assert not Store(db, cap_bytes=1_000).save_answer("over-cap", "/v1/x", "application/json", b"x" * 2_000)
    assert store.save_answer("fits", "/v1/x", "application/json", b"x" * 4_000)
    assert store.answer("over-limit") is None and store.answer("over-cap") is None


def test_jobs_run_by_the_server_keep_the_file_under_the_cap(db):
    cap = 96 * 1024
    settings = Settings(
        db_path=db, app_ref=APP_REF, poll_seconds=0.1, calibrate=False, store_mb=cap / 2**20, max_running=2
    )
    with TestClient(build_app(settings)) as c:
        ids = []  # 12 results of 16 KiB, each also kept as a stored answer: 384 KiB without a cap
        for tag in range(12):
            job = c.post("/v1/jobs", json={"path": "/v1/test/bulk", "request": {"kilobytes": 16, "tag": tag}})
            assert job.status_code == 202, job.text
            ids.append(job.json()["id"])
        store: Store = c.app.state.store
        all_finished(store, timeout=90)
        final, _ = wait_for(c, ids[-1])
        assert final["state"] == "done" and len(final["result"]["data"]) == 16 * 1024
        assert store.stored_bytes() <= cap and file_bytes(db) <= cap + SLACK
        gone = c.get(f"/v1/jobs/{ids[0]}")
        assert gone.status_code == 404 and "pruned" in gone.json()["detail"]

"""A repeated request is answered from the store: synchronous 200 answers kept in SQLite, shared with jobs.

The independent fact is a call counter in the route: an answer from the store never reaches it.
"""

from __future__ import annotations

import fcntl
import os
import tempfile

import nap_app
import pytest
from fastapi import APIRouter, Depends, HTTPException
from fastapi.responses import Response
from fastapi.testclient import TestClient
from metrics_text import samples
from pydantic import BaseModel, ConfigDict, Field

from service.budget import Budget
from service.deps import sync_budget
from service.fingerprint import code_fingerprint
from service.jobs import execute_job
from service.settings import Settings

APP_REF = f"{__name__}:build_app"

_CALLS = os.path.join(tempfile.mkdtemp(prefix="orbeq-calls-"), "calls")
"""One byte per call of the route: the route computes in a child process, so the count lives in a file."""


def calls() -> int:
    try:
        return os.path.getsize(_CALLS)
    except FileNotFoundError:
        return 0


def _count_call() -> int:
    with open(_CALLS, "ab") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        f.write(b".")
        f.flush()
        return os.path.getsize(_CALLS)


class Count(BaseModel):
    model_config = ConfigDict(extra="forbid")
    x: int = Field(ge=0, le=10**6)
    tag: str = ""
    fail: bool = False
    format: str = Field("json", pattern="^(json|png)$")
    cost: float = 0.0


count_router = APIRouter(tags=["test only"])


@count_router.post("/v1/test/count", response_model=None)
def count(body: Count, budget: Budget = Depends(sync_budget)):
    """Counts its calls; PNG-like bytes with "format": "png"; 500 with "fail"; over the budget with "cost"."""
    budget.require(body.cost, "this count")
    n = _count_call()
    if body.fail:
        raise HTTPException(status_code=500, detail="asked to fail")
    if body.format == "png":
        return Response(
            content=b"\x89PNG\r\n\x1a\n" + bytes(range(256)) + str(body.x).encode(), media_type="image/png"
        )
    return {"x": body.x, "tag": body.tag, "call": n}


def build_app(settings: Settings | None = None):
    app = nap_app.build_app(settings)
    app.include_router(count_router)
    return app


def settings_for(db, **changes) -> Settings:
    return Settings(db_path=db, app_ref=APP_REF, sync_budget_seconds=1.0, poll_seconds=0.2).with_(**changes)


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    return tmp_path_factory.mktemp("stored") / "orbeq.sqlite3"


@pytest.fixture(scope="module")
def client(db):
    with TestClient(build_app(settings_for(db)), raise_server_exceptions=False) as c:
        yield c


def post(client, body: dict, path: str = "/v1/test/count"):
    return client.post(path, json=body)


def stored(answer) -> bool:
    return answer.headers.get("x-orbeq-stored") == "true"


def test_a_repeated_request_is_answered_from_the_store(client):
    before = calls()
    first = post(client, {"x": 1, "tag": "a"})
    second = post(client, {"tag": "a", "x": 1})  # the same JSON, keys in another order
    assert first.status_code == second.status_code == 200
    assert first.headers["x-orbeq-stored"] == "false" and stored(second)
    assert second.json() == first.json() and calls() == before + 1


def test_another_request_is_computed(client):
    post(client, {"x": 2})
    before = calls()
    answer = post(client, {"x": 3})
    assert not stored(answer) and calls() == before + 1


def test_only_200_answers_are_stored(client):
    before = calls()
    for _ in range(2):
        assert post(client, {"x": 4, "fail": True}).status_code == 500
        assert (
            post(client, {"x": 4, "cost": 5}).status_code == 413
        )  # over the budget: never reaches the count
        bad = post(client, {"x": "four"})
        assert bad.status_code == 422 and bad.json()["detail"][0]["loc"] == ["body", "x"]
        assert (
            client.post(
                "/v1/test/count", content=b"{not json", headers={"content-type": "application/json"}
            ).status_code
            == 422
        )
    assert calls() == before + 2


def test_binary_answers_are_stored_with_their_media_type(client):
    before = calls()
    first = post(client, {"x": 5, "format": "png"})
    second = post(client, {"x": 5, "format": "png"})
    assert second.headers["content-type"] == first.headers["content-type"] == "image/png"
    assert second.content == first.content and first.content.startswith(b"\x89PNG") and stored(second)
    assert calls() == before + 1


def test_jobs_are_never_answered_from_the_results(client):
    submission = {"path": "/v1/test/nap", "request": {"seconds": 0, "steps": 1}}
    for _ in range(2):
        answer = client.post("/v1/jobs", json=submission)
        assert answer.status_code == 202 and "x-orbeq-stored" not in answer.headers


def test_stored_answers_are_counted_under_their_route(client):
    post(client, {"x": 6})
    post(client, {"x": 6})
    got = samples(client.get("/metrics").text)
    served = got[("orbeq_stored_answers_served_total", (("route", "/v1/test/count"),))]
    assert served >= 1
    ok = (("method", "POST"), ("route", "/v1/test/count"), ("status", "200"))
    assert got[("orbeq_http_requests_total", ok)] >= 2 * served
    assert got[("orbeq_stored_answers", ())] >= 1


def test_a_request_answered_before_gives_a_job_done_at_once(client):
    first = post(client, {"x": 7})
    before = calls()
    job = client.post("/v1/jobs", json={"path": "/v1/test/count", "request": {"x": 7}})
    assert job.status_code == 202
    assert (
        job.json()["state"] == "done" and job.json()["result"] == first.json() and job.json()["attempts"] == 0
    )
    assert calls() == before


def test_a_job_answer_serves_the_synchronous_requests_after_it(client):
    request = {"x": 8, "cost": 5}  # over the synchronous budget: 413 until a job has computed it
    assert post(client, request).status_code == 413
    job = client.post("/v1/jobs", json={"path": "/v1/test/count", "request": request}).json()
    final, _ = nap_app.wait_for(client, job["id"])
    assert final["state"] == "done"
    before = calls()
    answer = post(client, request)
    assert (
        answer.status_code == 200
        and stored(answer)
        and answer.json() == final["result"]
        and calls() == before
    )


def test_a_queued_job_finishes_from_an_answer_stored_after_it_was_submitted(tmp_path):
    db = tmp_path / "late.sqlite3"
    with TestClient(build_app(settings_for(db, run_jobs=False))) as idle:
        job = idle.post("/v1/jobs", json={"path": "/v1/test/count", "request": {"x": 9}}).json()
        assert job["state"] == "queued"
        direct = post(idle, {"x": 9}).json()
    before = calls()
    assert execute_job(job["id"], str(db), APP_REF, max_attempts=3) == "done"
    with TestClient(build_app(settings_for(db, run_jobs=False))) as idle:
        assert idle.get(f"/v1/jobs/{job['id']}").json()["result"] == direct
    assert calls() == before


def test_answers_outlive_the_server_and_belong_to_one_code_version(db, client):
    first = post(client, {"x": 10})
    before = calls()
    with TestClient(
        build_app(settings_for(db, run_jobs=False))
    ) as restarted:  # another server on the same file
        assert stored(post(restarted, {"x": 10})) and calls() == before
    changed = build_app(settings_for(db, run_jobs=False))
    changed.state.answer_version = "0.1.0+another-solver"
    with TestClient(changed) as other:
        again = post(other, {"x": 10})
    assert not stored(again) and again.json()["call"] != first.json()["call"] and calls() == before + 1


def test_store_results_off_stores_nothing(tmp_path):
    with TestClient(build_app(settings_for(tmp_path / "off.sqlite3", store_results=False))) as c:
        before = calls()
        answers = [post(c, {"x": 11}) for _ in range(2)]
        assert [a.json()["call"] for a in answers] == [before + 1, before + 2]
        assert not any("x-orbeq-stored" in a.headers for a in answers)
        job = c.post("/v1/jobs", json={"path": "/v1/test/count", "request": {"x": 11}}).json()
        assert job["state"] != "done"
    assert Settings.from_env({"ORBEQ_STORE_RESULTS": "0"}).store_results is False
    assert Settings.from_env({}).store_results is True


def test_the_code_fingerprint_sees_every_source_file(tmp_path):
    (tmp_path / "engine").mkdir()
    (tmp_path / "engine" / "solve.py").write_text("ANSWER = 1\n")
    (tmp_path / "engine" / "sub").mkdir()
    (tmp_path / "engine" / "sub" / "deep.py").write_text("X = 1\n")
    one = code_fingerprint.__wrapped__(tmp_path, ("engine",))
    (tmp_path / "engine" / "sub" / "deep.py").write_text("X = 2\n")
    two = code_fingerprint.__wrapped__(tmp_path, ("engine",))
    (tmp_path / "engine" / "notes.txt").write_text("not code")
    assert one != two == code_fingerprint.__wrapped__(tmp_path, ("engine",))


def test_answers_over_the_size_limit_are_served_but_not_stored(client, monkeypatch):
    monkeypatch.setattr(client.app.state.store, "answer_limit_bytes", 100)
    before = calls()
    answers = [post(client, {"x": 12, "format": "png"}) for _ in range(2)]  # 270 bytes each
    assert [a.status_code for a in answers] == [200, 200] and answers[0].content == answers[1].content
    assert not any(stored(a) for a in answers) and calls() == before + 2


def test_concurrent_identical_requests_all_get_an_answer_and_one_is_kept(client, db):
    import sqlite3
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(8) as pool:
        answers = list(pool.map(lambda _: post(client, {"x": 13, "tag": "race"}), range(16)))
    assert {a.status_code for a in answers} == {200} and {a.json()["x"] for a in answers} == {13}
    first = next(a for a in answers if not stored(a))
    again = post(client, {"x": 13, "tag": "race"})
    assert stored(again)
    with sqlite3.connect(db) as conn:
        rows = conn.execute("SELECT body FROM results WHERE path = '/v1/test/count'").fetchall()
    assert sum(b'"tag":"race"' in bytes(r[0]) for r in rows) == 1  # the first answer stored stays
    assert again.json() in [a.json() for a in answers if not stored(a)] and first.json()["x"] == 13

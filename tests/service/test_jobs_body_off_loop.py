"""POST /v1/jobs reads its body off the event loop (issue 14): parsed and validated in the thread pool, answered as
FastAPI would answer it, and a stream of 1 MiB bodies of deep JSON leaves /healthz answering at once."""

from __future__ import annotations

import json
import threading
import time

import httpx
import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from servers import running_server, server_env

import service.routes.jobs as jobs_route
from schemas.jobs import JobSubmission
from service.app import create_app
from service.errors import install_error_handlers
from service.settings import Settings


def deep_body(size: int = 1 << 20) -> bytes:
    """Valid JSON of about `size` bytes, nested 900 deep (Python's parser stops near 1000): slow to parse."""
    nest = b"[" * 900 + b"1" + b"]" * 900
    head, tail = b'{"path": "/v1/two-body/equilibria", "request": {"x": [', b"]}}"
    count = (size - len(head) - len(tail)) // (len(nest) + 1)
    body = head + b",".join([nest] * count) + tail
    assert len(body) <= size
    json.loads(body)
    return body


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    db = tmp_path_factory.mktemp("jobs-body") / "orbeq.sqlite3"
    return create_app(Settings.from_env().with_(db_path=db, run_jobs=False, store_results=False))


@pytest.fixture(scope="module")
def client(app):
    with TestClient(app, raise_server_exceptions=False) as c:
        yield c


def reference_app() -> FastAPI:
    """FastAPI's own reading of a JobSubmission body, on the event loop, with the service's error answers."""
    ref = FastAPI()
    install_error_handlers(ref)

    @ref.post("/v1/jobs")
    def submit(submission: JobSubmission) -> dict:
        return {"ok": True}

    return ref


def test_the_body_is_parsed_in_a_worker_thread(client, monkeypatch):
    threads: list[str] = []
    real = jobs_route.parse_submission

    def spy(body: bytes):
        threads.append(threading.current_thread().name)
        return real(body)

    monkeypatch.setattr(jobs_route, "parse_submission", spy)
    answer = client.post("/v1/jobs", content=deep_body(4096), headers={"content-type": "application/json"})
    assert answer.status_code == 422, answer.text
    assert answer.json()["detail"][0]["loc"][:3] == ["body", "request", "x"]
    assert threads and all(name != threading.main_thread().name for name in threads), threads
    loop_thread = []

    async def where() -> None:  # the TestClient's event loop runs in its portal thread
        loop_thread.append(threading.current_thread().name)

    client.portal.call(where)
    assert loop_thread[0] not in threads


BODIES = st.one_of(
    st.binary(max_size=40),
    st.recursive(
        st.none() | st.booleans() | st.integers() | st.text(max_size=8),
        lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner, max_size=3),
        max_leaves=8,
    ).map(lambda v: json.dumps(v).encode()),
    st.fixed_dictionaries(
        {
            "path": st.sampled_from(["/v1/x", "bad", "/v1/two-body/equilibria", 3]),
            "request": st.just({"A": 1}),
        },
        optional={"extra": st.integers()},
    ).map(lambda v: json.dumps(v).encode()),
)
CONTENT_TYPES = st.sampled_from(["application/json", "application/merge-patch+json", "text/plain", None])


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(body=BODIES, content_type=CONTENT_TYPES)
def test_bad_bodies_are_answered_as_fastapi_answers_them(client, body, content_type):
    """Every JSON body the submission model refuses gets FastAPI's own status and error locations, types and
    messages; a body not declared JSON is 415, as on every POST."""
    headers = {"content-type": content_type} if content_type else {}
    ours = client.post("/v1/jobs", content=body, headers=headers)
    if body and content_type in ("text/plain", None):  # one rule for every POST (service.media): 415, not 422
        assert ours.status_code == 415 and "Content-Type: application/json" in ours.json()["detail"]
        return
    with TestClient(reference_app()) as ref_client:
        theirs = ref_client.post("/v1/jobs", content=body, headers=headers)
    if theirs.status_code == 200:  # the submission model accepts it: our route goes on to check the path
        assert ours.status_code in (202, 413, 422, 429), ours.text
        return
    assert (ours.status_code, ours.json()) == (theirs.status_code, theirs.json())


def test_too_deep_json_is_a_400_and_an_empty_body_a_422(client):
    answer = client.post(
        "/v1/jobs", content=b"[" * 5000 + b"]" * 5000, headers={"content-type": "application/json"}
    )
    assert answer.status_code == 400, answer.text
    answer = client.post("/v1/jobs", content=b"", headers={"content-type": "application/json"})
    assert answer.status_code == 422 and answer.json()["detail"][0]["type"] == "missing"


@pytest.mark.slow
@pytest.mark.timeout(180)
def test_deep_megabyte_job_bodies_leave_healthz_answering(tmp_path):
    """Three clients post 1 MiB bodies of deep JSON to /v1/jobs for 8 s; /healthz stays within 0.5 s throughout.

    Parsed on the event loop, each such body stalled every other request for about half a second."""
    body = deep_body()
    env = server_env(tmp_path / "orbeq.sqlite3", ORBEQ_RUN_JOBS="0")
    with running_server(env, tmp_path / "server.log") as (_proc, url):
        stop = threading.Event()
        answers: list[int] = []

        def post_loop() -> None:
            with httpx.Client(timeout=60) as http:
                while not stop.is_set():
                    r = http.post(
                        url + "/v1/jobs", content=body, headers={"content-type": "application/json"}
                    )
                    answers.append(r.status_code)

        posters = [threading.Thread(target=post_loop) for _ in range(3)]
        for t in posters:
            t.start()
        worst, deadline = 0.0, time.monotonic() + 8
        try:
            time.sleep(0.5)
            while time.monotonic() < deadline:
                start = time.perf_counter()
                assert httpx.get(url + "/healthz", timeout=10).status_code == 200
                worst = max(worst, time.perf_counter() - start)
                time.sleep(0.1)
        finally:
            stop.set()
            for t in posters:
                t.join(60)
        assert len(answers) >= 6 and set(answers) == {422}, answers
        assert worst < 0.5, f"/healthz took {worst:.2f} s while deep bodies were posted"

"""/healthz and Prometheus /metrics: request counts and latencies by route template, the job queue."""

from __future__ import annotations

from fastapi.testclient import TestClient
from metrics_text import samples
from nap_app import APP_REF, build_app, wait_for

from service.settings import Settings


def test_metrics_count_requests_latencies_and_jobs(tmp_path):
    settings = Settings(db_path=tmp_path / "m.sqlite3", app_ref=APP_REF, poll_seconds=0.2)
    with TestClient(build_app(settings)) as client:
        assert client.get("/healthz").status_code == 200
        for _ in range(3):
            client.get("/v1/jobs/nope")
        job = client.post(
            "/v1/jobs", json={"path": "/v1/test/nap", "request": {"seconds": 0, "steps": 1}}
        ).json()
        wait_for(client, job["id"])
        client.get("/no/such/page")
        answer = client.get("/metrics")
    assert answer.status_code == 200 and answer.headers["content-type"].startswith("text/plain")
    got = samples(answer.text)
    route = (("method", "GET"), ("route", "/v1/jobs/{job_id}"), ("status", "404"))
    assert got[("orbeq_http_requests_total", route)] == 3
    assert (
        got[("orbeq_http_requests_total", (("method", "GET"), ("route", "/healthz"), ("status", "200")))] == 1
    )
    assert (
        got[("orbeq_http_requests_total", (("method", "GET"), ("route", "unmatched"), ("status", "404")))]
        == 1
    )
    assert (
        got[("orbeq_http_request_duration_seconds_count", (("method", "POST"), ("route", "/v1/jobs")))] == 1
    )
    assert got[("orbeq_jobs", (("state", "done"),))] == 1
    assert got[("orbeq_jobs", (("state", "queued"),))] == 0
    assert ("orbeq_jobs_dispatched", ()) in got


def test_each_app_has_its_own_registry(tmp_path):
    one = TestClient(build_app(Settings(db_path=tmp_path / "a.sqlite3", run_jobs=False)))
    two = TestClient(build_app(Settings(db_path=tmp_path / "b.sqlite3", run_jobs=False)))
    one.get("/healthz")
    key = ("orbeq_http_requests_total", (("method", "GET"), ("route", "/healthz"), ("status", "200")))
    assert samples(two.get("/metrics").text).get(key) is None
    assert two.get("/healthz").json()["jobs"]["runner"] == "disabled"

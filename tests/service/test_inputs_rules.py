"""Inputs (issue 29, item 5 of "What to build"): one content-type rule for every POST, rationals in ASCII digits only,
and a stored answer only for a request that would be accepted fresh.

Before: a stored answer was served whatever the content type while a fresh one got 422; a missing content type was
accepted on model routes and refused on /v1/jobs; "١٧/١٠", full-width digits and "1_7/10" were read as 17/10 (and
so served the stored answer of "17/10").
"""

from __future__ import annotations

import nap_app
import pytest
from fastapi import APIRouter
from fastapi.testclient import TestClient
from pydantic import BaseModel, ConfigDict

from schemas.exact import Exact, parse_exact
from service.settings import Settings

ECHO = "/v1/test/exact"
NOT_ASCII = ["١٧/١٠", "１７/１０", "1_7/10", "17/1\u00a00", "\u200917/10"]


class Echo(BaseModel):
    model_config = ConfigDict(extra="forbid")
    q: Exact


echo_router = APIRouter(tags=["test only"])


@echo_router.post(ECHO)
def echo(body: Echo) -> dict:
    """The exact value read."""
    return {"q": str(body.q)}


def build_app(settings: Settings | None = None):
    app = nap_app.build_app(settings)
    app.include_router(echo_router)
    return app


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("inputs") / "orbeq.sqlite3"
    settings = Settings(db_path=db, app_ref=f"{__name__}:build_app", run_jobs=False, calibrate=False)
    with TestClient(build_app(settings), raise_server_exceptions=False) as c:
        yield c


def post(client, path: str, body: bytes, content_type: str | None):
    """POST raw bytes with `content_type` (None: no Content-Type header at all)."""
    headers = {"content-type": content_type} if content_type is not None else {}
    return client.post(path, content=body, headers=headers)


@pytest.mark.parametrize("content_type", [None, "text/plain", "application/x-www-form-urlencoded"])
@pytest.mark.parametrize(
    "path, body",
    [(ECHO, b'{"q": "1/3"}'), ("/v1/jobs", b'{"path": "/v1/test/exact", "request": {"q": "1/3"}}')],
)
def test_a_body_not_declared_json_is_415_on_every_post(client, path, body, content_type):
    answer = post(client, path, body, content_type)
    assert answer.status_code == 415, answer.text
    assert "Content-Type: application/json" in answer.json()["detail"]


def test_json_content_types_are_accepted_on_every_post(client):
    for content_type in ("application/json", "application/json; charset=utf-8", "application/ld+json"):
        assert post(client, ECHO, b'{"q": "2/6"}', content_type).json() == {"q": "1/3"}
        job = post(client, "/v1/jobs", b'{"path": "/v1/test/exact", "request": {"q": 1}}', content_type)
        assert job.status_code == 202, job.text
    cancelled = client.post(f"/v1/jobs/{job.json()['id']}/cancel")  # no body: no content type needed
    assert cancelled.status_code == 200


def test_a_stored_answer_is_served_only_to_a_request_accepted_fresh(client):
    first = post(client, ECHO, b'{"q": "17/10"}', "application/json")
    assert first.status_code == 200 and first.headers["x-orbeq-stored"] == "false"
    again = post(client, ECHO, b'{"q": "17/10"}', "application/json")
    assert again.headers["x-orbeq-stored"] == "true"
    for content_type in (None, "text/plain"):
        assert post(client, ECHO, b'{"q": "17/10"}', content_type).status_code == 415
    for spelling in NOT_ASCII:
        refused = client.post(ECHO, json={"q": spelling})
        assert refused.status_code == 422, (spelling, refused.text)
        assert "ASCII digits" in refused.text and "x-orbeq-stored" not in refused.headers


@pytest.mark.parametrize("text", NOT_ASCII)
def test_rationals_are_read_in_ascii_digits_only(text):
    with pytest.raises(ValueError, match="ASCII digits 0-9"):
        parse_exact(text)


@pytest.mark.parametrize("text, value", [(" 17/10 ", "17/10"), ("\t-0.25\n", "-1/4"), ("1e3", "1000")])
def test_ascii_rationals_read_as_before(text, value):
    assert str(parse_exact(text)) == value


def test_a_job_of_a_non_ascii_rational_is_refused_at_submit(client):
    answer = client.post("/v1/jobs", json={"path": ECHO, "request": {"q": "１７/１０"}})
    assert answer.status_code == 422 and "ASCII digits" in answer.text

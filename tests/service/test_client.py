"""orbeq.client against a real `orbeq serve` process: answers, exact rationals, errors, 413 -> job, 202 + Location.

Two servers: one with the default synchronous budget, one whose budget (1 ms) sends every chart to a job. The
second runs this module's `build_app`, the application plus a test-only route that answers 202 with a job's URL
in `Location` (what the service will do with a request that runs past its budget), so the client's following of
it is tested before the service does it.
"""

from __future__ import annotations

import ast
import io
import os
import re
import textwrap
import time
from contextlib import contextmanager, redirect_stdout
from fractions import Fraction
from pathlib import Path

import httpx
import pytest
from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse
from hypothesis import given
from hypothesis import strategies as st
from servers import free_port, running_server

import orbeq.client as client_module
from orbeq.client import Client, JobCancelled, OrbeqError, body, exact, fraction, sweep

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
APP_REF = "test_client:build_app"
CHART = {"e_max": "0.3", "e_points": 8, "alpha_points": 8, "steps": 64, "resonance_curves": False}
"""A chart of a fraction of a second: over a 1 ms budget it is answered 413, as a job it runs."""

deferred = APIRouter()


@deferred.post("/test/deferred", include_in_schema=False)
def defer(payload: dict, request: Request) -> JSONResponse:
    """Test only: submit `payload` (path, request) as a job and answer 202 with the job's URL in Location."""
    base = str(request.base_url).rstrip("/")
    job = httpx.post(base + "/v1/jobs", json=payload, timeout=30).json()
    return JSONResponse(status_code=202, content=job, headers={"Location": f"/v1/jobs/{job['id']}"})


def build_app():
    """The service as `orbeq serve` runs it, plus the test-only 202 route (ORBEQ_APP=test_client:build_app)."""
    from service.app import create_app

    app = create_app()
    app.include_router(deferred)
    return app


@contextmanager
def server(tmp: Path, **env_extra: str):
    """`python -m service.cli serve` on a free port with its own SQLite file; yields its URL; always stopped."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORBEQ_")}
    env.update(
        ORBEQ_DB=str(tmp / "orbeq.sqlite3"),
        ORBEQ_APP=APP_REF,
        PYTHONPATH=os.pathsep.join([str(HERE), str(HERE.parent), str(REPO)]),
    )
    env.update(env_extra)
    with running_server(env, tmp / "server.log", timeout=90, cwd=REPO) as (_, url):
        yield url


@pytest.fixture(scope="module")
def url(tmp_path_factory):
    with server(tmp_path_factory.mktemp("client-server")) as u:
        yield u


@pytest.fixture(scope="module")
def jobs_url(tmp_path_factory):
    """A server whose synchronous budget is 1 ms: every chart must go through a job."""
    with server(tmp_path_factory.mktemp("client-jobs"), ORBEQ_SYNC_BUDGET="0.001") as u:
        yield u


def docstring_example() -> str:
    """The five-line example of orbeq.client's docstring (the indented block after 'five lines:')."""
    doc = ast.get_docstring(ast.parse(Path(client_module.__file__).read_text()))
    block = doc.split("five lines:", 1)[1].split("\n\n", 2)[1]
    return "\n".join(line[4:] for line in block.splitlines())


def test_the_five_line_example_runs_and_the_readme_shows_it(url):
    code = docstring_example()
    assert len([line for line in code.splitlines() if line.strip()]) == 5, code
    readme = (REPO / "README.md").read_text()
    assert textwrap.indent(code, "    ") in readme, "README.md must show the docstring's example"
    out = io.StringIO()
    start = time.perf_counter()
    with redirect_stdout(out):
        exec(compile(code.replace("http://127.0.0.1:8000", url), "example", "exec"), {})
    seconds = time.perf_counter() - start
    printed = out.getvalue()
    direct = httpx.post(
        url + "/v1/two-body/equilibria",
        json={"body1": body(100, 30, 40, 50, 1), "body2": body(10, 2, 12, 13, -2)},
        timeout=120,
    ).json()
    stable = [e for e in direct["equilibria"] if e["stability"]["verdict"] == "stable"]
    assert printed.startswith(f"{direct['count']} equilibria, {len(stable)} stable"), printed
    print(f"five-line example: {seconds:.2f} s")


def test_post_returns_the_parsed_answer_of_any_endpoint(url):
    with Client(url, progress=False) as orbeq:
        answer = orbeq.rigid_body_equilibria(30, 40, 50)
        raw = httpx.post(
            url + "/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": 50}}
        ).json()
        assert {k: v for k, v in answer.items() if k != "seconds"} == {
            k: v for k, v in raw.items() if k != "seconds"
        }
        assert answer["count"] == 24
        svg = orbeq.rigid_body_figure(30, 40, 50, which="stable")
        assert isinstance(svg, str) and "<svg" in svg
        png = orbeq.atlas_figure(
            "rigid-body", [sweep("B", 25, 55, 3)], {"A": 30, "C": 50}, refine=0, format="png"
        )
        assert isinstance(png, bytes) and png[:4] == b"\x89PNG"
        csv = orbeq.atlas_csv("rigid-body", [sweep("B", 25, 55, 3)], {"A": 30, "C": 50}, refine=0)
        assert isinstance(csv, str) and csv.splitlines()[0].startswith("B")
        health = orbeq.get("/healthz")
        assert health["status"] == "ok"


def test_exact_rationals_go_in_and_come_out_exactly(url):
    m1, m2, n1, n2 = Fraction(3, 10), Fraction(-7, 10), Fraction(1, 2), Fraction(17, 10)
    with Client(url, progress=False) as orbeq:
        answer = orbeq.two_body_equilibria(
            dimensionless={"m1": m1, "m2": m2, "n1": n1, "n2": n2, "coupling_sign": 1}
        )
        assert fraction(answer["parameters"]["m"]) == [m1, m2]
        assert fraction(answer["parameters"]["n"]) == [n1, n2]
        assert answer["count"] == 480
        third = Fraction(1, 3)  # not a finite decimal: only a "p/q" string carries it exactly
        point = orbeq.precession_stability(alpha=1 + third, eccentricity=third / 10)
        assert fraction(point["alpha"]) == Fraction(4, 3) and fraction(point["eccentricity"]) == Fraction(
            1, 30
        )


def test_errors_raise_with_the_status_and_the_servers_message(url):
    with Client(url, progress=False) as orbeq:
        with pytest.raises(OrbeqError) as refused:
            orbeq.rigid_body_equilibria(30, 40, 100)  # C > A + B
        assert refused.value.status == 422
        assert "triangle" in refused.value.message
        with pytest.raises(OrbeqError) as unknown:
            orbeq.job("0" * 32)
        assert unknown.value.status == 404
        with pytest.raises(ValueError):
            orbeq.two_body_equilibria(body(1, 1, 1, 1, 1), body(1, 1, 1, 1, 1), dimensionless={"m1": 1})
    with pytest.raises(OrbeqError) as down:
        Client(f"http://127.0.0.1:{free_port()}", progress=False).get("/healthz")
    assert down.value.status is None and "cannot reach" in down.value.message


def test_over_the_budget_the_client_runs_a_job_and_draws_its_progress(jobs_url, capsys):
    refused = httpx.post(jobs_url + "/v1/cylindrical-precession/chart", json=CHART, timeout=30)
    assert refused.status_code == 413 and refused.json()["use"] == "/v1/jobs"
    with Client(jobs_url, progress=True, poll=0.1) as orbeq:
        chart = orbeq.precession_chart(**CHART)
        assert len(chart["stable"]) == 8 and len(chart["stable"][0]) == 8
        job = orbeq.submit(
            "/v1/cylindrical-precession/chart", CHART
        )  # the same request is the same job, done
        assert job["state"] == "done"
        assert orbeq.job(job["id"])["result"] == chart
    bar = capsys.readouterr().err
    assert f"job {job['id'][:8]}" in bar and "100%" in bar, bar


def test_a_job_result_that_is_not_json_comes_back_as_the_synchronous_answer_would(jobs_url):
    with Client(jobs_url, progress=False, poll=0.1) as orbeq:
        svg = orbeq.precession_chart(**CHART, format="svg")
        assert isinstance(svg, str) and "<svg" in svg
        png = orbeq.precession_chart(**CHART, format="png")
        assert isinstance(png, bytes) and png[:4] == b"\x89PNG"


def test_a_202_with_location_is_followed_to_the_jobs_result(jobs_url):
    request = {"alpha": "1", "eccentricity": "1/10"}
    with Client(jobs_url, progress=False, poll=0.1) as orbeq:
        answer = orbeq.post(
            "/test/deferred", {"path": "/v1/cylindrical-precession/stability", "request": request}
        )
        direct = orbeq.precession_stability(alpha="1", eccentricity="1/10")
    assert answer["first_approximation"] == direct["first_approximation"]
    assert fraction(answer["eccentricity"]) == Fraction(1, 10)


def test_a_cancelled_job_raises(jobs_url):
    long_chart = {**CHART, "e_points": 400, "alpha_points": 400, "steps": 1024}
    with Client(jobs_url, progress=False, poll=0.1) as orbeq:
        job = orbeq.submit("/v1/cylindrical-precession/chart", long_chart)
        cancelled = orbeq.cancel(job["id"])
        assert cancelled["state"] == "cancelled"
        with pytest.raises(JobCancelled) as stopped:
            orbeq.wait(f"{jobs_url}/v1/jobs/{job['id']}")  # an absolute URL works as well as an id
        assert stopped.value.job["id"] == job["id"]


def test_the_readme_points_at_examples_and_the_client():
    readme = (REPO / "README.md").read_text()
    assert "from orbeq.client import Client" in readme
    for name in re.findall(r"examples/([\w.-]+\.json)", readme):
        assert (REPO / "examples" / name).is_file(), name


rationals = st.fractions(max_denominator=10**12)


@given(st.recursive(rationals | st.integers() | st.text(max_size=5), lambda c: st.lists(c, max_size=3)))
def test_exact_and_fraction_are_inverse_on_rationals(value):
    """A Fraction goes out as its "p/q" string and comes back equal; other values go out unchanged."""
    sent = exact(value)

    def check(original, wire):
        if isinstance(original, Fraction):
            assert isinstance(wire, str) and fraction(wire) == original
        elif isinstance(original, list):
            assert len(wire) == len(original)
            for o, w in zip(original, wire):
                check(o, w)
        else:
            assert wire == original

    check(value, sent)

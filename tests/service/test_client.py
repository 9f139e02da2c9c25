"""orbeq.client against a real `orbeq serve` process: answers, exact rationals, errors, 413 -> job, 202 + Location.

Two servers: one with the default synchronous budget, one whose budget (1 ms) sends every chart to a job. The
second runs this module's `build_app`, the application plus a test-only route that answers 202 with a job's URL
in `Location` (what the service will do with a request that runs past its budget), so the client's following of
it is tested before the service does it.
"""

from __future__ import annotations

import ast
import io
import json
import os
import re
import sys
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
from processes import run_with_stderr
from servers import free_port, running_server

import orbeq.client as client_module
from orbeq.client import (
    Client,
    JobCancelled,
    OrbeqError,
    body,
    box,
    chain_body,
    cylinder,
    exact,
    fraction,
    middle_body,
    sweep,
)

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


# --- every request field on the typed helpers (issue 30) ----------------------------------------------------

SATELLITE = body(100, 30, 40, 50, hinge=1, shape=box(3, 2, 2))
BOOM = body(10, 2, 12, 13, hinge=-2, shape=cylinder("1/5", 4, "x"))
ROD = {"A": 0, "B": 1, "C": 1}
CHAIN = [
    chain_body(1, inertia=(1, 2, 2), next=[1, 0, 0], shape=box(2, "1/2", "1/2")),
    chain_body(1, inertia_tensor=[[1, 0, 0], [0, 2, 0], [0, 0, 2]], prev=[-1, 0, 0]),
]
DRAWING = {"columns": 3, "merge": False, "max_panels": 12, "families": False}
TWO_BODY_SWEEP = [sweep("m1", "17/10", "23/10", 2)]


def every_helper_call(orbeq: Client) -> None:
    """Each typed helper called with every argument it has (some twice: fields one request cannot hold together)."""
    orbeq.rigid_body_equilibria(30, 40, 50, select="stable")
    orbeq.two_body_equilibria(SATELLITE, BOOM, select="not-unstable", feasible_only=True)
    orbeq.two_body_equilibria(dimensionless={"m1": "3/10", "m2": "-7/10", "n1": "1/2", "n2": "17/10"})
    ends = (body(1, **ROD, hinge=1), body(1, **ROD, hinge=-1))
    orbeq.three_body_planar_equilibria(*ends, middle_body(1, **ROD, hinges=[-1, 1]), select="stable")
    orbeq.chain_equilibria(CHAIN, planar=True, select="stable", feasible_only=True)
    orbeq.precession_stability(alpha="4/3", eccentricity="1/10", beta=-1)
    orbeq.precession_chart(
        e_min=0,
        e_max="3/10",
        alpha_min="4/5",
        alpha_max=2,
        beta=-1,
        e_points=8,
        alpha_points=8,
        steps=64,
        format="svg",
        resonance_curves=False,
    )
    physical = {"body1": body(100, 30, 40, 50, hinge=1), "body2": body(10, 2, 12, 13, hinge=-2)}
    for helper, extra in (
        (orbeq.atlas, {}),
        (orbeq.atlas_csv, {}),
        (orbeq.atlas_figure, {"format": "png", "show": "stable"}),
    ):
        fixed = {"m2": "1/2", "n1": "1/3", "n2": "5/7"}
        helper(
            "two-body", TWO_BODY_SWEEP, fixed, coupling_sign=-1, refine=0, margins=True, probe=False, **extra
        )
        helper("two-body", [sweep("body2.hinge", -3, -1, 3)], base=physical)
        helper("chain", [sweep("bodies[1].mass", "1/2", 3, 3)], chain={"bodies": CHAIN})
    orbeq.rigid_body_figure(30, 40, 50, select="all", which="stable", **DRAWING)
    orbeq.two_body_figure(SATELLITE, BOOM, select="all", feasible_only=False, which="all", **DRAWING)
    orbeq.two_body_figure(dimensionless={"m1": "3/10", "m2": "-7/10", "n1": "1/2", "n2": "17/10"})
    orbeq.three_body_planar_figure(
        *ends, middle_body(1, **ROD, hinges=[-1, 1]), select="all", columns=2, merge=False, families=False
    )
    orbeq.chain_figure(CHAIN, planar=True, select="all", feasible_only=True, which="all", **DRAWING)


def _aliases(model) -> set[str]:
    return {field.alias or name for name, field in model.model_fields.items()}


def test_every_request_field_is_an_argument_of_its_typed_helper(tmp_path):
    """The bodies the helpers send, read by each route's own request model: every field of it is sent by some
    call, and every body validates. A field added to a request model and not to its helper fails here."""
    from service.app import create_app
    from service.jobs.introspection import body_model, find_post_route
    from service.settings import Settings

    sent: list[tuple[str, dict]] = []

    def answer(request: httpx.Request) -> httpx.Response:
        sent.append((request.url.path, json.loads(request.content)))
        return httpx.Response(200, json={})

    orbeq = Client("http://orbeq.test", progress=False)
    orbeq._http = httpx.Client(base_url="http://orbeq.test", transport=httpx.MockTransport(answer))
    every_helper_call(orbeq)
    app = create_app(Settings(db_path=tmp_path / "unused.sqlite3", calibrate=False))
    fields: dict[str, set[str]] = {}
    for path, request in sent:
        route = find_post_route(app, path)
        assert route is not None, path
        model = body_model(route)
        model.model_validate(request)  # a body the service takes
        fields.setdefault(path, set()).update(request)
        assert set(request) <= _aliases(model), (path, set(request) - _aliases(model))
    helpers = {
        "/v1/rigid-body/equilibria",
        "/v1/two-body/equilibria",
        "/v1/three-body-planar/equilibria",
        "/v1/chain/equilibria",
        "/v1/cylindrical-precession/stability",
        "/v1/cylindrical-precession/chart",
        "/v1/atlas",
        "/v1/atlas/csv",
        "/v1/atlas/figure",
        "/v1/rigid-body/figure",
        "/v1/two-body/figure",
        "/v1/three-body-planar/figure",
        "/v1/chain/figure",
    }
    assert set(fields) == helpers
    for path in helpers:
        missing = _aliases(body_model(find_post_route(app, path))) - fields[path]
        assert not missing, f"{path}: no helper argument sends {sorted(missing)}"
    # the nested parts: a chain body's fields and a two-body body's shape, from chain_body() and body()
    from schemas.chain import ChainBodyIn
    from schemas.two_body import TwoBodyBodyIn

    chain_fields = set().union(*(b.keys() for _, r in sent if "bodies" in r for b in r["bodies"]))
    assert chain_fields == _aliases(ChainBodyIn)
    assert set(SATELLITE) == _aliases(TwoBodyBodyIn)


def test_an_argument_left_out_is_not_sent_and_the_services_default_applies(url):
    with Client(url, progress=False) as orbeq:
        answer = orbeq.two_body_equilibria(
            body(100, 30, 40, 50, hinge=1), body(10, 2, 12, 13, hinge=-2), select="stable", feasible_only=True
        )
        everything = orbeq.two_body_equilibria(body(100, 30, 40, 50, hinge=1), body(10, 2, 12, 13, hinge=-2))
    assert answer["select"] == "stable" and answer["feasibility"]["feasible_only"] is True
    assert everything["select"] == "all" and everything["feasibility"]["feasible_only"] is False
    assert answer["count"] == everything["count"]  # only the list shrinks
    listed = [
        e for e in everything["equilibria"] if e["stability"]["verdict"] == "stable" and e["feasible"] is True
    ]
    assert answer["listed"] == len(listed) == len(answer["equilibria"])


def test_a_shape_given_to_body_is_the_one_the_feasibility_test_uses(url):
    with Client(url, progress=False) as orbeq:
        answer = orbeq.two_body_equilibria(
            body(100, 30, 40, 50, hinge=1, shape=box("1/2", "1/2", "1/2")),
            body(10, 2, 12, 13, hinge=-2, shape=cylinder("1/10", 1, "x")),
            select="stable",
        )
    shapes = answer["feasibility"]["shapes"]
    assert [s["kind"] for s in shapes] == ["box", "cylinder"]
    assert shapes[0]["box"] == [0.5, 0.5, 0.5] and shapes[1]["cylinder"]["axis"] == "x"


# --- chain_equilibria: 413 and 202 like the other helpers, and a job's progress on a terminal ------------------

GENERAL_CHAIN = [
    chain_body(3, inertia_tensor=[[4, "1/3", 0], ["1/3", 5, "1/5"], [0, "1/5", 6]], next=[1, "1/3", "1/5"]),
    chain_body(2, inertia=(2, 3, 4), prev=[-1, "1/7", "2/9"]),
]
"""Two spatial bodies in general position (hinge points off the axes, products of inertia): the homotopy engine,
about a second of solving, far past a 0.05 s wait."""


@pytest.fixture(scope="module")
def handoff_url(tmp_path_factory):
    """A server that waits 0.05 s for a synchronous answer before it hands the running solve to a job (202)."""
    with server(
        tmp_path_factory.mktemp("client-handoff"), ORBEQ_SYNC_SECONDS="0.05", ORBEQ_SYNC_BUDGET="100"
    ) as u:
        yield u


def _without_seconds(answer: dict) -> dict:
    return {k: v for k, v in answer.items() if k != "seconds"}


def _exchanges(orbeq: Client) -> list[tuple[str, str, int]]:
    """(method, path, status) of every exchange the client makes from now on."""
    seen: list[tuple[str, str, int]] = []
    orbeq._http.event_hooks["response"].append(
        lambda response: seen.append(
            (response.request.method, response.request.url.path, response.status_code)
        )
    )
    return seen


def test_chain_equilibria_over_the_budget_runs_as_a_job(jobs_url, url, capsys):
    request = {"bodies": CHAIN, "planar": True}
    with Client(jobs_url, progress=True, poll=0.1) as orbeq:
        seen = _exchanges(orbeq)
        answer = orbeq.chain_equilibria(CHAIN, planar=True)
    assert seen[0] == ("POST", "/v1/chain/equilibria", 413)
    assert ("POST", "/v1/jobs", 202) in seen
    direct = httpx.post(url + "/v1/chain/equilibria", json=exact(request), timeout=120).json()
    assert _without_seconds(answer) == _without_seconds(direct)
    assert answer["count"] == 16
    assert "job " in capsys.readouterr().err  # progress=True: the bar, whatever stderr is


def test_chain_equilibria_follows_a_202_to_the_jobs_result(handoff_url):
    with Client(handoff_url, progress=False, poll=0.1) as orbeq:
        seen = _exchanges(orbeq)
        answer = orbeq.chain_equilibria(GENERAL_CHAIN)
        again = orbeq.chain_equilibria(GENERAL_CHAIN)  # now stored: answered at once
    assert seen[0] == ("POST", "/v1/chain/equilibria", 202), seen
    assert any(method == "GET" and path.startswith("/v1/jobs/") for method, path, _ in seen)
    assert seen[-1] == ("POST", "/v1/chain/equilibria", 200)
    assert answer["bodies"] == 2 and answer["planar"] is False and answer["complex_count"] > 0
    assert _without_seconds(again) == _without_seconds(answer)


WAITING_SCRIPT = """
import sys
from orbeq.client import Client
with Client(sys.argv[1], poll=0.1) as orbeq:
    answer = orbeq.chain_equilibria(
        [{"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "next": [1, 0, 0]},
         {"mass": 2, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-1, 0, 0]}],
        planar=True,
    )
print(answer["count"])
"""


def _run_script(url: str, stderr: str, tmp: Path) -> tuple[int, str, str]:
    """Run WAITING_SCRIPT against `url` with progress left to the client (None): stderr to a file or a terminal."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORBEQ_")}
    env["PYTHONPATH"] = str(REPO)
    return run_with_stderr([sys.executable, "-c", WAITING_SCRIPT, url], env, stderr)


def test_a_waiting_client_shows_the_jobs_progress_on_a_terminal_only(jobs_url, tmp_path):
    """Client(progress=None), the default: over the budget the chain becomes a job, and while it is waited for a
    bar with the job's id, percentage and state is drawn on a terminal's stderr; into a file nothing is written."""
    rc, out, err = _run_script(jobs_url, "terminal", tmp_path)
    assert rc == 0 and out.strip() == "16", err
    assert re.search(r"job [0-9a-f]{8}: +\d+%\|", err) and "100%" in err and "done" in err, repr(err)
    rc, out, err = _run_script(jobs_url, "file", tmp_path)
    assert rc == 0 and out.strip() == "16"
    assert err == ""

"""The floor of an answer (issue 29, item 7): every route is built in the server at start-up, before it forks a
child per request, so that no request's child builds them again; building them computes nothing and opens no store.
"""

from __future__ import annotations

import sys
from pathlib import Path

import fastapi.routing
import pytest
from fastapi.testclient import TestClient

import service.app
from service import isolation
from service.app import create_app, warm_routes
from service.child_request import answer_in_child
from service.isolation import run_isolated
from service.progress import no_computing
from service.settings import Settings

REPO = Path(__file__).resolve().parents[2]
PATH = "/v1/two-body/equilibria"

BUILT_BY_A_MATCH = ("create_model_field", "get_dependant")
"""What FastAPI calls when it builds a route (its body and response fields, its dependencies), in every version."""


def settings(tmp_path: Path) -> Settings:
    """No jobs and no calibration: starting the application touches nothing but its routes."""
    return Settings(db_path=tmp_path / "orbeq.sqlite3", run_jobs=False, calibrate=False)


def included_routers(app) -> list:
    """The included routers whose routes FastAPI builds on their first match (none in a FastAPI that builds them
    when they are included)."""
    return [
        r for r in app.router.routes if hasattr(r, "original_router") and hasattr(r, "_effective_candidates")
    ]


def routes_built_in_a_child(app) -> tuple[int, int]:
    """In a child forked now, as a request's child is: the status of a two-body request that its model refuses
    (422: nothing is solved) answered in process, and how many times FastAPI built a route part meanwhile."""

    def child() -> tuple[int, int]:
        calls = [0]
        for name in BUILT_BY_A_MATCH:
            real = getattr(fastapi.routing, name)

            def counted(*args, _real=real, **kwargs):
                calls[0] += 1
                return _real(*args, **kwargs)

            setattr(fastapi.routing, name, counted)
        status, _, _ = answer_in_child(app, PATH, b"{}", "application/json")
        return status, calls[0]

    return run_isolated(child, seconds=120.0, purpose="test")


def test_the_routes_are_built_before_any_request(tmp_path):
    """After start-up every included router's routes are built and FastAPI knows every endpoint's source: a request's
    child builds nothing (FastAPI's state this relies on)."""
    app = create_app(settings(tmp_path))
    routers = included_routers(app)
    if not routers:
        pytest.skip("this FastAPI builds each route when it is included")
    assert all(r._effective_candidates_version is None for r in routers)  # nothing built when the app is made
    with TestClient(app):
        for r in routers:
            assert r._effective_candidates_version == r.original_router._get_routes_version()
            assert len(r._effective_candidates) == len(r.original_router.routes)
        known = getattr(fastapi.routing, "_endpoint_context_cache", None)
        if known is not None:
            assert all(id(r.endpoint) in known for r in service.app._api_routes(app.router.routes))
        assert routes_built_in_a_child(app) == (422, 0)


def test_without_the_warm_up_every_child_builds_its_route(tmp_path, monkeypatch):
    """The check above fails without the warm-up: the child builds the route it matches (and every route of the
    routers before it), each request again."""
    app = create_app(settings(tmp_path))
    if not included_routers(app):
        pytest.skip("this FastAPI builds each route when it is included")
    monkeypatch.setattr(service.app, "warm_routes", lambda app: None)
    with TestClient(app):
        status, built = routes_built_in_a_child(app)
        assert status == 422 and built > 0
        assert routes_built_in_a_child(app)[1] == built  # the server never builds them: each child again


SOLVING = (
    "mechanics",
    "groebner",
    "homotopy",
    "service/pipelines",
    "service/presenters.py",
    "service/cost.py",
)
"""Code that computes: none of it runs while the routes are built."""

STORING = ("service/store.py", "service/sqlite_file.py", "service/atlas_store.py", "service/jobs")


def answering_code(app) -> set:
    """The code of every endpoint and of every dependency of one: what answering a request runs."""
    found = set()

    def add(dependant) -> None:
        if getattr(dependant.call, "__code__", None) is not None:
            found.add(dependant.call.__code__)
        for sub in dependant.dependencies:
            add(sub)

    for route in service.app._api_routes(app.router.routes):
        add(route.dependant)
    return found


def test_the_warm_up_computes_nothing_and_touches_no_store(tmp_path):
    """No endpoint or dependency runs, nor any code of the solvers, pipelines or stores; no process is forked, no
    connection opened, no request counted; and it holds where nothing may compute."""
    app = create_app(settings(tmp_path))
    forked = sum(isolation.STARTED.values())
    codes: set = set()
    c_called: set[str] = set()

    def watch(frame, event, arg) -> None:
        if event == "call":
            codes.add(frame.f_code)
        elif event == "c_call":
            c_called.add(f"{getattr(arg, '__module__', None)}.{getattr(arg, '__qualname__', arg)}")

    sys.setprofile(watch)
    try:
        with no_computing("while the routes are built"):
            warm_routes(app)
    finally:
        sys.setprofile(None)
    files = {Path(c.co_filename).resolve() for c in codes}
    ours = {
        f.relative_to(REPO).as_posix() for f in files if f.is_relative_to(REPO) and ".venv" not in f.parts
    }
    assert not [f for f in ours if f.startswith(SOLVING + STORING)], ours
    answering = answering_code(app)
    assert len(answering) > 20 and not codes & answering
    assert not [c for c in c_called if "sqlite3" in c or c.endswith(".fork")], c_called
    assert sum(isolation.STARTED.values()) == forked
    assert not (tmp_path / "orbeq.sqlite3").exists()
    no_request = (
        list(app.state.metrics.requests.collect()[0].samples) == []
    )  # none went through the application
    assert no_request


def test_start_up_opens_no_store(tmp_path):
    """Starting the application (no jobs to run) builds the routes and leaves the store's file unmade."""
    app = create_app(settings(tmp_path))
    with TestClient(app):
        assert not (tmp_path / "orbeq.sqlite3").exists()

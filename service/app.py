"""The FastAPI application: thin routes over the library, models at the edge; repeated requests from the store."""

from __future__ import annotations

import gc
import json
import logging
import sqlite3
import threading
from collections.abc import AsyncIterator, Iterator
from contextlib import asynccontextmanager

import fastapi.routing
from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response
from fastapi.routing import APIRoute
from starlette.concurrency import run_in_threadpool
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.cost import Speed, calibrate
from service.docs import install_docs
from service.errors import install_error_handlers
from service.fingerprint import code_fingerprint, engine_versions
from service.gate import LARGE_BODY, BodyLimit, Isolated
from service.isolation import Stopped, in_child, run_isolated
from service.jobs import (
    PostRoutes,
    answer_version,
    canonical_request,
    is_model_path,
    request_key,
    running_job,
)
from service.metrics import Metrics, MetricsMiddleware
from service.progress import Cancelled, TimeLimitExceeded
from service.routers import ROUTERS
from service.runner import JobRunner
from service.settings import Settings
from service.store import Store, store_fault

VERSION = "0.1.0"

DESCRIPTION = """\
Equilibrium orientations of multi-body satellites on a circular orbit, computed exactly
(Groebner bases) and certified (interval arithmetic), with stability verdicts.

**Long work runs as a job.** `POST /v1/jobs` with `{"path": "/v1/...", "request": {...}}`
answers 202 with an `id`; `GET /v1/jobs/{id}` gives `state` (queued, running, done, failed,
cancelled), `progress` (0-100) and, when done, `result`: the body the path would have answered.
`POST /v1/jobs/{id}/cancel` stops a job; a job whose runs take longer than the server's time limit
(`ORBEQ_JOB_SECONDS`, default 3600 s) fails. Every computation runs in a child process that is
killed for either, so both act within a second, even in the middle of one Groebner basis.

Jobs and answers are kept in SQLite, so a restart loses nothing, and the same request again
(same path, same JSON, same code) is answered from the store, marked `X-Orbeq-Stored: true`.
A synchronous request that would run longer than the budget is answered **413** with a message
naming `/v1/jobs`, and so is one whose process outran the synchronous limit or its memory; bad
input is answered **422** with one message per field; a body over 1 MiB **413**; a body not sent
as JSON (`Content-Type: application/json`, missing included) **415**, on every POST; a full queue
**429** and a locked store **503**, both with `Retry-After`.
"""

log = logging.getLogger("orbeq.app")

STORED_HEADER = "x-orbeq-stored"
STORE_STATE_HEADER = "x-orbeq-store"


class StoredAnswers:
    """Pure ASGI middleware: a synchronous POST to a model path is answered from the store when asked before.

    Key: `service.jobs.request_key(path, JSON body, version)`, the version being the app's plus a
    fingerprint of the code and the FLINT and numpy versions: key order does not matter, and a
    changed solver never serves the old one's answers. Any 200 answer is kept (JSON, SVG or PNG: its media type with
    its bytes, up to `Store.answer_limit_bytes`, within the store's cap); other status codes never are. Inside a job
    this does nothing: the job reads and writes the answers of its own store (`service.jobs.execute_job`).
    """

    def __init__(self, app: ASGIApp, api: FastAPI, store: Store, metrics: Metrics):
        self.app, self.api, self.store, self.metrics = app, api, store, metrics
        self._route = PostRoutes(api)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        path = scope.get("path", "")
        if (
            scope["type"] != "http"
            or scope.get("method") != "POST"
            or not is_model_path(path)
            or scope.get("query_string")
            or running_job() is not None
            or in_child()
        ):
            await self.app(scope, receive, send)
            return
        route = self._route(path)
        if route is None:
            await self.app(scope, receive, send)
            return
        body, receive = await _read_body(receive)
        key = await run_in_threadpool(key_apart, self.api, path, route, body)
        if (
            key is None
        ):  # not JSON, or refused by the route's model: the route answers (422), nothing is stored
            await self.app(scope, receive, send)
            return
        fault = None
        try:
            stored = await run_in_threadpool(self.store.answer, key)
        except Exception as exc:  # noqa: BLE001 - a store that cannot be read only costs a computation
            stored, fault = None, store_fault(exc)
        if stored is not None:
            scope["route"] = route  # so the metrics count it under its route template
            self.metrics.stored.labels(route.path_format).inc()
            await _send_stored(send, stored.media_type, stored.body)
            return
        await self.app(scope, receive, self._keeping(send, key, path, fault))

    def _keeping(self, send: Send, key: str, path: str, fault: str | None) -> Send:
        """`send`, holding a 200 answer until it is complete, sending it, then storing it: the client has its answer
        before the store's write (tens of milliseconds for a large one) begins.

        Headers: `X-Orbeq-Stored: false`; `X-Orbeq-Store: <state>` when the store could not be read (the answer is
        computed all the same). When it cannot be written, the answer is already sent: that is logged, and the
        next identical request computes it again (`/healthz` tells the store's state).
        """
        kept: dict = {"start": None, "chunks": [], "size": 0}

        async def send_and_keep(message: Message) -> None:
            if message["type"] == "http.response.start":
                if message["status"] != 200:
                    await send(message)
                    return
                kept["start"] = message
                return
            if kept["start"] is None or message["type"] != "http.response.body":
                await send(message)
                return
            kept["chunks"].append(message.get("body", b""))
            kept["size"] += len(kept["chunks"][-1])
            if message.get("more_body", False):
                return
            start = kept["start"]
            content = b"".join(kept["chunks"])
            headers = {k.lower(): v for k, v in start.get("headers", [])}
            media_type = headers.get(b"content-type", b"application/json").decode("latin-1")
            extra = [(STORED_HEADER.encode(), b"false")]
            if fault is not None:
                extra.append(
                    (STORE_STATE_HEADER.encode(), f"unavailable: {fault}"[:200].encode("latin-1", "replace"))
                )
            await send({**start, "headers": [*start.get("headers", []), *extra]})
            await send({"type": "http.response.body", "body": content, "more_body": False})
            if fault is None:
                try:
                    await run_in_threadpool(self.store.save_answer, key, path, media_type, content)
                except Exception as exc:  # noqa: BLE001 - the answer is sent; not keeping it costs a recomputation
                    log.warning("could not store the answer to POST %s: %s", path, store_fault(exc))

        return send_and_keep


def _key_of(app: FastAPI, path: str, route, body: bytes) -> str | None:
    """The store key of a body: None when it is not JSON or its route's model refuses it."""
    try:
        request = json.loads(body)
    except (ValueError, RecursionError):
        return None
    canonical = canonical_request(route, request)
    return None if canonical is None else request_key(path, canonical, answer_version(app))


def key_apart(app: FastAPI, path: str, route, body: bytes) -> str | None:
    """`_key_of`, computed in a child process for a large body (`service.gate.LARGE_BODY`): none if that fails."""
    if len(body) <= LARGE_BODY:
        return _key_of(app, path, route, body)
    try:
        return run_isolated(_key_of, (app, path, route, body), seconds=30.0, purpose="read")
    except Stopped:
        return None


async def _read_body(receive: Receive) -> tuple[bytes, Receive]:
    """The whole request body, and a `receive` that replays it before passing on to the real one."""
    chunks = []
    while True:
        message = await receive()
        if message["type"] != "http.request":
            break
        chunks.append(message.get("body", b""))
        if not message.get("more_body", False):
            break
    body = b"".join(chunks)
    replayed = False

    async def replay() -> Message:
        nonlocal replayed
        if not replayed:
            replayed = True
            return {"type": "http.request", "body": body, "more_body": False}
        return await receive()

    return body, replay


async def _send_stored(send: Send, media_type: str, body: bytes) -> None:
    headers = [
        (b"content-type", media_type.encode("latin-1")),
        (b"content-length", str(len(body)).encode("ascii")),
        (STORED_HEADER.encode(), b"true"),
    ]
    await send({"type": "http.response.start", "status": 200, "headers": headers})
    await send({"type": "http.response.body", "body": body, "more_body": False})


STORE_RETRY_SECONDS = 2


def _install_store_handlers(app: FastAPI) -> None:
    """A store that is locked, read-only or full answers 503 with Retry-After at once, never a slow 500."""

    @app.exception_handler(sqlite3.Error)
    async def _store_fault(request: Request, exc: sqlite3.Error) -> JSONResponse:
        fault = store_fault(exc)
        log.warning("store fault on %s %s: %s", request.method, request.url.path, fault)
        return JSONResponse(
            status_code=503,
            content={"detail": f"the job store is unavailable ({fault}); try again shortly", "store": fault},
            headers={"Retry-After": str(STORE_RETRY_SECONDS)},
        )


def _install_stop_handlers(app: FastAPI) -> None:
    """A job's work stopped by cancel or time limit answers 409 / 504 (the job runner records the state, not this)."""

    @app.exception_handler(Cancelled)
    async def _stopped(request: Request, exc: Cancelled) -> JSONResponse:
        status = 504 if isinstance(exc, TimeLimitExceeded) else 409
        return JSONResponse(status_code=status, content={"detail": str(exc)})


NO_ROUTE_PATH = ""
"""A path no route matches (every route's pattern starts with "/"): matching it tries every route."""


def _api_routes(routes) -> Iterator[APIRoute]:
    """Every APIRoute of `routes`, through included routers of any FastAPI version."""
    for route in routes:
        if isinstance(route, APIRoute):
            yield route
        inner = getattr(route, "original_router", None)
        if inner is not None:
            yield from _api_routes(inner.routes)


def warm_routes(app: FastAPI) -> None:
    """Build, in this process, what FastAPI builds the first time a request meets a route: the server forks a child
    per request (`service.gate`) and never itself reaches a model route, so without this every child built them.

    FastAPI (recent versions, 0.168 here) keeps each included router's routes as they are declared and builds each route's effective
    context (its dependencies, its body and response fields: pydantic adapters) the first time a request is matched
    against the router: about 0.03 s of CPU, paid by every request's child again (issue 29, item 7). Matching a path
    no route has tries, and so builds, every route of every router; and FastAPI's record of each endpoint's source
    (for its error messages; it reads the source file) is filled for every endpoint. Matching computes nothing: no
    request is made, no middleware, endpoint or dependency runs, the store is not opened. Called at start-up, once
    every route is added (routes added later are built on their first match, as before), before `gc.freeze`."""
    scope = {
        "type": "http",
        "method": "GET",
        "path": NO_ROUTE_PATH,
        "root_path": "",
        "query_string": b"",
        "headers": [],
        "app": app,
    }
    for route in app.router.routes:
        route.matches(dict(scope))
    source_of = getattr(fastapi.routing, "_extract_endpoint_context", None)  # not in every FastAPI version
    if callable(source_of):
        for route in _api_routes(app.router.routes):
            source_of(route.endpoint)


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
    warm_routes(app)  # before any fork: every request's child finds its route built
    gc.freeze()  # the loaded code and data are permanent: the collector no longer walks them on every full pass
    if app.state.settings.calibrate:  # a fixed small solve, timed in a child process off the event loop
        threading.Thread(
            target=calibrate, args=(app, app.state.speed), name="orbeq-calibration", daemon=True
        ).start()
    app.state.runner.start()
    try:
        yield
    finally:
        app.state.runner.close()


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application with every model's router mounted; nothing is opened until used."""
    settings = settings or Settings.from_env()
    app = FastAPI(
        title="orbeq",
        version=VERSION,
        description=DESCRIPTION,
        docs_url=None,
        redoc_url=None,
        lifespan=_lifespan,
    )
    store = Store(
        settings.db_path,
        busy_seconds=settings.db_busy_seconds,
        cap_bytes=settings.store_bytes,
    )
    metrics = Metrics()
    runner = JobRunner(store, settings)
    metrics.watch_jobs(store.counts, lambda: runner.status().running, store.answers_count)
    speed = Speed()
    metrics.watch_processes(speed)
    app.state.settings, app.state.store, app.state.runner, app.state.metrics = (
        settings,
        store,
        runner,
        metrics,
    )
    app.state.speed = speed  # this machine's seconds per cost-model second (service.cost)
    app.state.answer_version = f"{VERSION}+{code_fingerprint()}+{engine_versions()}"
    app.add_middleware(Isolated, api=app, settings=settings)
    if settings.store_results:
        app.add_middleware(StoredAnswers, api=app, store=store, metrics=metrics)
    app.add_middleware(BodyLimit, settings=settings)
    app.add_middleware(MetricsMiddleware, metrics=metrics)
    install_error_handlers(app)
    _install_store_handlers(app)
    _install_stop_handlers(app)
    install_docs(app)

    @app.get("/healthz", tags=["service"], summary="Liveness and the state of the store and the job runner")
    def healthz(request: Request) -> JSONResponse:
        runner_status = request.app.state.runner.status()
        db = (
            request.app.state.store.state()
        )  # reads and writes one row: "ok", "locked", "read-only", "full", ...
        ok = db == "ok"
        return JSONResponse(
            status_code=200 if ok else 503,
            content={
                "status": "ok" if ok else "degraded",
                "version": VERSION,
                "db": db,
                "jobs": {
                    "runner": runner_status.state,
                    "dask": runner_status.scheduler,
                    "dispatched": runner_status.running,
                    "error": runner_status.error,
                },
            },
        )

    @app.get(
        "/metrics",
        tags=["service"],
        summary="Metrics of requests, jobs and solves (Prometheus text)",
        response_class=Response,
    )
    def prometheus(request: Request) -> Response:
        body, content_type = request.app.state.metrics.render()
        return Response(content=body, media_type=content_type)

    for router in ROUTERS:
        app.include_router(router)
    return app


app = create_app()

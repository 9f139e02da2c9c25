"""The FastAPI application: thin routes over the library, models at the edge; repeated requests from the store."""
from __future__ import annotations

import json
import logging
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response
from starlette.concurrency import run_in_threadpool
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.docs import install_docs
from service.errors import install_error_handlers
from service.jobs import answer_key, code_fingerprint, engine_versions, find_post_route, is_model_path, running_job
from service.metrics import Metrics, MetricsMiddleware
from service.progress import Cancelled, TimeLimitExceeded
from service.routes import discover
from service.runner import JobRunner
from service.settings import Settings
from service.store import Store

VERSION = "0.1.0"

DESCRIPTION = """\
Equilibrium orientations of multi-body satellites on a circular orbit, computed exactly
(Groebner bases) and certified (interval arithmetic), with stability verdicts.

**Long work runs as a job.** `POST /v1/jobs` with `{"path": "/v1/...", "request": {...}}`
answers 202 with an `id`; `GET /v1/jobs/{id}` gives `state` (queued, running, done, failed,
cancelled), `progress` (0-100) and, when done, `result`: the body the path would have answered.
`POST /v1/jobs/{id}/cancel` stops a job; a job running longer than the server's time limit
(`ORBEQ_JOB_SECONDS`, default 3600 s) fails. Both act at the job's next progress report: a
step that reports none (one Groebner basis) is not interrupted in the middle.

Jobs and answers are kept in SQLite, so a restart loses nothing, and the same request again
(same path, same JSON, same code) is answered from the store, marked `X-Orbeq-Stored: true`.
A synchronous request that would run longer than the budget is answered **413** with a message
naming `/v1/jobs`; bad input is answered **422** with one message per field.
"""

log = logging.getLogger("orbeq.app")

MAX_STORED_BYTES = 32 * 1024 * 1024
"""Answers larger than this are served but not stored."""

STORED_HEADER = "x-orbeq-stored"


class StoredAnswers:
    """Pure ASGI middleware: a synchronous POST to a model path is answered from the store when asked before.

    Key: `service.jobs.request_key(path, JSON body, version)`, the version being the app's plus a
    fingerprint of the code and the FLINT and numpy versions: key order does not matter, and a
    changed solver never serves the old one's answers. Any 200 answer is kept (JSON, SVG or PNG:
    its media type with its bytes, up to MAX_STORED_BYTES); other status codes never are. Inside
    a job this does nothing: the job reads and writes the answers of its own store
    (`service.jobs.execute_job`).
    """

    def __init__(self, app: ASGIApp, api: FastAPI, store: Store, metrics: Metrics):
        self.app, self.api, self.store, self.metrics = app, api, store, metrics
        self._routes: dict[str, object] = {}

    def _route(self, path: str):
        """The POST route of `path` (remembered: a handful of paths)."""
        if path not in self._routes:
            route = find_post_route(self.api, path)
            if route is None or len(self._routes) >= 1024:
                return route
            self._routes[path] = route
        return self._routes[path]

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        path = scope.get("path", "")
        if (
            scope["type"] != "http"
            or scope.get("method") != "POST"
            or not is_model_path(path)
            or scope.get("query_string")
            or running_job() is not None
        ):
            await self.app(scope, receive, send)
            return
        route = self._route(path)
        if route is None:
            await self.app(scope, receive, send)
            return
        body, receive = await _read_body(receive)
        try:
            key = answer_key(self.api, path, json.loads(body))
        except (ValueError, RecursionError):  # not JSON (or absurdly nested): the route answers 422
            await self.app(scope, receive, send)
            return
        stored = await run_in_threadpool(self.store.answer, key)
        if stored is not None:
            scope["route"] = route  # so the metrics count it under its route template
            self.metrics.stored.labels(route.path_format).inc()
            await _send_stored(send, stored.media_type, stored.body)
            return
        await self.app(scope, receive, self._keeping(send, key, path))

    def _keeping(self, send: Send, key: str, path: str) -> Send:
        """`send`, also keeping a 200 answer's bytes and storing them once complete."""
        kept: dict = {"status": None, "media_type": "application/json", "chunks": [], "size": 0}

        async def send_and_keep(message: Message) -> None:
            if message["type"] == "http.response.start":
                kept["status"] = message["status"]
                headers = {k.lower(): v for k, v in message.get("headers", [])}
                kept["media_type"] = headers.get(b"content-type", b"application/json").decode("latin-1")
                if kept["status"] == 200:
                    message = {**message, "headers": [*message.get("headers", []), (STORED_HEADER.encode(), b"false")]}
            elif message["type"] == "http.response.body" and kept["status"] == 200 and kept["size"] is not None:
                chunk = message.get("body", b"")
                kept["size"] += len(chunk)
                if kept["size"] > MAX_STORED_BYTES:
                    kept["chunks"], kept["size"] = [], None
                else:
                    kept["chunks"].append(chunk)
            await send(message)
            if (
                message["type"] == "http.response.body"
                and kept["status"] == 200
                and kept["size"] is not None
                and not message.get("more_body", False)
            ):
                try:
                    await run_in_threadpool(
                        self.store.save_answer, key, path, kept["media_type"], b"".join(kept["chunks"])
                    )
                except Exception:  # the answer is sent; failing to keep it only costs a recomputation
                    log.exception("could not store the answer to POST %s", path)

        return send_and_keep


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


def _install_stop_handlers(app: FastAPI) -> None:
    """A job's work stopped by cancel or time limit answers 409 / 504 (the job runner records the state, not this)."""

    @app.exception_handler(Cancelled)
    async def _stopped(request: Request, exc: Cancelled) -> JSONResponse:
        status = 504 if isinstance(exc, TimeLimitExceeded) else 409
        return JSONResponse(status_code=status, content={"detail": str(exc)})


@asynccontextmanager
async def _lifespan(app: FastAPI) -> AsyncIterator[None]:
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
    store = Store(settings.db_path)
    metrics = Metrics()
    runner = JobRunner(store, settings)
    metrics.watch_jobs(store.counts, lambda: runner.status().running, store.answers_count)
    app.state.settings, app.state.store, app.state.runner, app.state.metrics = settings, store, runner, metrics
    app.state.answer_version = f"{VERSION}+{code_fingerprint()}+{engine_versions()}"
    if settings.store_results:
        app.add_middleware(StoredAnswers, api=app, store=store, metrics=metrics)
    app.add_middleware(MetricsMiddleware, metrics=metrics)
    install_error_handlers(app)
    _install_stop_handlers(app)
    install_docs(app)

    @app.get("/healthz", tags=["service"], summary="Liveness and the state of the store and the job runner")
    def healthz(request: Request) -> JSONResponse:
        runner_status = request.app.state.runner.status()
        try:
            request.app.state.store.check()
            db = "ok"
        except Exception as exc:
            db = f"error: {type(exc).__name__}: {exc}"
        ok = db == "ok"
        return JSONResponse(
            status_code=200 if ok else 503,
            content={
                "status": "ok" if ok else "degraded",
                "version": VERSION,
                "db": db,
                "jobs": {"runner": runner_status.state, "dask": runner_status.scheduler,
                         "dispatched": runner_status.running, "error": runner_status.error},
            },
        )

    @app.get("/metrics", tags=["service"], summary="Prometheus metrics", response_class=Response)
    def prometheus(request: Request) -> Response:
        body, content_type = request.app.state.metrics.render()
        return Response(content=body, media_type=content_type)

    for router in discover():
        app.include_router(router)
    return app


app = create_app()

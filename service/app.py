"""The FastAPI application: thin routes over the library, models at the edge."""
from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response

from service.docs import install_docs
from service.errors import install_error_handlers
from service.metrics import Metrics, MetricsMiddleware
from service.routes import discover
from service.runner import JobRunner
from service.settings import Settings
from service.store import Store

VERSION = "0.1.0"

DESCRIPTION = """\
Equilibrium orientations of multi-body satellites on a circular orbit, computed exactly
(Groebner bases) and certified (interval arithmetic), with stability verdicts.

**Long work runs as a job.** `POST /v1/jobs` with `{"path": "/v1/...", "request": {...}}`
answers 202 with an `id`; `GET /v1/jobs/{id}` gives `state` (queued, running, done, failed),
`progress` (0-100) and, when done, `result`: the body the path would have answered. Jobs and
results are kept in SQLite, so a restart loses nothing, and the same request again is answered
from the store. A synchronous request that would run longer than the budget is answered
**413** with a message naming `/v1/jobs`; bad input is answered **422** with one message per field.
"""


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
    metrics.watch_jobs(store.counts, lambda: runner.status().running)
    app.state.settings, app.state.store, app.state.runner, app.state.metrics = settings, store, runner, metrics
    app.add_middleware(MetricsMiddleware, metrics=metrics)
    install_error_handlers(app)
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

"""What a job is and how one runs: the same application, in process, on the path it names.

A Dask task (`execute_job`) loads the application named by `ORBEQ_APP` (by default
`service.app:app`), POSTs the job's request to the job's path through an in-process ASGI
transport, and records the answer in the SQLite store: the result is exactly the body the
path would have answered. While it runs, `service.progress.current_progress()` reports go
straight to the job's row in the SQLite file (the file's path travels with the task), so
progress works the same for in-process and for separate worker processes on this machine.
"""
from __future__ import annotations

import asyncio
import contextvars
import hashlib
import importlib
import json
import time
from collections.abc import Iterator
from contextlib import contextmanager
from functools import lru_cache
from typing import Any

import httpx
from fastapi import FastAPI
from fastapi.routing import APIRoute
from pydantic import BaseModel, ValidationError
from starlette.routing import compile_path

from service.progress import reporting_to
from service.store import Store

JOBS_PATH = "/v1/jobs"

_running_job: contextvars.ContextVar[str | None] = contextvars.ContextVar("orbeq_running_job", default=None)


def running_job() -> str | None:
    """The id of the job this code runs inside, None for a synchronous request."""
    return _running_job.get()


@contextmanager
def inside_job(job_id: str) -> Iterator[None]:
    token = _running_job.set(job_id)
    try:
        yield
    finally:
        _running_job.reset(token)


def request_key(path: str, request: Any, version: str) -> str:
    """The identity of a request: same path, same JSON (keys in any order), same version."""
    text = json.dumps({"v": version, "path": path, "request": request}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _post_routes(routes, prefix: str = "") -> Iterator[tuple[str, APIRoute]]:
    """(full path template, route) of every POST route, through included routers of any FastAPI version."""
    for route in routes:
        if isinstance(route, APIRoute):
            if "POST" in route.methods:
                yield prefix + route.path, route
            continue
        inner = getattr(route, "original_router", None)
        if inner is not None:
            context = getattr(route, "include_context", None)
            yield from _post_routes(inner.routes, prefix + str(getattr(context, "prefix", "") or ""))


def find_post_route(app: FastAPI, path: str) -> APIRoute | None:
    """The route of `app` answering POST `path`, jobs excepted."""
    if path == JOBS_PATH or path.startswith(JOBS_PATH + "/"):
        return None
    for template, route in _post_routes(app.router.routes):
        regex, _, _ = compile_path(template)
        if regex.match(path):
            return route
    return None


def body_model(route: APIRoute) -> type[BaseModel] | None:
    """The pydantic model of the route's whole body, when it has exactly one."""
    params = route.dependant.body_params
    if len(params) != 1:
        return None
    annotation = params[0].field_info.annotation
    embed = getattr(params[0].field_info, "embed", False)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel) and not embed:
        return annotation
    return None


def validation_errors(route: APIRoute, request: Any) -> list[dict] | None:
    """Field-level errors of `request` for the route's body model, None when it validates (or has none)."""
    model = body_model(route)
    if model is None:
        return None
    try:
        model.model_validate(request)
    except ValidationError as exc:
        return exc.errors(include_url=False)
    return None


def load_app(app_ref: str) -> FastAPI:
    """The application named `module:attribute`, the attribute an app or a factory of one."""
    return _load_app(app_ref)


@lru_cache(maxsize=8)
def _load_app(app_ref: str) -> FastAPI:
    module_name, _, attribute = app_ref.partition(":")
    target = getattr(importlib.import_module(module_name), attribute or "app")
    if not isinstance(target, FastAPI):
        target = target()
    if not isinstance(target, FastAPI):
        raise TypeError(f"{app_ref} is not a FastAPI application nor a factory of one")
    return target


class ProgressWriter:
    """A progress callback that writes percentages to the job's row, at most a few times a second."""

    def __init__(self, store: Store, job_id: str, min_interval: float = 0.2, min_step: float = 0.5):
        self.store, self.job_id = store, job_id
        self.min_interval, self.min_step = min_interval, min_step
        self._last_percent = 0.0
        self._last_time = 0.0

    def __call__(self, fraction: float) -> None:
        try:
            percent = 100.0 * min(1.0, max(0.0, float(fraction)))
        except (TypeError, ValueError):
            return
        now = time.monotonic()
        if percent - self._last_percent < self.min_step:
            return
        if now - self._last_time < self.min_interval and percent < 100.0:
            return
        self._last_percent, self._last_time = percent, now
        try:
            self.store.report(self.job_id, min(percent, 99.0))
        except Exception:  # progress is advice: never let it break the computation
            pass


async def _post(app: FastAPI, path: str, request: Any) -> tuple[int, Any]:
    transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
    async with httpx.AsyncClient(transport=transport, base_url="http://orbeq.job", timeout=None) as client:
        response = await client.post(path, json=request)
    try:
        return response.status_code, response.json()
    except ValueError:
        return response.status_code, {"detail": response.text}


def post_in_process(app: FastAPI, path: str, request: Any) -> tuple[int, Any]:
    """POST `request` to `path` of `app` without a network; runs in the calling thread's context."""
    return asyncio.run(_post(app, path, request))


def _leave_thread_pool() -> None:
    """A job may fan out tasks of its own (an atlas does) and wait for them: free its worker slot for them."""
    try:
        from distributed import secede

        secede()
    except Exception:  # not on a Dask worker thread (a direct call): nothing to free
        pass


def execute_job(job_id: str, db_path: str, app_ref: str, max_attempts: int) -> str:
    """The Dask task: run the job and record its answer in the store. Returns the final state."""
    store = Store(db_path)
    job = store.begin(job_id, max_attempts)
    if job is None:
        current = store.get(job_id)
        return current.state if current else "missing"
    _leave_thread_pool()
    try:
        app = load_app(app_ref)
        with reporting_to(ProgressWriter(store, job_id)), inside_job(job_id):
            status_code, body = post_in_process(app, job.path, job.request)
    except Exception as exc:  # the job fails, with the reason, rather than the worker
        status_code, body = 500, {"detail": f"job could not run: {type(exc).__name__}: {exc}"}
    final = store.finish(job_id, status_code, body)
    return final.state if final else "missing"

"""What a job is and how one runs: the same application, in a child process, on the path it names.

A Dask task (`execute_job`) loads the application named by `ORBEQ_APP` (by default
`service.app:app`), forks a child (`service.isolation`) that POSTs the job's request to the job's
path through an in-process ASGI transport, and records the answer in the SQLite store: the result is exactly the body the
path would have answered. While it runs, `service.progress.current_progress()` reports go
straight to the job's row in the SQLite file (the file's path travels with the task), so
progress works the same for in-process and for separate worker processes on this machine.

The same callback stops the run cooperatively: at a report (checking the store at most every
half second) it raises `service.progress.Cancelled` once the job is cancelled, or its run
superseded, and `TimeLimitExceeded` once the run is older than `ORBEQ_JOB_SECONDS`. The task
watching the child kills it for the same reasons without waiting for a report.

Answers are stored: a job whose request already has a stored answer finishes from it without
running, and a job's 200 answer is stored for the synchronous requests that follow.
"""

from __future__ import annotations

import asyncio
import base64
import contextvars
import hashlib
import importlib
import json
import math
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import httpx
from fastapi import FastAPI
from fastapi.routing import APIRoute
from pydantic import BaseModel, ValidationError
from starlette.routing import compile_path

from service.isolation import OverMemory, OverTime, StoppedOnRequest, run_isolated
from service.progress import Cancelled, TimeLimitExceeded, reporting_to
from service.store import JSON_MEDIA_TYPE, Store, is_json_media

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


CODE_PACKAGES = ("groebner", "mechanics", "schemas", "service")
"""The packages whose source decides an answer: a stored answer is served only to the same code."""


@lru_cache(maxsize=4)
def code_fingerprint(root: Path | None = None, packages: tuple[str, ...] = CODE_PACKAGES) -> str:
    """A short hash of every .py file of `packages` under `root` (default: this checkout), names and contents."""
    root = root or Path(__file__).resolve().parent.parent
    digest = hashlib.sha256()
    for package in packages:
        for file in sorted((root / package).rglob("*.py")):
            digest.update(file.relative_to(root).as_posix().encode("utf-8") + b"\0")
            digest.update(file.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def engine_versions(distributions: tuple[str, ...] = ("python-flint", "numpy")) -> str:
    """The installed versions of the libraries the answers are computed with ("python-flint=0.6.0,numpy=...")."""
    from importlib.metadata import PackageNotFoundError, version

    found = []
    for name in distributions:
        try:
            found.append(f"{name}={version(name)}")
        except PackageNotFoundError:
            found.append(f"{name}=none")
    return ",".join(found)


def answer_version(app: FastAPI) -> str:
    """The version that keys stored answers: the app's, plus the fingerprint of its code when create_app set one."""
    return getattr(app.state, "answer_version", None) or app.version


def canonical_request(route: APIRoute | None, request: Any) -> Any | None:
    """The request as its route's model reads it, dumped back (exact numbers as reduced fractions, defaults filled):
    the same request in any spelling ("1/2", 0.5, "0.50") is one key. None when the model refuses it."""
    model = body_model(route) if route is not None else None
    if model is None:
        return request
    try:
        return model.model_validate(request).model_dump(mode="json", by_alias=True)
    except (ValidationError, ValueError, TypeError):
        return None


def answer_key(app: FastAPI, path: str, request: Any) -> str | None:
    """The `results` key of `request` on `path` of `app`; None when the route refuses the request."""
    canonical = canonical_request(find_post_route(app, path), request)
    return None if canonical is None else request_key(path, canonical, answer_version(app))


def is_model_path(path: str) -> bool:
    """A path whose answers are stored: under /v1/, jobs excepted."""
    return path.startswith("/v1/") and not (path == JOBS_PATH or path.startswith(JOBS_PATH + "/"))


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


class PostRoutes:
    """find_post_route, remembered per path (a handful of model paths; at most 1024 kept)."""

    def __init__(self, app: FastAPI):
        self.app = app
        self._known: dict[str, APIRoute] = {}

    def __call__(self, path: str) -> APIRoute | None:
        if path not in self._known:
            route = find_post_route(self.app, path)
            if route is None or len(self._known) >= 1024:
                return route
            self._known[path] = route
        return self._known[path]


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
    """A job run's progress callback: writes percentages to its row a few times a second, and stops the run.

    `check()` (called by every report, and by `service.progress.check_cancelled`) raises
    `TimeLimitExceeded` once the run is older than `seconds`, and `Cancelled` once the store
    says the job was cancelled or is no longer this run's (the store is read at most every
    `check_interval` seconds). Once stopped, every later call raises again, so work that
    swallowed one exception still stops at its next report.
    """

    def __init__(
        self,
        store: Store,
        job_id: str,
        run: str | None = None,
        seconds: float = math.inf,
        min_interval: float = 0.2,
        min_step: float = 0.5,
        check_interval: float = 0.5,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.store, self.job_id, self.run = store, job_id, run
        self.seconds = seconds
        self.min_interval, self.min_step, self.check_interval = min_interval, min_step, check_interval
        self._clock = clock
        self.started = clock()
        self.stopped: Cancelled | None = None
        self._last_percent = 0.0
        self._last_time = -math.inf
        self._last_check = -math.inf

    def check(self) -> None:
        """Raise when this run must stop; otherwise return at once."""
        if self.stopped is None:
            self.stopped = self._reason_to_stop()
        if self.stopped is not None:
            raise type(self.stopped)(*self.stopped.args)

    def _reason_to_stop(self) -> Cancelled | None:
        now = self._clock()
        if now - self.started > self.seconds:
            return TimeLimitExceeded(time_limit_message(self.seconds))
        if now - self._last_check < self.check_interval:
            return None
        self._last_check = now
        try:
            found = self.store.run_state(self.job_id)
        except Exception:  # an unreadable store is no reason to throw the work away
            return None
        if found is None:
            return Cancelled(f"job {self.job_id} is gone from the store")
        state, run = found
        if state == "cancelled":
            return Cancelled(f"job {self.job_id} was cancelled")
        if self.run is not None and (state != "running" or run != self.run):
            return Cancelled(f"this run of job {self.job_id} was superseded (the job is {state})")
        return None

    def __call__(self, fraction: float) -> None:
        self.check()
        try:
            percent = 100.0 * min(1.0, max(0.0, float(fraction)))
        except (TypeError, ValueError):
            return
        now = self._clock()
        if percent - self._last_percent < self.min_step:
            return
        if now - self._last_time < self.min_interval and percent < 100.0:
            return
        self._last_percent, self._last_time = percent, now
        try:
            self.store.report(self.job_id, min(percent, 99.0), self.run)
        except Exception:  # progress is advice: never let it break the computation
            pass


def time_limit_message(seconds: float) -> str:
    return (
        f"the job ran longer than its time limit of {seconds:g} s and was stopped; set ORBEQ_JOB_SECONDS "
        "to more seconds in the server's environment to allow longer jobs"
    )


@dataclass(frozen=True)
class Answer:
    """What a path answered: status, media type, bytes."""

    status_code: int
    media_type: str
    content: bytes

    @property
    def is_json(self) -> bool:
        return is_json_media(self.media_type)

    def body(self) -> Any:
        """The JSON body; a non-JSON answer as {"media_type", "text"} (text, SVG) or {"media_type", "base64"}."""
        if self.is_json:
            try:
                return json.loads(self.content)
            except ValueError:
                return {"detail": self.content.decode("utf-8", "replace")}
        kind = self.media_type.split(";")[0].strip().lower()
        if kind.startswith("text/") or kind.endswith("+xml"):
            return {"media_type": self.media_type, "text": self.content.decode("utf-8", "replace")}
        return {"media_type": self.media_type, "base64": base64.b64encode(self.content).decode("ascii")}


async def _post(app: FastAPI, path: str, request: Any) -> Answer:
    transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
    async with httpx.AsyncClient(transport=transport, base_url="http://orbeq.job", timeout=None) as client:
        response = await client.post(path, json=request)
    return Answer(
        response.status_code, response.headers.get("content-type", JSON_MEDIA_TYPE), response.content
    )


def answer_in_process(app: FastAPI, path: str, request: Any) -> Answer:
    """POST `request` to `path` of `app` without a network; runs in the calling thread's context."""
    return asyncio.run(_post(app, path, request))


def post_in_process(app: FastAPI, path: str, request: Any) -> tuple[int, Any]:
    """(status, JSON body) of POST `request` to `path` of `app`, in process."""
    answer = answer_in_process(app, path, request)
    return answer.status_code, answer.body()


def _leave_thread_pool() -> None:
    """A job may fan out tasks of its own (an atlas does) and wait for them: free its worker slot for them."""
    try:
        from distributed import secede

        secede()
    except Exception:  # not on a Dask worker thread (a direct call): nothing to free
        pass


class _Supervisor:
    """`stop` of a job's child: the reason to kill it (cancelled, superseded, gone), and a heartbeat meanwhile."""

    def __init__(
        self, store: Store, job_id: str, run: str | None, check_every: float = 0.5, beat_every: float = 2.0
    ):
        self.store, self.job_id, self.run = store, job_id, run
        self.check_every, self.beat_every = check_every, beat_every
        self._checked = self._beat = time.monotonic()

    def __call__(self) -> str | None:
        now = time.monotonic()
        try:
            if self.run is not None and now - self._beat >= self.beat_every:
                self._beat = now
                self.store.heartbeat(self.job_id, self.run)
            if now - self._checked < self.check_every:
                return None
            self._checked = now
            found = self.store.run_state(self.job_id)
        except Exception:  # noqa: BLE001 - an unreadable store is no reason to throw the work away
            return None
        if found is None:
            return f"job {self.job_id} is gone from the store"
        state, run = found
        if state == "cancelled":
            return f"job {self.job_id} was cancelled"
        if self.run is not None and (state != "running" or run != self.run):
            return f"this run of job {self.job_id} was superseded (the job is {state})"
        return None


def _job_child(
    app: FastAPI,
    db_path: str,
    job_id: str,
    run: str | None,
    seconds: float,
    path: str,
    request: Any,
    scheduler: str | None,
) -> tuple[str, Any]:
    """In the job's child process: POST the request in process, progress to the store; ("answer", Answer) or
    ("stopped", (time limit?, message)) when the path stopped cooperatively."""
    from service.atlas_runner import job_scheduler_is

    writer = ProgressWriter(Store(db_path), job_id, run=run, seconds=seconds)
    with reporting_to(writer), inside_job(job_id), job_scheduler_is(scheduler):
        answer = answer_in_process(app, path, request)
    if writer.stopped is not None:
        return "stopped", (isinstance(writer.stopped, TimeLimitExceeded), str(writer.stopped))
    return "answer", answer


def execute_job(
    job_id: str,
    db_path: str,
    app_ref: str,
    max_attempts: int,
    job_seconds: float = math.inf,
    memory_bytes: int | None = None,
    fan_out: bool = True,
) -> str:
    """The Dask task: run the job in a child process and record its answer in the store. Returns the final state.

    A stored answer to the same request (same code) finishes the job at once; a 200 answer computed here is stored.
    The child is killed when the job is cancelled or superseded (nothing is recorded: the store already says what
    the job is), and when the job's runs pass `job_seconds` or its memory `memory_bytes`: the job fails, saying so.
    With `fan_out`, an atlas inside the job spreads its points over this worker's Dask scheduler; without (the
    in-process cluster, whose workers are threads of the server), it counts them in its own process.
    """
    store = Store(db_path)
    job = store.begin(job_id, max_attempts, job_seconds)
    if job is None:
        current = store.get(job_id)
        return current.state if current else "missing"
    _leave_thread_pool()
    seconds = job_seconds - job.spent
    stopped: Cancelled | None = None
    status_code: int | None
    try:
        from service.atlas_runner import worker_scheduler

        scheduler = worker_scheduler() if fan_out else None
        app = load_app(app_ref)
        key = answer_key(app, job.path, job.request)
        stored = _stored_answer(store, key)
        if stored is not None:
            status_code, body = 200, stored.json()
        else:
            kind, value = run_isolated(
                _job_child,
                (app, db_path, job_id, job.run, seconds, job.path, job.request, scheduler),
                seconds=seconds,
                memory_bytes=memory_bytes,
                stop=_Supervisor(store, job_id, job.run),
            )
            if kind == "stopped":
                over_time, message = value
                stopped = TimeLimitExceeded(message) if over_time else Cancelled(message)
                status_code, body = None, None
            else:
                status_code, body = value.status_code, value.body()
                if value.status_code == 200 and key is not None:
                    try:
                        store.save_answer(key, job.path, value.media_type, value.content)
                    except Exception:  # noqa: BLE001 - the job's result is in its row all the same
                        pass
    except OverTime:
        stopped = TimeLimitExceeded(time_limit_message(job_seconds))
    except StoppedOnRequest as exc:
        stopped = Cancelled(str(exc))
    except OverMemory as exc:
        status_code, body = None, {"detail": f"the job {exc}; set ORBEQ_MEMORY_MB to allow more"}
    except Cancelled as exc:
        stopped = exc
    except Exception as exc:  # the job fails, with the reason, rather than the worker
        status_code, body = 500, {"detail": f"job could not run: {type(exc).__name__}: {str(exc)[:500]}"}
    if isinstance(stopped, TimeLimitExceeded):
        final = store.finish(job_id, None, {"detail": str(stopped)}, run=job.run)
    elif stopped is not None:
        final = store.get(job_id)  # cancelled or superseded: the store already says what the job is
    else:
        final = store.finish(job_id, status_code, body, run=job.run)
    return final.state if final else "missing"


def _stored_answer(store: Store, key: str | None):
    """The stored JSON answer to `key`, None when there is none or the store cannot be read."""
    if key is None:
        return None
    try:
        stored = store.answer(key)
    except Exception:  # noqa: BLE001
        return None
    return stored if stored is not None and stored.is_json else None

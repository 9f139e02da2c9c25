"""Jobs for long work: POST /v1/jobs stores and queues, GET /v1/jobs/{id} reads the store, POST .../cancel stops."""

from __future__ import annotations

import json
from collections.abc import Callable, Coroutine
from typing import Any

from fastapi import APIRouter, Depends, FastAPI, HTTPException, Request
from fastapi.exceptions import RequestValidationError
from fastapi.routing import APIRoute
from pydantic import ValidationError
from starlette.concurrency import run_in_threadpool
from starlette.responses import Response

from schemas.jobs import JobStatus, JobSubmission
from service.cost import Estimate, Speed, request_estimate
from service.deps import get_runner, get_settings, get_speed, get_store
from service.errors import shorten
from service.isolation import Stopped, run_isolated
from service.jobs import (
    JOBS_PATH,
    answer_key,
    answer_version,
    canonical_request,
    find_post_route,
    request_key,
    validation_errors,
)
from service.jobs.limits import check_estimate, submit_within_limits
from service.jobs.status import job_status
from service.media import is_json_content
from service.runner import JobRunner
from service.settings import Settings
from service.store import Job, Store

LARGE_BODY = 64 * 1024
"""Bodies over this many bytes are read in a forked child (`service.isolation`), smaller ones in a worker thread."""

READ_SECONDS = 30.0
"""Wall clock allowed to read one body (1 MiB of the deepest JSON Python reads takes well under a second)."""


def _brief(errors: list[dict]) -> list[dict]:
    """Validation errors without their inputs (which may be the whole body): location, message, type."""
    return [
        {"loc": tuple(e.get("loc", ())), "msg": e.get("msg", ""), "type": e.get("type", "")} for e in errors
    ]


def parse_submission(body: bytes) -> JobSubmission:
    """`body` read as FastAPI reads a JobSubmission (json.loads, then the model, from attributes).

    Raises what FastAPI would meet: `json.JSONDecodeError`, another ValueError or `RecursionError` (its 422
    `json_invalid`, its 400), or `RequestValidationError` with the locations FastAPI gives (prefixed by "body")."""
    value = json.loads(body)
    try:
        return JobSubmission.model_validate(value, from_attributes=True)
    except ValidationError as exc:
        errors = [{**e, "loc": ("body", *e.get("loc", ()))} for e in exc.errors(include_url=False)]
        raise RequestValidationError(_brief(errors)) from None


def read_submission(app: FastAPI, body: bytes, whole: bool) -> tuple[str, Any]:
    """The outcome of reading `body`: ("ok", JobSubmission), ("raise", the parse error), ("invalid", errors).

    With `whole`, the request is also checked against its path (`checked_submission`), so that a large body
    comes back as a verdict, never as the large value itself (this runs in a child process then)."""
    try:
        submission = parse_submission(body)
        if whole:
            checked_submission_of(app, submission)
    except RequestValidationError as exc:
        return "invalid", _brief(list(exc.errors()))
    except (ValueError, RecursionError) as exc:  # JSONDecodeError is a ValueError
        return "raise", exc
    return "ok", submission


async def _read(app: FastAPI, body: bytes) -> tuple[str, Any]:
    """`read_submission` off the event loop: a thread for a small body, a child process for a large one."""
    if len(body) <= LARGE_BODY:
        return await run_in_threadpool(read_submission, app, body, False)
    settings = getattr(app.state, "settings", None)
    memory = settings.memory_bytes if settings is not None else None
    try:
        return await run_in_threadpool(
            run_isolated,
            read_submission,
            (app, body, True),
            seconds=READ_SECONDS,
            memory_bytes=memory,
            purpose="read",
        )
    except Stopped as exc:
        raise HTTPException(status_code=413, detail=f"reading this request body {exc}") from None


class _ParsedRequest(Request):
    """A request whose JSON body was read off the event loop: `json()` hands FastAPI the JobSubmission (which it
    takes as it is, without validating it again) or raises the parse error met there."""

    raw: bytes = b""
    parsed: Any = None
    failure: BaseException | None = None

    async def body(self) -> bytes:
        return self.raw

    async def json(self) -> Any:
        if self.failure is not None:
            raise self.failure
        return self.parsed


class BodyOffTheLoop(APIRoute):
    """The jobs routes: a JSON body is parsed and validated off the event loop, never on it.

    Every other route's body is parsed off the loop by the middlewares (`service.gate`, `service.app`); FastAPI
    itself runs `json.loads` and the model on the event loop, where 1 MiB of deep JSON took about half a second.
    A large body is read in a child process: a megabyte of nested lists built in the server holds its GIL (their
    allocation and collection) long enough to stall every other request even from a thread. The answers are
    FastAPI's: the same 422 locations, types and messages, the same 400 for JSON too deep to read.
    """

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handle = super().get_route_handler()

        async def handler(request: Request) -> Response:
            if request.method not in ("POST", "PUT", "PATCH") or not is_json_content(
                request.headers.get("content-type")
            ):
                return await handle(request)
            body = await request.body()
            if not body:
                return await handle(request)
            kind, value = await _read(request.app, body)
            if kind == "invalid":
                raise RequestValidationError(value)
            parsed = _ParsedRequest(request.scope, request.receive)
            parsed.raw = body
            if kind == "ok":
                parsed.parsed = value
            else:
                parsed.failure = value
            return await handle(parsed)

        return handler


router = APIRouter(tags=["jobs"], route_class=BodyOffTheLoop)


def checked_submission(submission: JobSubmission, request: Request) -> JobSubmission:
    """422 unless the path is a POST route of this API and the request validates against it."""
    return checked_submission_of(request.app, submission)


def checked_submission_of(app: FastAPI, submission: JobSubmission) -> JobSubmission:
    """`checked_submission` for the routes of `app`."""
    route = find_post_route(app, submission.path)
    if route is None:
        raise RequestValidationError(
            [
                {
                    "loc": ("body", "path"),
                    "msg": f"no POST route {shorten(submission.path)!r} to run as a job (see /openapi.json)",
                    "type": "value_error.path",
                }
            ]
        )
    errors = validation_errors(route, submission.request)
    if errors:
        raise RequestValidationError([{**e, "loc": ("body", "request", *e.get("loc", ()))} for e in errors])
    return submission


@router.post(JOBS_PATH, status_code=202, response_model=JobStatus, summary="Run a request as a job")
def submit_job(
    request: Request,
    submission: JobSubmission = Depends(checked_submission),
    store: Store = Depends(get_store),
    runner: JobRunner = Depends(get_runner),
    settings: Settings = Depends(get_settings),
    speed: Speed = Depends(get_speed),
) -> JobStatus:
    """Answers 202 with the job's `id`. The same request again gives the same job (and, once done, its stored result).

    After `failed` or `cancelled` the same request runs anew. A request whose answer is already stored
    (asked synchronously before) gives a job that is `done` at once. The answer has the request's estimate
    (`estimate_seconds`) where its path has one; 413 when the estimate passes the job time limit or no engine reaches
    the request, 429 (Retry-After) when `ORBEQ_MAX_QUEUED` jobs wait already (`service.jobs.limits`).
    """
    route = find_post_route(request.app, submission.path)
    canonical = canonical_request(route, submission.request)
    canonical = submission.request if canonical is None else canonical
    key = request_key(submission.path, canonical, answer_version(request.app))
    stored = answer_key(request.app, submission.path, submission.request) if settings.store_results else None
    estimate = _estimate(submission, speed)
    check_estimate(estimate, settings)
    job, fresh = submit_within_limits(store, settings, key, submission.path, submission.request, stored)
    if fresh:
        runner.wake()
    return job_status(job, estimate)


def _estimate(submission: JobSubmission, speed: Speed) -> Estimate | None:
    """The estimate of a submitted request (this machine's seconds), None for paths without one."""
    try:
        return request_estimate(submission.path, submission.request, speed)
    except Exception:  # noqa: BLE001 - no estimate (the request validated already): the job's limit still holds
        return None


@router.get(
    JOBS_PATH + "/{job_id}",
    response_model=JobStatus,
    summary="State, progress and result of a job",
    responses={404: {"description": "No such job"}},
)
def get_job(job_id: str, store: Store = Depends(get_store)) -> JobStatus:
    return job_status(_existing(store, job_id))


def _existing(store: Store, job_id: str) -> Job:
    job = store.get(job_id) if len(job_id) <= 64 else None
    if job is None:
        raise HTTPException(status_code=404, detail=no_such_job(job_id))
    return job


def no_such_job(job_id: str) -> str:
    """The 404 message: no job of that id, perhaps pruned (finished jobs go, oldest first, beyond the store's cap)."""
    return (
        f"no job {job_id[:64]!r}: never submitted, or finished and pruned (the oldest finished jobs are deleted "
        "beyond the store's cap, ORBEQ_STORE_MB); submitting its request again answers it anew"
    )


def already_finished(job: Job) -> str:
    """The 409 message for cancelling a finished job: what it is and what to do instead."""
    then = (
        f"its result is at GET {JOBS_PATH}/{job.id}"
        if job.state == "done"
        else f"POST {JOBS_PATH} with the same request runs it anew"
    )
    return f"job {job.id} has already finished ({job.state}); cancelling it changes nothing: {then}"


@router.post(
    JOBS_PATH + "/{job_id}/cancel",
    response_model=JobStatus,
    summary="Cancel a job",
    responses={404: {"description": "No such job"}, 409: {"description": "The job has already finished"}},
)
def cancel_job(job_id: str, store: Store = Depends(get_store)) -> JobStatus:
    """A queued job never runs; a running one's process is killed within a second. Answers the job, `cancelled`.

    A job that has already finished (`done`, `failed`, `cancelled`) is answered 409 and left as it is.
    Submitting the same request again runs it anew.
    """
    _existing(store, job_id)
    job, changed = store.cancel(job_id, reason=f"cancelled by POST {JOBS_PATH}/{job_id}/cancel")
    if job is None:
        raise HTTPException(status_code=404, detail=f"no job {job_id!r}")
    if not changed:
        raise HTTPException(status_code=409, detail=already_finished(job))
    return job_status(job)

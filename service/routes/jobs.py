"""Jobs for long work: POST /v1/jobs stores and queues, GET /v1/jobs/{id} reads the store, POST .../cancel stops."""

from __future__ import annotations

from fastapi import APIRouter, Depends, HTTPException, Request
from fastapi.exceptions import RequestValidationError

from schemas.jobs import JobStatus, JobSubmission
from service.cost import request_estimate
from service.deps import get_runner, get_store
from service.errors import shorten
from service.jobs import (
    JOBS_PATH,
    answer_key,
    answer_version,
    canonical_request,
    find_post_route,
    request_key,
    validation_errors,
)
from service.runner import JobRunner
from service.store import Job, Store

router = APIRouter(tags=["jobs"])


def job_status(job: Job) -> JobStatus:
    return JobStatus(
        id=job.id,
        path=job.path,
        state=job.state,
        progress=round(job.progress, 2),
        result=job.result if job.state == "done" else None,
        error=job.error if job.state in ("failed", "cancelled") else None,
        status_code=job.status_code,
        attempts=job.attempts,
        created=job.created,
        updated=job.updated,
    )


def checked_submission(submission: JobSubmission, request: Request) -> JobSubmission:
    """422 unless the path is a POST route of this API and the request validates against it."""
    route = find_post_route(request.app, submission.path)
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
) -> JobStatus:
    """Answers 202 with the job's `id`. The same request again gives the same job (and, once done, its stored result).

    After `failed` or `cancelled` the same request runs anew. A request whose answer is already stored
    (asked synchronously before) gives a job that is `done` at once.
    """
    route = find_post_route(request.app, submission.path)
    canonical = canonical_request(route, submission.request)
    canonical = submission.request if canonical is None else canonical
    key = request_key(submission.path, canonical, answer_version(request.app))
    stored = answer_key(request.app, submission.path, submission.request)
    settings = getattr(request.app.state, "settings", None)
    if settings is not None and not settings.store_results:
        stored = None
    if settings is not None:
        _check_quota(store, settings, submission, key)
    job, fresh = store.submit(key, submission.path, submission.request, answer_key=stored)
    if fresh:
        runner.wake()
    return job_status(job)


def _check_quota(store: Store, settings, submission: JobSubmission, key: str) -> None:
    """413 when the estimate passes the job time limit; 429 (Retry-After) when the queue is full."""
    try:
        estimate = request_estimate(submission.path, submission.request)
    except Exception:  # noqa: BLE001 - no estimate (the request validated already): the job's limit still holds
        estimate = None
    if estimate is not None and estimate.seconds > settings.job_seconds:
        raise HTTPException(
            status_code=413,
            detail=f"{estimate.what} would take about {estimate.seconds:.3g} s, more than the job time limit of "
            f"{settings.job_seconds:g} s (ORBEQ_JOB_SECONDS): split it into smaller requests",
        )
    if store.queued() >= settings.max_queued and not store.has_job(key):
        raise HTTPException(
            status_code=429,
            detail=f"{settings.max_queued} jobs are already waiting (ORBEQ_MAX_QUEUED); submit again later",
            headers={"Retry-After": str(RETRY_AFTER_SECONDS)},
        )


RETRY_AFTER_SECONDS = 30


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
        raise HTTPException(status_code=404, detail=f"no job {job_id[:64]!r}")
    return job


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

"""Jobs for long work: POST /v1/jobs stores and queues, GET /v1/jobs/{id} reads the store."""
from __future__ import annotations

from fastapi import APIRouter, Depends, HTTPException, Request
from fastapi.exceptions import RequestValidationError

from schemas.jobs import JobStatus, JobSubmission
from service.jobs import JOBS_PATH, find_post_route, request_key, validation_errors
from service.runner import JobRunner
from service.store import Job, Store

router = APIRouter(tags=["jobs"])


def get_store(request: Request) -> Store:
    return request.app.state.store


def get_runner(request: Request) -> JobRunner:
    return request.app.state.runner


def job_status(job: Job) -> JobStatus:
    return JobStatus(
        id=job.id,
        path=job.path,
        state=job.state,
        progress=round(job.progress, 2),
        result=job.result if job.state == "done" else None,
        error=job.error if job.state == "failed" else None,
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
                    "msg": f"no POST route {submission.path!r} to run as a job (see /openapi.json)",
                    "type": "value_error.path",
                }
            ]
        )
    errors = validation_errors(route, submission.request)
    if errors:
        raise RequestValidationError(
            [{**e, "loc": ("body", "request", *e.get("loc", ()))} for e in errors]
        )
    return submission


@router.post(JOBS_PATH, status_code=202, response_model=JobStatus, summary="Run a request as a job")
def submit_job(
    request: Request,
    submission: JobSubmission = Depends(checked_submission),
    store: Store = Depends(get_store),
    runner: JobRunner = Depends(get_runner),
) -> JobStatus:
    """Answers 202 with the job's `id`. The same request again gives the same job (and, once done, its stored result)."""
    key = request_key(submission.path, submission.request, request.app.version)
    job, fresh = store.submit(key, submission.path, submission.request)
    if fresh:
        runner.wake()
    return job_status(job)


@router.get(
    JOBS_PATH + "/{job_id}",
    response_model=JobStatus,
    summary="State, progress and result of a job",
    responses={404: {"description": "No such job"}},
)
def get_job(job_id: str, store: Store = Depends(get_store)) -> JobStatus:
    job = store.get(job_id) if len(job_id) <= 64 else None
    if job is None:
        raise HTTPException(status_code=404, detail=f"no job {job_id!r}")
    return job_status(job)

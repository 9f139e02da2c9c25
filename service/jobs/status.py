"""What a job is, as the API tells it: the `JobStatus` of a stored job."""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

from schemas.jobs import JobState, JobStatus
from service.store import Job

if TYPE_CHECKING:
    from service.cost import Estimate


def job_status(job: Job, estimate: Estimate | None = None) -> JobStatus:
    """What GET /v1/jobs/{id} answers of `job`; with `estimate`, its estimated seconds (the answer at submit)."""
    return JobStatus(
        id=job.id,
        path=job.path,
        state=cast(JobState, job.state),
        progress=round(job.progress, 2),
        result=job.result if job.state == "done" else None,
        error=job.error if job.state in ("failed", "cancelled") else None,
        status_code=job.status_code,
        attempts=job.attempts,
        created=job.created,
        updated=job.updated,
        estimate_seconds=None if estimate is None else round(estimate.seconds, 3),
        from_store=job.from_store,
    )

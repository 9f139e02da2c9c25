"""The limits every job obeys, however it is made: submitted (POST /v1/jobs) or a synchronous request handed off.

- Its estimate (this machine's seconds) beyond the job time limit (`ORBEQ_JOB_SECONDS`) is refused: 413, and so is
  one no engine reaches (an infinite estimate: a chain of six spatial bodies), saying so.
- A job that would wait beside `ORBEQ_MAX_QUEUED` queued ones is refused: 429 with Retry-After. The count and the
  insert are one transaction (`Store.submit`), so concurrent submissions never pass the limit.
- At most `ORBEQ_MAX_RUNNING` run at once on a server: the runner dispatches within it, and a handed-off solve
  becomes a running job only within it (`JobRunner.adopt`); otherwise it waits, queued, like any other job.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from service.settings import Settings
from service.store import Job, QueueFull, Store

if TYPE_CHECKING:
    from service.cost import Estimate

RETRY_AFTER_SECONDS = 30
"""What a 429 for a full queue tells the client to wait."""


class OverLimit(Exception):
    """A job the limits refuse: `status_code` 413 (over the job time limit) or 429 (the queue is full)."""

    def __init__(self, status_code: int, detail: str, headers: dict[str, str] | None = None):
        super().__init__(detail)
        self.status_code, self.detail, self.headers = status_code, detail, headers or {}


def check_estimate(estimate: Estimate | None, settings: Settings) -> None:
    """`OverLimit` (413) when the estimate passes the job time limit, or is infinite (no engine reaches it)."""
    if estimate is not None and math.isinf(estimate.seconds):
        raise out_of_reach(estimate)
    if estimate is not None and estimate.seconds > settings.job_seconds:
        raise OverLimit(
            413,
            f"{estimate.what} would take about {estimate.seconds:.3g} s, more than the job time limit of "
            f"{settings.job_seconds:g} s (ORBEQ_JOB_SECONDS): split it into smaller requests",
        )


def out_of_reach(estimate: Estimate) -> OverLimit:
    """The 413 of a request no engine reaches (an infinite estimate), synchronous or as a job: no job is suggested."""
    return OverLimit(
        413,
        f"{estimate.what} is out of reach of every engine (no measured solve of such a chain has finished): "
        f"it is not run, as a job either",
    )


def queue_full(settings: Settings) -> OverLimit:
    """The 429 of a full queue."""
    return OverLimit(
        429,
        f"{settings.max_queued} jobs are already waiting (ORBEQ_MAX_QUEUED); submit again later",
        {"Retry-After": str(RETRY_AFTER_SECONDS)},
    )


def submit_within_limits(
    store: Store, settings: Settings, key: str, path: str, request: Any, answer_key: str | None
) -> tuple[Job, bool]:
    """`store.submit` with the queue limit counted in the same transaction; `OverLimit` (429) when it is full."""
    try:
        return store.submit(key, path, request, answer_key=answer_key, max_queued=settings.max_queued)
    except QueueFull:
        raise queue_full(settings) from None

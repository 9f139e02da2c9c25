"""Jobs at the edge: a submission and the state of a job."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

JobState = Literal["queued", "running", "done", "failed", "cancelled"]
"""`done`, `failed` and `cancelled` are final; submitting the same request after `failed` or `cancelled` runs it anew."""


class JobSubmission(BaseModel):
    """POST /v1/jobs: run `request` on `path` in the background."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "path": "/v1/cylindrical-precession/stability",
                    "request": {"alpha": "6/5", "eccentricity": "0.1"},
                }
            ]
        },
    )

    path: str = Field(
        pattern=r"^/v1/[A-Za-z0-9/_\-]{1,200}$",
        max_length=204,
        description="A POST path of this API, e.g. /v1/two-body/equilibria.",
    )
    request: dict[str, Any] = Field(description="The body that path takes.")


class JobStatus(BaseModel):
    """GET /v1/jobs/{id}: where the job is; when done, `result` is the body the path would have answered."""

    model_config = ConfigDict(extra="forbid")

    id: str = Field(description="the job's id (the same request gives the same job)")
    path: str = Field(description="the POST path the job runs")
    state: JobState = Field(
        description="queued, running, done, failed or cancelled (the last three are final)"
    )
    progress: float = Field(ge=0, le=100, description="Percent done, 0 to 100.")
    result: Any | None = Field(default=None, description="When done: the path's answer.")
    error: Any | None = Field(
        default=None,
        description="When failed: why (the path's error answer, or the runner's, e.g. the time limit). "
        "When cancelled: by what.",
    )
    status_code: int | None = Field(
        default=None, description="HTTP status the path answered (none when it did not)."
    )
    attempts: int = Field(description="Runs started so far (a run cut short by a restart is run again).")
    estimate_seconds: float | None = Field(
        default=None,
        description="In the answer to POST /v1/jobs: the request's estimated seconds on this machine, on the paths "
        "that have an estimate (two-body, chain, atlas). A request over the job time limit, or out of every "
        "engine's reach, is refused at submit (413) with the reason.",
    )
    from_store: bool = Field(
        default=False,
        description="true when the job is done with the stored answer to the same request (asked before, of the "
        "same code): nothing was computed for it",
    )
    created: float = Field(description="Unix time of submission.")
    updated: float = Field(description="Unix time of the last change.")

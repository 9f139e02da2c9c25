"""The jobs tests' application: orbeq's app plus a test-only /v1/test/nap route, and a poller for jobs.

Subprocess tests (restart, Dask, browser) run it through ORBEQ_APP=nap_app:build_app and PYTHONPATH=tests:<repo>."""

from __future__ import annotations

import os
import time

from fastapi import APIRouter, Depends
from pydantic import BaseModel, ConfigDict, Field

from service.app import create_app
from service.budget import Budget
from service.deps import sync_budget
from service.progress import current_progress
from service.settings import Settings

APP_REF = "nap_app:build_app"
"""What ORBEQ_APP names for a subprocess: tests/ is on its PYTHONPATH."""


TESTS_DIR = os.path.dirname(os.path.abspath(__file__))


class Nap(BaseModel):
    model_config = ConfigDict(extra="forbid")
    seconds: float = Field(ge=0, le=60)
    steps: int = Field(default=10, ge=1, le=1000)
    fail: bool = False


nap_router = APIRouter(tags=["test only"])


@nap_router.post("/v1/test/nap")
def nap(body: Nap, budget: Budget = Depends(sync_budget)) -> dict:
    """Sleeps `seconds` in `steps`, reporting progress; over the sync budget it asks for a job."""
    budget.require(body.seconds, "this nap")
    report = current_progress()
    for i in range(body.steps):
        time.sleep(body.seconds / body.steps)
        report((i + 1) / body.steps)
    if body.fail:
        raise RuntimeError("asked to fail")
    return {"slept": body.seconds, "steps": body.steps}


def build_app(settings: Settings | None = None):
    app = create_app(settings)
    app.include_router(nap_router)
    return app


def wait_for(client, job_id: str, timeout: float = 30.0) -> tuple[dict, list[float]]:
    """Poll until done, failed or cancelled; the final answer and the progress values seen."""
    deadline = time.monotonic() + timeout
    seen = []
    while time.monotonic() < deadline:
        answer = client.get(f"/v1/jobs/{job_id}")
        assert answer.status_code == 200, answer.text
        body = answer.json()
        seen.append(body["progress"])
        if body["state"] in ("done", "failed", "cancelled"):
            return body, seen
        time.sleep(0.1)
    raise AssertionError(f"job {job_id} not finished in {timeout} s: {body}")

"""Errors at the edge: every failure gets a clear JSON answer, never a bare 500.

| answer | when | body |
|---|---|---|
| 422 | the body does not validate (wrong type, missing or unknown field, bad JSON) | `{"detail": [{"loc", "msg", "type"}], "message"}` |
| 413 | the request is valid but would run longer than the synchronous budget (`ORBEQ_SYNC_BUDGET`) | `{"detail", "use": "/v1/jobs", "job": {"path"}, "estimated_seconds", "budget_seconds"}` |
| 413, 429 | a job over the job time limit, or the queue full (`service.jobs.limits.OverLimit`; 429 with Retry-After) | `{"detail"}` |
| 500 | a bug; the body says so without a traceback | `{"detail"}` |

A model route that can foresee long work takes the budget as a dependency and raises
`UseAJob` through it; inside a job the budget is unlimited, so the same route then runs:

    @router.post("/v1/atlas")
    def atlas(body: AtlasRequest, budget: Budget = Depends(sync_budget)) -> AtlasAnswer:
        budget.require(estimate_seconds(body), "an atlas of this size")
        ...
"""

from __future__ import annotations

import logging
from typing import Any

from fastapi import FastAPI, Request
from fastapi.encoders import jsonable_encoder
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from groebner.certify import TooClose
from service.budget import UseAJob
from service.jobs import JOBS_PATH
from service.jobs.limits import OverLimit

log = logging.getLogger("orbeq.errors")


QUOTE_CHARS = 64
"""At most this much of any input is quoted back in an error (a field name, a path)."""

MAX_ITEMS = 20


def shorten(text: Any, limit: int = QUOTE_CHARS) -> str:
    """`text` cut to `limit` characters, saying how much was left out."""
    text = str(text)
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text)} characters)"


def _location(loc: Any) -> str:
    return ".".join(str(part) for part in loc) or "body"


def validation_body(errors: list[dict]) -> dict:
    """The 422 body: one item per field (at most 20), and a one-line summary; no input quoted at length."""
    items = [
        {
            "loc": [part if isinstance(part, int) else shorten(part) for part in list(e.get("loc", ()))[:12]],
            "msg": shorten(e.get("msg", ""), 300),
            "type": shorten(e.get("type", "")),
        }
        for e in errors[:MAX_ITEMS]
    ]
    summary = "; ".join(f"{_location(item['loc'])}: {item['msg']}" for item in items[:10])
    return {"detail": items, "message": f"invalid request: {summary}" if summary else "invalid request"}


def use_a_job_body(path: str, exc: UseAJob) -> dict[str, Any]:
    """The 413 body of a request over the synchronous budget on `path`: why, and the job to submit instead."""
    job: dict[str, Any] = {"path": path}
    return jsonable_encoder(
        {
            "detail": f"{exc.reason}. Submit it as a job: POST {JOBS_PATH} with "
            f'{{"path": "{path}", "request": <this body>}}, then GET {JOBS_PATH}/{{id}}.',
            "use": JOBS_PATH,
            "job": job,
            "estimated_seconds": exc.estimated_seconds,
            "budget_seconds": exc.budget_seconds,
        }
    )


def refusal_body(exc: OverLimit | TooClose) -> dict[str, Any]:
    """The body of a refusal a pipeline raises (over a limit, out of reach, too close to a bifurcation): the same
    for the service's answer and `orbeq call`'s."""
    if isinstance(exc, OverLimit):
        return {"detail": exc.detail}
    return {"detail": f"no answer at these parameters: {exc}"}


def install_error_handlers(app: FastAPI) -> None:
    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        return JSONResponse(status_code=422, content=jsonable_encoder(validation_body(list(exc.errors()))))

    @app.exception_handler(UseAJob)
    async def _use_a_job(request: Request, exc: UseAJob) -> JSONResponse:
        return JSONResponse(status_code=exc.status_code, content=use_a_job_body(request.url.path, exc))

    @app.exception_handler(OverLimit)
    async def _over_limit(request: Request, exc: OverLimit) -> JSONResponse:
        return JSONResponse(status_code=exc.status_code, content=refusal_body(exc), headers=exc.headers)

    @app.exception_handler(TooClose)
    async def _too_close(request: Request, exc: TooClose) -> JSONResponse:
        return JSONResponse(status_code=422, content=refusal_body(exc))

    @app.exception_handler(Exception)
    async def _bug(request: Request, exc: Exception) -> JSONResponse:
        if isinstance(exc, MemoryError):  # the process's memory limit (ORBEQ_MEMORY_MB), not a bug
            return JSONResponse(
                status_code=413,
                content={
                    "detail": "this request needed more memory than the limit of its process (ORBEQ_MEMORY_MB)",
                    "use": JOBS_PATH,
                },
            )
        from groebner.invariants import InvariantViolated

        if isinstance(
            exc, InvariantViolated
        ):  # groebner.invariants: the answer contradicts itself, never listed
            log.error("engine invariant violated on %s %s: %s", request.method, request.url.path, exc)
            return JSONResponse(
                status_code=500,
                content={
                    "detail": f"the engine's answer failed its own checks ({exc}); it is refused rather than "
                    "listed. This is a bug of the engine at these parameters: please report the request"
                },
            )
        log.exception("unhandled error on %s %s", request.method, request.url.path)
        return JSONResponse(
            status_code=500,
            content={"detail": f"internal error ({type(exc).__name__}); this is a bug of the service"},
        )

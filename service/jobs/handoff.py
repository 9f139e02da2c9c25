"""A synchronous solve that runs past the budget becomes a job without stopping: the hand-off.

The gate (`service.gate.Isolated`) runs each model request's child process in a `Flight`: a thread that waits for
the child (`service.isolation.run_isolated`) and keeps its outcome. The request waits for it up to the synchronous
budget. Past the budget the flight is handed to the job store (`hand_off`): the request's job (the key POST /v1/jobs
gives the same request) is created and begun at once, held by this server (`JobRunner.adopt`) so that no Dask task
runs it, and the child keeps running, now watched as that job: a cancel kills it, a heartbeat counts its time, and
`ORBEQ_JOB_SECONDS` (counted from the child's start) limits it. Its answer becomes the job's result and a stored
answer. The client gets 202 with the job's URL in `Location`. Nothing is computed twice: the job's run is the solve
that was already running; when the request already had a job, the flight is stopped and that job is pointed to.

A handed-off request is a job like any other and obeys the same limits (`service.jobs.limits`): over the job time
limit it is refused (413), with `ORBEQ_MAX_QUEUED` jobs waiting it is refused (429, Retry-After), and with
`ORBEQ_MAX_RUNNING` jobs running it waits, queued (202), its flight stopped: the runner runs it when a place frees.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import json
import logging
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from fastapi import FastAPI
from fastapi.routing import APIRoute

from service.isolation import OverMemory, OverTime, Stopped, StoppedOnRequest, run_isolated
from service.jobs.execution import JobSupervisor
from service.jobs.identity import answer_key, answer_version, canonical_request, request_key
from service.jobs.in_process import Answer
from service.jobs.limits import OverLimit, check_estimate
from service.jobs.progress_writer import time_limit_message
from service.store import JSON_MEDIA_TYPE, Job

if TYPE_CHECKING:
    from service.cost import Estimate

log = logging.getLogger("orbeq.handoff")


class Watch:
    """The `stop` of a flight's child: before the hand-off the client gone or the synchronous limit passed; after it
    the job's supervisor (cancelled, superseded; a heartbeat to the store)."""

    def __init__(self, gone: threading.Event, limit: float):
        self.gone, self.limit = gone, limit
        self.started = time.monotonic()
        self.job: Callable[[], str | None] | None = None
        self.over_limit = False

    def __call__(self) -> str | None:
        if self.job is not None:
            return self.job()
        if self.gone.is_set():
            return "the client disconnected"
        if time.monotonic() - self.started > self.limit:
            self.over_limit = True
            return f"it ran longer than the synchronous limit of {self.limit:g} s"
        return None


class Flight:
    """`run_isolated(fn, args)` in a thread of its own; its outcome in `future`, its wall time in `seconds`."""

    def __init__(
        self, fn: Callable[..., Any], args: tuple, *, seconds: float, memory_bytes: int | None, watch: Watch
    ):
        self.watch = watch
        # made the run of its request's job by `hand_off`: its child goes on as that job
        self.adopted = False
        self.future: concurrent.futures.Future = concurrent.futures.Future()
        self.started = time.monotonic()
        self.seconds: float | None = None
        self._thread = threading.Thread(
            target=self._run, args=(fn, args, seconds, memory_bytes), name="orbeq-solve", daemon=True
        )
        self._thread.start()

    def _run(self, fn: Callable[..., Any], args: tuple, seconds: float, memory_bytes: int | None) -> None:
        try:
            value = run_isolated(
                fn, args, seconds=seconds, memory_bytes=memory_bytes, stop=self.watch, purpose="request"
            )
        except BaseException as exc:  # noqa: BLE001 - the waiter (the request or the job) decides
            self.seconds = time.monotonic() - self.started
            self.future.set_exception(exc)
            return
        self.seconds = time.monotonic() - self.started
        self.future.set_result(value)

    def stop(self, reason: str) -> None:
        """Kill the flight's child (within `run_isolated`'s check, a quarter of a second), saying why."""
        self.watch.job = lambda: reason

    async def wait(self, timeout: float | None) -> bool:
        """True when the flight ended within `timeout` seconds (None: however long it takes)."""
        waited = asyncio.wrap_future(self.future)
        try:
            await asyncio.wait_for(asyncio.shield(waited), timeout)
        except TimeoutError:
            # the outcome is read from `future`: this wrapper's copy of an exception (a flight stopped after its
            # hand-off) is marked read, so that asyncio does not log it as never retrieved
            waited.add_done_callback(lambda f: f.cancelled() or f.exception())
            return False
        except Exception:  # noqa: BLE001 - it ended, with an exception the caller reads from `future`
            return True
        return True


def media_type_of(headers: list) -> str:
    for name, value in headers:
        if name.lower() == b"content-type":
            return value.decode("latin-1")
    return JSON_MEDIA_TYPE


def _identity(app: FastAPI, route: APIRoute, path: str, body: bytes) -> tuple[Any, str] | None:
    """(request, job key) of a body, None when the route refuses it (the key POST /v1/jobs gives it)."""
    request = json.loads(body)
    canonical = canonical_request(route, request)
    if canonical is None:
        return None
    return request, request_key(path, canonical, answer_version(app))


def hand_off(
    app: FastAPI, route: APIRoute, path: str, body: bytes, flight: Flight, estimate: Estimate | None = None
) -> Job | None:
    """Make `flight` the run of its request's job; the job (to point the client to), None when there is none.

    Runs in a worker thread. The job's limits hold (`OverLimit`, the flight stopped: 413 over the job time limit,
    429 with the queue full); with every running place taken the job waits, queued, and the flight is stopped.
    Nothing is handed off (None) when the body is not a request the route takes, the store cannot be written, or
    this server runs no jobs (`ORBEQ_RUN_JOBS=0`: another server would run it again)."""
    settings, store, runner = app.state.settings, app.state.store, app.state.runner
    if not settings.run_jobs:
        return None
    try:
        identity = _identity(app, route, path, body)
        if identity is None:
            return None
        request, key = identity
        stored = answer_key(app, path, request) if settings.store_results else None
        check_estimate(estimate, settings)
        job, run = runner.adopt(key, path, request, stored)
    except OverLimit as exc:
        flight.stop(f"refused as a job: {exc.detail}")
        raise
    except Exception as exc:  # noqa: BLE001 - no job: the request keeps waiting for its answer
        log.warning("could not hand POST %s over to a job: %s", path, exc)
        return None
    if run is None:  # the request's job is another run: done, running or waiting for a place
        flight.stop(f"the request's job {job.id} ({job.state}) computes it")
        return job
    flight.watch.job = JobSupervisor(store, job.id, run)
    flight.adopted = True
    finished = _Finisher(app, job.id, run, path, stored, settings.job_seconds)
    flight.future.add_done_callback(lambda future: finished(future, flight))
    log.info("POST %s ran past the budget: handed over to job %s", path, job.id)
    return job


class _Finisher:
    """Records the end of a handed-off flight as its job's end (in the flight's thread)."""

    def __init__(
        self, app: FastAPI, job_id: str, run: str, path: str, stored: str | None, job_seconds: float
    ):
        self.app, self.job_id, self.run, self.path = app, job_id, run, path
        self.stored, self.job_seconds = stored, job_seconds

    def __call__(self, future: concurrent.futures.Future, flight: Flight) -> None:
        store, runner = self.app.state.store, self.app.state.runner
        try:
            status, body = self._outcome(future, store)
            if status is not False:
                store.finish(self.job_id, status, body, run=self.run)
        except Exception:  # noqa: BLE001
            log.exception("could not record the end of job %s", self.job_id)
        finally:
            runner.adopted_ended(self.job_id)

    def _outcome(self, future: concurrent.futures.Future, store) -> tuple[Any, Any]:
        """(status code, body) to finish the job with; (False, None) when the store already says what it is."""
        try:
            status, headers, content = future.result()
        except OverTime:
            return None, {"detail": time_limit_message(self.job_seconds)}
        except StoppedOnRequest:
            return False, None  # cancelled or superseded
        except OverMemory as exc:
            return None, {"detail": f"the job {exc}; set ORBEQ_MEMORY_MB to allow more"}
        except Stopped as exc:
            return 500, {"detail": f"job could not run: {str(exc)[:500]}"}
        answer = Answer(status, media_type_of(headers), content)
        if status == 200 and self.stored is not None:
            try:
                store.save_answer(self.stored, self.path, answer.media_type, answer.content)
            except Exception:  # noqa: BLE001 - the job's result is in its row all the same
                pass
        return status, answer.body()

"""How a job runs: the same application, in a child process, on the path it names.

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

import contextvars
import math
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from fastapi import FastAPI

from service.isolation import OverMemory, OverTime, StoppedOnRequest, run_isolated
from service.jobs.app_loading import load_app
from service.jobs.identity import answer_key
from service.jobs.in_process import answer_in_process
from service.jobs.progress_writer import ProgressWriter, time_limit_message
from service.progress import Cancelled, TimeLimitExceeded, reporting_to
from service.store import Store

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


def _leave_thread_pool() -> None:
    """A job may fan out tasks of its own (an atlas does) and wait for them: free its worker slot for them."""
    try:
        from distributed import secede

        secede()
    except Exception:  # not on a Dask worker thread (a direct call): nothing to free
        pass


class JobSupervisor:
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
    cap_bytes: int | None = None,
) -> str:
    """The Dask task: run the job in a child process and record its answer in the store. Returns the final state.

    A stored answer to the same request (same code) finishes the job at once; a 200 answer computed here is stored.
    The child is killed when the job is cancelled or superseded (nothing is recorded: the store already says what
    the job is), and when the job's runs pass `job_seconds` or its memory `memory_bytes`: the job fails, saying so.
    With `fan_out`, an atlas inside the job spreads its points over this worker's Dask scheduler; without (the
    in-process cluster, whose workers are threads of the server), it counts them in its own process. The store is
    opened with the server's cap `cap_bytes` (`ORBEQ_STORE_MB`): the job's result and its stored answer keep within it.
    """
    store = Store(db_path, cap_bytes=cap_bytes)
    job = store.begin(job_id, max_attempts, job_seconds)
    if job is None:
        current = store.get(job_id)
        return current.state if current else "missing"
    _leave_thread_pool()
    seconds = job_seconds - job.spent
    stopped: Cancelled | None = None
    status_code: int | None
    from_store = False
    try:
        from service.atlas_runner import worker_scheduler

        scheduler = worker_scheduler() if fan_out else None
        app = load_app(app_ref)
        key = answer_key(app, job.path, job.request)
        stored = _stored_answer(store, key)
        from_store = stored is not None
        if stored is not None:
            status_code, body = 200, stored.json()
        else:
            kind, value = run_isolated(
                _job_child,
                (app, db_path, job_id, job.run, seconds, job.path, job.request, scheduler),
                seconds=seconds,
                memory_bytes=memory_bytes,
                stop=JobSupervisor(store, job_id, job.run),
                purpose="job",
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
        final = store.finish(job_id, status_code, body, run=job.run, from_store=from_store)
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

"""Runs stored jobs on Dask distributed: an in-process LocalCluster, or the scheduler at ORBEQ_DASK_SCHEDULER.

The store is the truth; this dispatcher only moves jobs from it to Dask. A background thread,
woken on every submission and otherwise every `poll_seconds`:

1. connects to Dask if not connected (retrying, so a scheduler that is down delays jobs but
   loses none: they wait, `queued`, in SQLite);
2. claims the unfinished jobs nobody holds (see `Store.claim`), renewing its own leases;
3. submits to Dask each held job that has no future yet.

A task records its own answer in the store (`service.jobs.execute_job`); when a task ends
without one (its worker died, the connection broke) the job is queued again, up to
`max_attempts` runs. On a clean shutdown claims are released; on a crash they lapse, or are
taken over at once by the next server on this machine that sees the owning process gone.

Cancelling and the time limit go through the store, not through Dask: a task whose job was
cancelled before it began does nothing; a running one computes in a child process
(`service.isolation`) that is killed within a second of the cancel, or when the job's runs pass
`ORBEQ_JOB_SECONDS`. At most `ORBEQ_MAX_RUNNING` jobs run at once, counting the solves handed over by
synchronous requests (`adopt`): a dispatch reserves its places under the same lock as an adoption, and the rest
wait, `queued`. The in-process cluster (`service.local_cluster`) answers no HTTP unless ORBEQ_DASK_DASHBOARD names
an address for its dashboard.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass
from typing import Any

from service.jobs import execute_job
from service.jobs.limits import submit_within_limits
from service.local_cluster import QUIET_DASK as QUIET_DASK  # bench/atlas.py reads it here
from service.local_cluster import start_local_cluster
from service.settings import Settings
from service.store import Job, Store, owner_id

log = logging.getLogger("orbeq.runner")

RESERVED = object()
"""The future of a job being dispatched: its place among the running ones is taken before Dask is asked."""


@dataclass(frozen=True)
class RunnerStatus:
    state: str  # "disabled", "idle" (not connected yet), "connected", "unreachable", "stopped"
    scheduler: str | None
    running: int
    error: str | None = None


class JobRunner:
    """The dispatcher thread between the SQLite store and a Dask cluster."""

    def __init__(self, store: Store, settings: Settings):
        self.store, self.settings = store, settings
        self.owner = owner_id()
        self._futures: dict[str, object] = {}
        self._adopted: set[str] = set()  # jobs whose solve runs here already (`adopt`): never dispatched
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._client = None
        self._cluster = None
        self._error: str | None = None
        self._started = False

    # --- lifecycle ------------------------------------------------------------------------

    def start(self) -> None:
        if not self.settings.run_jobs or self._thread is not None:
            return
        self._thread = threading.Thread(target=self._loop, name="orbeq-job-dispatcher", daemon=True)
        self._thread.start()

    def wake(self) -> None:
        """A job was submitted: dispatch now rather than at the next poll."""
        if self.settings.run_jobs and self._thread is None:
            self.start()
        self._wake.set()

    def close(self, timeout: float = 10.0) -> None:
        """Stop dispatching, give back the claims, disconnect from Dask."""
        self._stop.set()
        self._wake.set()
        if self._thread is not None:
            self._thread.join(timeout)
        try:
            self.store.release(self.owner)
        except Exception:
            log.exception("could not release job claims")
        self._disconnect()

    def status(self) -> RunnerStatus:
        if not self.settings.run_jobs:
            state = "disabled"
        elif self._stop.is_set():
            state = "stopped"
        elif self._client is not None:
            state = "connected"
        elif self._error is not None:
            state = "unreachable"
        else:
            state = "idle"
        with self._lock:
            running = self._running()
        return RunnerStatus(
            state, self.settings.dask_scheduler or "in-process LocalCluster", running, self._error
        )

    # --- solves handed over by synchronous requests ---------------------------------------

    def adopt(self, key: str, path: str, request: Any, answer_key: str | None) -> tuple[Job, str | None]:
        """A synchronous solve already running in this server becomes the job of its request: (job, run token).

        The job is created (or queued anew) within the queue limit (`OverLimit`, 429, when it is full) and, when fewer
        than `ORBEQ_MAX_RUNNING` jobs run here, begun at once under this runner's lock, held by this server, and never
        handed to Dask: the solve that runs is its run (`adopted_ended` when it ends). The token is None when nothing
        was adopted: the request had a job already (queued, running or done), or no place is free and its job waits,
        queued; the caller points to that job and stops the solve.
        """
        with self._lock:
            job, fresh = submit_within_limits(self.store, self.settings, key, path, request, answer_key)
            if not fresh:
                return job, None
            if self._running() >= self.settings.max_running:
                self._wake.set()  # it waits for a place like any submitted job
                return job, None
            begun = self.store.begin(job.id, self.settings.max_attempts, self.settings.job_seconds)
            if begun is None:
                return self.store.get(job.id) or job, None
            self._adopted.add(job.id)
            self.store.claim(self.owner, self.settings.lease_seconds)  # held by this server from now on
        return begun, begun.run

    def _running(self) -> int:
        """Jobs running here: dispatched (or being dispatched) and adopted (under the lock)."""
        return len(self._futures) + len(self._adopted)

    def adopted_ended(self, job_id: str) -> None:
        """The adopted solve of `job_id` has ended (its answer is recorded)."""
        with self._lock:
            self._adopted.discard(job_id)
        self._wake.set()

    # --- the loop -------------------------------------------------------------------------

    def _loop(self) -> None:
        backoff = self.settings.poll_seconds
        while not self._stop.is_set():
            try:
                self._dispatch()
                self._error = None
                backoff = self.settings.poll_seconds
            except Exception as exc:
                self._error = f"{type(exc).__name__}: {exc}"
                log.warning("job dispatch failed (%s); retrying in %.1f s", self._error, backoff)
                if self._client is not None and getattr(self._client, "status", "running") != "running":
                    self._disconnect()
                backoff = min(10.0, backoff * 2)
            self._wake.wait(backoff)
            self._wake.clear()

    def _dispatch(self) -> None:
        """One pass: claim, reserve, submit; a pass that completes clears the last error (the present state)."""
        held = self.store.claim(self.owner, self.settings.lease_seconds)
        todo = self._reserve(held)
        try:
            if todo:
                self._submit(self._connect(), todo)
        finally:
            self._release_reserved(todo)

    def _reserve(self, held: list[Job]) -> list[Job]:
        """The held jobs to dispatch now, their places among the running ones taken (`RESERVED`)."""
        with self._lock:
            room = max(0, self.settings.max_running - self._running())
            todo = [job for job in held if job.id not in self._futures and job.id not in self._adopted][:room]
            for job in todo:
                self._futures[job.id] = RESERVED
        return todo

    def _release_reserved(self, jobs: list[Job]) -> None:
        """Give back the places of `jobs` that were never handed to Dask."""
        with self._lock:
            for job in jobs:
                if self._futures.get(job.id) is RESERVED:
                    del self._futures[job.id]

    def _submit(self, client, todo: list[Job]) -> None:
        """Hand each job of `todo` (reserved) to Dask."""
        for job in todo:
            if self._stop.is_set():
                return
            future = client.submit(
                execute_job,
                job.id,
                str(self.store.path.resolve()),
                self.settings.app_ref,
                self.settings.max_attempts,
                self.settings.job_seconds,
                self.settings.memory_bytes,
                bool(self.settings.dask_scheduler),
                self.settings.store_bytes,
                key=f"orbeq-job-{job.id}-{time.time_ns()}",
                pure=False,
            )
            with self._lock:
                self._futures[job.id] = future
            future.add_done_callback(lambda f, job_id=job.id: self._done(job_id, f))

    def _done(self, job_id: str, future) -> None:
        with self._lock:
            if self._futures.get(job_id) is future:
                del self._futures[job_id]
        if self._stop.is_set():
            return
        try:
            if future.status == "finished":
                return  # the task recorded its answer itself
            if future.status == "cancelled":
                reason = "the Dask task was cancelled"
            else:
                reason = repr(future.exception(timeout=5))
        except Exception as exc:
            reason = f"{type(exc).__name__}: {exc}"
        log.warning("job %s ended without an answer: %s", job_id, reason)
        try:
            self.store.interrupted(job_id, reason, self.settings.max_attempts)
        except Exception:
            log.exception("could not record the interruption of job %s", job_id)
        self._wake.set()

    # --- Dask -----------------------------------------------------------------------------

    def _connect(self):
        if self._client is not None:
            return self._client
        from distributed import Client

        if self.settings.dask_scheduler:
            client = Client(self.settings.dask_scheduler, timeout="5s", set_as_default=False)
        else:
            threads = max(self.settings.max_running, self.settings.dask_threads)
            self._cluster = start_local_cluster(threads, self.settings.dask_dashboard)
            client = Client(self._cluster, set_as_default=False)
        self._client, self._error = client, None
        return client

    def _disconnect(self) -> None:
        client, cluster = self._client, self._cluster
        self._client = self._cluster = None
        with self._lock:
            self._futures.clear()
        for closable in (client, cluster):
            if closable is not None:
                try:
                    closable.close(timeout=5) if closable is client else closable.close()
                except Exception:
                    pass

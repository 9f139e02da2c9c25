"""A job run's progress, written to its row in the SQLite file, and the reasons it must stop."""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from service.progress import Cancelled, TimeLimitExceeded
from service.store import Store


class ProgressWriter:
    """A job run's progress callback: writes percentages to its row a few times a second, and stops the run.

    `check()` (called by every report, and by `service.progress.check_cancelled`) raises
    `TimeLimitExceeded` once the run is older than `seconds`, and `Cancelled` once the store
    says the job was cancelled or is no longer this run's (the store is read at most every
    `check_interval` seconds). Once stopped, every later call raises again, so work that
    swallowed one exception still stops at its next report.
    """

    def __init__(
        self,
        store: Store,
        job_id: str,
        run: str | None = None,
        seconds: float = math.inf,
        min_interval: float = 0.2,
        min_step: float = 0.5,
        check_interval: float = 0.5,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.store, self.job_id, self.run = store, job_id, run
        self.seconds = seconds
        self.min_interval, self.min_step, self.check_interval = min_interval, min_step, check_interval
        self._clock = clock
        self.started = clock()
        self.stopped: Cancelled | None = None
        self._last_percent = 0.0
        self._last_time = -math.inf
        self._last_check = -math.inf

    def check(self) -> None:
        """Raise when this run must stop; otherwise return at once."""
        if self.stopped is None:
            self.stopped = self._reason_to_stop()
        if self.stopped is not None:
            raise type(self.stopped)(*self.stopped.args)

    def _reason_to_stop(self) -> Cancelled | None:
        now = self._clock()
        if now - self.started > self.seconds:
            return TimeLimitExceeded(time_limit_message(self.seconds))
        if now - self._last_check < self.check_interval:
            return None
        self._last_check = now
        try:
            found = self.store.run_state(self.job_id)
        except Exception:  # an unreadable store is no reason to throw the work away
            return None
        if found is None:
            return Cancelled(f"job {self.job_id} is gone from the store")
        state, run = found
        if state == "cancelled":
            return Cancelled(f"job {self.job_id} was cancelled")
        if self.run is not None and (state != "running" or run != self.run):
            return Cancelled(f"this run of job {self.job_id} was superseded (the job is {state})")
        return None

    def __call__(self, fraction: float) -> None:
        self.check()
        try:
            percent = 100.0 * min(1.0, max(0.0, float(fraction)))
        except (TypeError, ValueError):
            return
        now = self._clock()
        if percent - self._last_percent < self.min_step:
            return
        if now - self._last_time < self.min_interval and percent < 100.0:
            return
        self._last_percent, self._last_time = percent, now
        try:
            self.store.report(self.job_id, min(percent, 99.0), self.run)
        except Exception:  # progress is advice: never let it break the computation
            pass


def time_limit_message(seconds: float) -> str:
    return (
        f"the job ran longer than its time limit of {seconds:g} s and was stopped; set ORBEQ_JOB_SECONDS "
        "to more seconds in the server's environment to allow longer jobs"
    )

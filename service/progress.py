"""Progress of the work under way: library code takes a callback, the job runner supplies it.

Inside a job the callback is also where the job is stopped: it raises `Cancelled` when the job
was cancelled (`POST /v1/jobs/{id}/cancel`) and `TimeLimitExceeded` when it has run longer than
`ORBEQ_JOB_SECONDS`, at its next progress report (or `check_cancelled()` call). That is the polite
way; the job's child process is also killed from outside (`service.jobs.execute_job`), so a step that
reports nothing, such as one Groebner basis computation in FLINT, is stopped all the same.

Every computation asks for its callback before it starts, so this is also where the server refuses to compute:
inside `no_computing` (the gate's context for the server process's side of a request) `current_progress` raises
`ComputingInServer` instead of letting a solve run outside a killable child.
"""

from __future__ import annotations

import contextvars
from collections.abc import Callable, Iterator
from contextlib import contextmanager

Progress = Callable[[float], None]
"""Called with the fraction done, 0.0 to 1.0; inside a job it may raise `Cancelled`."""

_current: contextvars.ContextVar[Progress | None] = contextvars.ContextVar("orbeq_progress", default=None)
_forbidden: contextvars.ContextVar[str | None] = contextvars.ContextVar("orbeq_no_computing", default=None)


class Cancelled(Exception):
    """The job this work runs in was cancelled, or its run superseded: stop; no answer is recorded."""


class TimeLimitExceeded(Cancelled):
    """The job ran longer than its time limit (ORBEQ_JOB_SECONDS): stop; the job fails with this message."""


class ComputingInServer(RuntimeError):
    """A computation was about to start where none may run (the server process): refused, a bug of the gate."""


def _ignore(fraction: float) -> None:
    return None


def _allowed() -> None:
    """Raise `ComputingInServer` inside `no_computing`."""
    where = _forbidden.get()
    if where is not None:
        raise ComputingInServer(f"a computation was about to start {where}; it was refused")


def current_progress() -> Progress:
    """The callback of the job running in this context, or one that ignores reports; `ComputingInServer` where
    nothing may compute (`no_computing`)."""
    _allowed()
    return _current.get() or _ignore


@contextmanager
def no_computing(where: str) -> Iterator[None]:
    """Refuse every computation started in this context (`current_progress` raises `ComputingInServer`)."""
    token = _forbidden.set(where)
    try:
        yield
    finally:
        _forbidden.reset(token)


def check_cancelled() -> None:
    """Raise `Cancelled` (or `TimeLimitExceeded`) when the job running in this context must stop; a no-op outside a job.

    For long loops that have no fraction to report between steps.
    """
    _allowed()
    check = getattr(_current.get(), "check", None)
    if check is not None:
        check()


@contextmanager
def reporting_to(callback: Progress) -> Iterator[None]:
    """Route the progress reports made in this context to `callback` (and `check_cancelled` to its `check`)."""
    token = _current.set(callback)
    try:
        yield
    finally:
        _current.reset(token)

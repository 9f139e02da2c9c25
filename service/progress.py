"""Progress of the work under way: library code takes a callback, the job runner supplies it."""
from __future__ import annotations

import contextvars
from collections.abc import Callable, Iterator
from contextlib import contextmanager

Progress = Callable[[float], None]
"""Called with the fraction done, 0.0 to 1.0."""

_current: contextvars.ContextVar[Progress | None] = contextvars.ContextVar("orbeq_progress", default=None)


def _ignore(fraction: float) -> None:
    return None


def current_progress() -> Progress:
    """The callback of the job running in this context, or one that ignores reports."""
    return _current.get() or _ignore


@contextmanager
def reporting_to(callback: Progress) -> Iterator[None]:
    """Route the progress reports made in this context to `callback`."""
    token = _current.set(callback)
    try:
        yield
    finally:
        _current.reset(token)

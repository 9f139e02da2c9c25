"""Counting atlas points: from the point store first, the rest inline or on the Dask cluster, each stored at once.

`PointCounter` is the `count_many` of `mechanics.atlas.grid.compute_atlas`. With a Dask client the missing points are
cut into runs of grid neighbours, one task each (`mechanics.models.count_points`, exact parameters as strings),
collected as they finish; without one they are counted in this thread. After each point the progress callback runs,
and while points run `check_cancelled` every 0.1 s: inside a job they raise `service.progress.Cancelled` when the job
was cancelled (or ran out of time), and then the outstanding tasks are cancelled too. A point is stored before that
check, so every finished point (every finished run's, on Dask) is kept.
"""

from __future__ import annotations

import contextvars
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from fractions import Fraction

from mechanics.atlas.spec import PointCount
from mechanics.models import MODELS, collector_paused, count_points
from service.atlas_store import PointStore
from service.progress import check_cancelled


class PointCounter:
    """count_many over a store (may be None) and a Dask client (None: inline); with `margins`, stored points without
    margins are counted again."""

    def __init__(self, model: str, store: PointStore | None = None, client=None, margins: bool = False):
        self.model, self.store, self.client, self.margins = model, store, client, margins
        self.computed = 0
        self.cached = 0

    def __call__(
        self, batch: Sequence[Mapping[str, Fraction]], on_done: Callable[[int, int], None]
    ) -> list[PointCount]:
        out: list[PointCount | None] = (
            self.store.get_many(self.model, batch, self.margins) if self.store else [None] * len(batch)
        )
        todo = [i for i, r in enumerate(out) if r is None]
        self.cached += len(batch) - len(todo)
        done = len(batch) - len(todo)
        on_done(done, len(batch))

        def record(i: int, result: PointCount) -> None:
            nonlocal done
            out[i] = result
            self.computed += 1
            if self.store:
                self.store.put(self.model, batch[i], result)
            done += 1
            on_done(done, len(batch))

        if self.client is None or len(todo) <= 1:
            for i in todo:
                with collector_paused():
                    result = MODELS[self.model].count(batch[i])
                record(i, result)
        else:
            self._on_dask(batch, todo, record)
        return out  # type: ignore[return-value]

    def _on_dask(self, batch, todo: list[int], record: Callable[[int, PointCount], None]) -> None:
        from distributed import as_completed

        runs = runs_of(todo)
        texts = [[{k: str(v) for k, v in batch[i].items()} for i in run] for run in runs]
        futures = self.client.map(count_points, [self.model] * len(runs), texts, pure=False)
        position = {f.key: run for f, run in zip(futures, runs)}
        finished = as_completed(futures, loop=self.client.loop)
        try:
            while not finished.is_empty():
                if not finished.has_ready():
                    check_cancelled()  # a cancel is seen while the points run, not only when one finishes
                    time.sleep(0.1)
                    continue
                for future in finished.next_batch(block=False):
                    for i, result in zip(position[future.key], future.result()):
                        record(i, PointCount.from_dict(result))
        except BaseException:
            self.client.cancel(futures)
            raise


POINTS_PER_TASK = 8
"""At most this many grid neighbours make one Dask task: the scheduler's and client's share per point falls (about 12 ms
of the driver's CPU per task, competing with the workers for the cores), and neighbours meet each other's kept strata
in the same worker; with few points, tasks shrink to keep every worker busy."""


def runs_of(todo: Sequence[int]) -> list[list[int]]:
    """The points in order, cut into runs of up to POINTS_PER_TASK, at least 16 runs while there are 16 points."""
    size = max(1, min(POINTS_PER_TASK, len(todo) // 16))
    return [list(todo[k : k + size]) for k in range(0, len(todo), size)]


_job_scheduler: contextvars.ContextVar[str | None] = contextvars.ContextVar(
    "orbeq_job_scheduler", default=None
)


@contextmanager
def job_scheduler_is(address: str | None) -> Iterator[None]:
    """Inside a job's child process: the scheduler its atlas may spread points over (None: count them here)."""
    token = _job_scheduler.set(address)
    try:
        yield
    finally:
        _job_scheduler.reset(token)


def job_scheduler() -> str | None:
    """The scheduler the job running in this context may spread its points over (`job_scheduler_is`), or None."""
    return _job_scheduler.get()


def worker_scheduler() -> str | None:
    """The scheduler address of the Dask worker running this task, if any (a job runs on one)."""
    try:
        from distributed import get_worker

        return get_worker().scheduler.address
    except (ImportError, ValueError):  # no Dask, or not inside a task
        return None


@contextmanager
def cluster_client(address: str | None) -> Iterator[object]:
    """A client of the scheduler at `address` for the duration of an atlas; None when there is no cluster."""
    if address is None:
        yield None
        return
    from distributed import Client

    client = Client(address, set_as_default=False, timeout="10s")
    try:
        yield client
    finally:
        client.close()

"""The computing slots of the gate, given to waiting requests by their expected start: arrival plus estimate.

`ORBEQ_SYNC_WORKERS` children compute synchronous requests at once; the rest wait for a slot up to `ORBEQ_SYNC_WAIT`
seconds (then 429). A freed slot goes to the waiter with the smallest key `arrival + estimate` (this machine's
seconds, `service.cost.request_estimate`; `UNKNOWN_SECONDS` for a path without one): under load a 0.1 s request no
longer waits behind a queue of 5 s ones, and a long request is passed over only by requests that arrived less than
its estimate after it, so none waits longer than its own estimate for being long. Ties go to the earlier arrival.

Everything runs on the server's event loop: a waiter holds no thread (threads answer /healthz).

>>> import asyncio
>>> async def order() -> list[str]:
...     slots, served = Slots(1), []
...     assert await slots.acquire(0.0, wait=1)  # the one slot, taken
...     async def wait_for(name: str, estimate: float) -> None:
...         if await slots.acquire(estimate, wait=5):
...             served.append(name)
...             slots.release()
...     waiters = [asyncio.create_task(wait_for(n, e)) for n, e in (("slow", 8.0), ("cheap", 0.1), ("mid", 2.0))]
...     await asyncio.sleep(0.01)
...     slots.release()
...     await asyncio.gather(*waiters)
...     return served
>>> asyncio.run(order())
['cheap', 'mid', 'slow']
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
import threading
import time
from collections.abc import Callable

UNKNOWN_SECONDS = 1.0
"""The estimate of a request on a path without one (a rigid body, a precession chart): a second."""


class Slots:
    """`count` slots; `acquire` waits for one in the order of expected start (module docstring). Thread-safe: a
    waiter is woken on its own event loop (a test client may run each request on a loop of its own)."""

    def __init__(self, count: int, clock: Callable[[], float] = time.monotonic):
        self._free, self._clock = count, clock
        self._waiting: list[tuple[float, int, asyncio.Future[None]]] = []
        self._order = itertools.count()
        self._lock = threading.Lock()

    @property
    def waiting(self) -> int:
        """Requests waiting for a slot now."""
        with self._lock:
            return self._pending()

    def _pending(self) -> int:
        return sum(1 for *_, future in self._waiting if not future.done())

    async def acquire(self, estimate: float | None, wait: float) -> bool:
        """A slot within `wait` seconds (True), else False; `estimate` (seconds, None: unknown) orders the waiters."""
        seconds = UNKNOWN_SECONDS if estimate is None else max(0.0, estimate)
        with self._lock:
            if self._free > 0 and not self._pending():
                self._free -= 1
                return True
            future: asyncio.Future[None] = asyncio.get_running_loop().create_future()
            heapq.heappush(self._waiting, (self._clock() + seconds, next(self._order), future))
        try:
            await asyncio.wait_for(asyncio.shield(future), wait)
        except TimeoutError:
            if future.done():  # given the slot as the wait ran out: it is this request's
                return True
            future.cancel()
            return False
        except BaseException:  # the request was cancelled (its clients gone): a slot given to it goes back
            if future.done() and not future.cancelled():
                self.release()
            else:
                future.cancel()
            raise
        return True

    def release(self) -> None:
        """Give the slot to the first waiter still waiting (on its own loop), or free it."""
        while True:
            with self._lock:
                while self._waiting and self._waiting[0][2].done():
                    heapq.heappop(self._waiting)
                if not self._waiting:
                    self._free += 1
                    return
                *_, future = heapq.heappop(self._waiting)
            try:
                future.get_loop().call_soon_threadsafe(self._grant, future)
                return
            except RuntimeError:  # its loop is closed: that waiter is gone, the next one gets the slot
                continue

    def _grant(self, future: asyncio.Future[None]) -> None:
        """On the waiter's loop: the slot is its, unless it stopped waiting meanwhile (then it passes on)."""
        if future.done():
            self.release()
        else:
            future.set_result(None)

"""Identical concurrent synchronous requests share one computation: the first computes, the others wait for it.

Requests are identical when their fingerprints are: the same path (with its query), content type and body bytes,
under the same answer version (a changed engine computes anew).
While one is computed (`InFlight.answer`), the next identical ones start no child and take no slot: they wait for
its answer, whatever it is (200, 202 with the job it became, 413, 429), and are answered the same. The computation
is stopped for a disconnected client only once every client waiting for it has gone (`Audience`). All of this runs
on the event loop, so the table of computations needs no lock.

An answer the table is told to keep (`keep`: the gate keeps its 200s) stays in it `linger` seconds after it is
given, for the identical requests that come meanwhile: the stored-answer middleware writes an answer to the store
only after the gate has given it, so without the linger an identical request in between would find neither the
store's copy nor the computation, and start a second child.
"""

from __future__ import annotations

import asyncio
import hashlib
import threading
from collections.abc import Awaitable, Callable
from typing import Generic, TypeVar

from starlette.types import Receive

T = TypeVar("T")


def request_fingerprint(path: str, content_type: str, body: bytes, version: str = "") -> str:
    """The identity of a request's bytes: its path (and query), its content type and its body, under `version`
    (`service.jobs.answer_version`)."""
    digest = hashlib.sha256()
    for part in (path.encode("utf-8"), content_type.encode("latin-1"), body, version.encode("utf-8")):
        digest.update(len(part).to_bytes(8, "big") + part)
    return digest.hexdigest()


class Audience:
    """The clients waiting for one computation; `gone` is set once every one of them has disconnected."""

    def __init__(self) -> None:
        self.gone = threading.Event()
        self.present = 0

    def attend(self, receive: Receive) -> asyncio.Future:
        """Count one more client, and watch `receive` for its disconnection; cancel the watcher when answered."""
        self.present += 1

        async def watch() -> None:
            while True:
                message = await receive()
                if message["type"] == "http.disconnect":
                    self._leave()
                    return

        return asyncio.ensure_future(watch())

    def _leave(self) -> None:
        self.present -= 1
        if self.present <= 0:
            self.gone.set()


class _Shared(Generic[T]):
    """One computation in flight: the clients waiting for it and its outcome."""

    def __init__(self) -> None:
        self.audience = Audience()
        self.outcome: asyncio.Future[T] = asyncio.get_running_loop().create_future()
        self.outcome.add_done_callback(_retrieved)
        self.joined = 0


def _retrieved(future: asyncio.Future) -> None:
    """Read a failed outcome nobody joined (asyncio would log it as never retrieved)."""
    if not future.cancelled():
        future.exception()


class InFlight(Generic[T]):
    """The computations in flight on one event loop, by request fingerprint; an answer `keep` accepts lingers in the
    table `linger` seconds after it is given (module docstring)."""

    def __init__(self, linger: float = 0.0, keep: Callable[[T], bool] | None = None) -> None:
        self._by_key: dict[str, _Shared[T]] = {}
        self.linger, self.keep = linger, keep

    def _forget(self, key: str, shared: _Shared[T]) -> None:
        if self._by_key.get(key) is shared:
            del self._by_key[key]

    def joined(self, key: str) -> int:
        """Clients waiting for the computation of `key` besides the one computing it (0 when none runs)."""
        shared = self._by_key.get(key)
        return 0 if shared is None else shared.joined

    async def answer(self, key: str, receive: Receive, compute: Callable[[Audience], Awaitable[T]]) -> T:
        """The answer of `compute(audience)`, computed once for every identical request that comes meanwhile."""
        shared = self._by_key.get(key)
        if shared is not None:
            shared.joined += 1
            watcher = shared.audience.attend(receive)
            try:
                return await asyncio.shield(shared.outcome)
            finally:
                watcher.cancel()
        shared = _Shared()
        self._by_key[key] = shared
        watcher = shared.audience.attend(receive)
        try:
            result = await compute(shared.audience)
        except asyncio.CancelledError:
            self._forget(key, shared)
            shared.outcome.cancel()
            raise
        except BaseException as exc:
            self._forget(key, shared)
            shared.outcome.set_exception(exc)
            raise
        finally:
            watcher.cancel()
        shared.outcome.set_result(result)
        if self.linger > 0 and self.keep is not None and self.keep(result):
            asyncio.get_running_loop().call_later(self.linger, self._forget, key, shared)
        else:
            self._forget(key, shared)
        return result

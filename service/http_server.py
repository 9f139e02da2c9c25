"""The HTTP server's own limits: a connection that does not finish its request headers in time is closed.

uvicorn's h11 protocol waits for request headers as long as bytes keep coming (and its keep-alive timer stops at
the first byte), so a client sending a byte every few seconds (slowloris) holds a connection, and a file
descriptor, for ever. `HeaderTimeout` closes a connection whose request head is not complete within
`ORBEQ_HEADER_SECONDS` of the connection or of the previous response; `server_options` gives `uvicorn.run` it and
the keep-alive timeout.
"""

from __future__ import annotations

import asyncio
from typing import Any

import h11
from uvicorn.protocols.http.h11_impl import H11Protocol

from service.settings import Settings

DEFAULT_HEADER_SECONDS = 10.0


class HeaderTimeout(H11Protocol):
    """uvicorn's h11 protocol, closing a connection whose request headers take longer than `header_seconds`."""

    header_seconds = DEFAULT_HEADER_SECONDS

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        """The connection is open: its first request's headers are due within `header_seconds`."""
        self._header_timer: asyncio.TimerHandle | None = None
        super().connection_made(transport)
        self._watch_headers()

    def data_received(self, data: bytes) -> None:
        """Bytes in: the timer runs while a request head is still incomplete, and stops once it is complete."""
        super().data_received(data)
        self._watch_headers()

    def on_response_complete(self) -> None:
        """A response is out: the next request's headers are due within `header_seconds`."""
        super().on_response_complete()
        self._watch_headers()

    def connection_lost(self, exc: Exception | None) -> None:
        self._stop_timer()
        super().connection_lost(exc)

    def _watch_headers(self) -> None:
        """Arm the timer while the client owes a request head (h11's IDLE), stop it otherwise."""
        if self.transport is None or self.transport.is_closing():
            self._stop_timer()
        elif self.conn.their_state is h11.IDLE:
            if self._header_timer is None:
                self._header_timer = self.loop.call_later(self.header_seconds, self._too_slow)
        else:
            self._stop_timer()

    def _stop_timer(self) -> None:
        timer, self._header_timer = getattr(self, "_header_timer", None), None
        if timer is not None:
            timer.cancel()

    def _too_slow(self) -> None:
        """The request head did not come in time: close the connection (nothing is owed to such a client)."""
        self._header_timer = None
        if not self.transport.is_closing() and self.conn.their_state is h11.IDLE:
            self.logger.info("closed a connection whose request headers took over %g s", self.header_seconds)
            self.transport.close()


def header_timeout_protocol(seconds: float) -> type[HeaderTimeout]:
    """A `HeaderTimeout` protocol class with its own `header_seconds`."""
    return type("HeaderTimeout", (HeaderTimeout,), {"header_seconds": seconds})


def server_options(settings: Settings) -> dict[str, Any]:
    """Keyword arguments of `uvicorn.run`/`uvicorn.Config` for the server's limits: the header timeout and keep-alive."""
    return {
        "http": header_timeout_protocol(settings.header_seconds),
        "timeout_keep_alive": min(5.0, settings.header_seconds),
    }

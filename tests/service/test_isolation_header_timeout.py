"""A header timeout (issue 29, item 4 of "What to build"): a connection that trickles its request headers is closed,
and a body that trickles is answered 408.

Before: uvicorn's h11 protocol held a slowloris connection (a byte every few seconds) for as long as it kept coming,
until the server ran out of file descriptors; the body was read for as long as it took.
"""

from __future__ import annotations

import asyncio
import socket
import time

import pytest
from servers import in_thread
from uvicorn.protocols.http.h11_impl import H11Protocol

from service.gate import BodyLimit
from service.http_server import header_timeout_protocol, server_options
from service.settings import Settings


async def hello(scope, receive, send) -> None:
    """A tiny ASGI application: 200 "hello" to every request."""
    if scope["type"] != "http":
        return
    await send({"type": "http.response.start", "status": 200, "headers": [(b"content-length", b"5")]})
    await send({"type": "http.response.body", "body": b"hello"})


def serving(http: type):
    """A uvicorn server of `hello` with the protocol `http`, on a free loopback port, in a thread: its port."""
    return in_thread(hello, http=http)


def trickle(
    port: int, seconds: float, head: bytes = b"GET / HTTP/1.1\r\nHost: x\r\nX-Slow: "
) -> float | None:
    """Send a request head a byte every 0.1 s for up to `seconds`; when the server closed it, after how long."""
    with socket.create_connection(("127.0.0.1", port), timeout=1) as conn:
        start = time.monotonic()
        conn.sendall(head)
        while time.monotonic() - start < seconds:
            try:
                conn.sendall(b"a")
                conn.settimeout(0.1)
                if conn.recv(1024) == b"":
                    return time.monotonic() - start
            except TimeoutError:
                continue
            except (BrokenPipeError, ConnectionResetError):
                return time.monotonic() - start
    return None


def exchange(conn: socket.socket) -> bytes:
    """One GET on `conn` and its answer's bytes."""
    conn.sendall(b"GET / HTTP/1.1\r\nHost: x\r\n\r\n")
    data = b""
    while not data.endswith(b"hello"):
        chunk = conn.recv(1024)
        if not chunk:
            break
        data += chunk
    return data


def test_a_connection_trickling_its_headers_is_closed_at_the_header_timeout():
    with serving(header_timeout_protocol(1.0)) as port:
        closed_after = trickle(port, seconds=5)
    assert closed_after is not None and 0.9 <= closed_after < 2.5, closed_after


def test_without_the_timeout_uvicorn_holds_such_a_connection():
    with serving(H11Protocol) as port:
        assert trickle(port, seconds=2.5) is None  # what the header timeout is for


def test_requests_in_time_are_answered_and_kept_alive():
    with serving(header_timeout_protocol(1.0)) as port, socket.create_connection(("127.0.0.1", port)) as conn:
        conn.settimeout(5)
        assert exchange(conn).endswith(b"hello")
        time.sleep(0.5)
        assert exchange(conn).endswith(b"hello")  # the same connection, a second request in time
        time.sleep(1.6)  # then idle past the header timeout: closed
        assert conn.recv(1024) == b""


def test_the_server_options_carry_the_settings_header_timeout(tmp_path):
    options = server_options(Settings(db_path=tmp_path / "x.sqlite3", header_seconds=3.0))
    assert options["http"].header_seconds == 3.0 and options["timeout_keep_alive"] <= 3.0
    assert Settings.from_env({"ORBEQ_HEADER_SECONDS": "7"}).header_seconds == 7.0
    with pytest.raises(ValueError):
        Settings(db_path=tmp_path / "x.sqlite3", header_seconds=0)


def test_a_body_trickling_in_is_answered_408_at_the_body_timeout(tmp_path):
    settings = Settings(db_path=tmp_path / "x.sqlite3", body_seconds=0.5)
    sent: list[dict] = []
    reached: list[bool] = []

    async def app(scope, receive, send) -> None:
        reached.append(True)

    async def slow_receive() -> dict:
        await asyncio.sleep(0.1)
        return {"type": "http.request", "body": b"{", "more_body": True}

    async def send(message: dict) -> None:
        sent.append(message)

    scope = {
        "type": "http",
        "method": "POST",
        "path": "/v1/jobs",
        "headers": [(b"content-type", b"application/json")],
    }
    start = time.monotonic()
    asyncio.run(BodyLimit(app, settings)(scope, slow_receive, send))
    assert sent[0]["status"] == 408 and b"ORBEQ_BODY_SECONDS" in sent[1]["body"] and not reached
    assert time.monotonic() - start < 1.5


def test_orbeq_serve_closes_a_trickling_connection(tmp_path):
    """The limit holds on the product's own server: `orbeq serve` (what scripts/serve runs) closes a connection
    that trickles its headers past ORBEQ_HEADER_SECONDS, and still answers the next client."""
    from urllib.parse import urlparse

    from servers import running_server, server_env

    env = server_env(tmp_path / "orbeq.sqlite3", ORBEQ_HEADER_SECONDS="1")
    with running_server(env, tmp_path / "server.log") as (_, url):
        port = urlparse(url).port
        assert port is not None
        closed = trickle(port, seconds=4.0)
        assert closed is not None and closed < 3.5
        with socket.create_connection(("127.0.0.1", port), timeout=5) as conn:
            conn.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
            assert conn.recv(1024).startswith(b"HTTP/1.1 200")

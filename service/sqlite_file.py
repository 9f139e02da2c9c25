"""A SQLite file shared by the stores: made on first use (WAL journal, tables), one short connection per operation.

Short connections (autocommit) make a store safe to use from any thread and from other processes on the same
machine. A locked file is waited for only `busy_seconds` (default 2 s, `ORBEQ_DB_BUSY`): then `StoreBusy`, which
the service answers 503 with Retry-After. A file that vanished (deleted under a running server) is made again.
"""

from __future__ import annotations

import os
import sqlite3
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

# SQLite keeps per-process tables of the files and locks its connections hold: a child forked while one of
# them is open inherits tables that lie (it sees locks it does not hold: "database is locked", or worse). So
# forks wait until no connection of this process is open, and connections wait while a fork is under way.
_quiet = threading.Condition()
_open_connections = 0
_forking = False


@contextmanager
def no_open_connections(timeout: float = 10.0) -> Iterator[None]:
    """Hold off new connections and wait for the open ones to close: the moment to fork."""
    global _forking
    with _quiet:
        while _forking:
            _quiet.wait()
        _forking = True
        _quiet.wait_for(lambda: _open_connections == 0, timeout)
    try:
        yield
    finally:
        with _quiet:
            _forking = False
            _quiet.notify_all()


def _reset_in_child() -> None:
    global _quiet, _open_connections, _forking
    _quiet, _open_connections, _forking = threading.Condition(), 0, False


os.register_at_fork(after_in_child=_reset_in_child)


@contextmanager
def _counted() -> Iterator[None]:
    global _open_connections
    with _quiet:
        while _forking:
            _quiet.wait()
        _open_connections += 1
    try:
        yield
    finally:
        with _quiet:
            _open_connections -= 1
            _quiet.notify_all()


BUSY_SECONDS = 2.0


def is_busy(exc: BaseException) -> bool:
    """A SQLite error saying the file is locked by another connection."""
    return isinstance(exc, sqlite3.OperationalError) and (
        "locked" in str(exc).lower() or "busy" in str(exc).lower()
    )


class SqliteFile:
    """The file at `path`, with the tables of `schema` (then `migrate`, for files of older versions)."""

    def __init__(
        self,
        path: Path | str,
        schema: str,
        migrate: Callable[[sqlite3.Connection], None] | None = None,
        busy_seconds: float | None = None,
    ):
        self.path, self._schema, self._migrate = Path(path), schema, migrate
        self.busy_seconds = BUSY_SECONDS if busy_seconds is None else busy_seconds
        self._ready = False

    def _open(self) -> sqlite3.Connection:
        conn = sqlite3.connect(self.path, timeout=self.busy_seconds, isolation_level=None)
        conn.execute(f"PRAGMA busy_timeout = {int(self.busy_seconds * 1000)}")
        conn.execute(
            "PRAGMA synchronous = NORMAL"
        )  # WAL: no fsync per commit; a killed process loses nothing
        return conn

    def _create(self) -> None:
        with _counted():
            self._create_now()

    def _create_now(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if not self.path.exists():  # a journal left by a vanished file belongs to no file now
            for suffix in ("-wal", "-shm"):
                Path(f"{self.path}{suffix}").unlink(missing_ok=True)
        conn = self._open()
        try:
            conn.execute("PRAGMA journal_mode = WAL")
            conn.executescript(self._schema)
            if self._migrate is not None:
                self._migrate(conn)
        finally:
            conn.close()
        self._ready = True

    @contextmanager
    def connect(self, rows: type | None = None) -> Iterator[sqlite3.Connection]:
        """A connection for one operation, closed afterwards; `rows` is its row factory (e.g. `sqlite3.Row`)."""
        if not self._ready or not self.path.exists():
            self._create()
        with _counted():
            conn = self._open()
            try:
                if rows is not None:
                    conn.row_factory = rows
                yield conn
            finally:
                conn.close()

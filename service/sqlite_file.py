"""A SQLite file shared by the stores: made on first use (WAL journal, tables), one short connection per operation.

Short connections (autocommit) make a store safe to use from any thread and from other processes on the same
machine. A locked file is waited for only `busy_seconds` (default 2 s, `ORBEQ_DB_BUSY`): then `StoreBusy`, which
the service answers 503 with Retry-After. A file that vanished (deleted under a running server) is made again.

A new file gets the `page_size` its opener asks for (`page_size_for` a store's cap); an existing file keeps its own
(SQLite changes it only through VACUUM, which is never run on a user's file here). Writing a large answer costs
mostly system time per page (three writes each: two into the journal, one when the checkpoint copies it into the
file): 64 KiB pages write a 2.7 MB answer in a sixteenth of the calls of the default 4 KiB (issue 29, item 7).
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

DEFAULT_PAGE_SIZE = 4096
"""SQLite's own page size (since 3.12.0)."""

LARGE_PAGE_SIZE = 65536
"""The largest page SQLite allows: what a store with room for it gets (`page_size_for`)."""

PAGES_IN_CAP = 1024
"""A capped store's pages are at most 1/1024 of its cap: the few pages every file has (one per table and index, about
ten) and the part of a page each stored answer leaves unused then stay within about 1 % of the cap."""

CHECKPOINT_BYTES = 1000 * DEFAULT_PAGE_SIZE
"""The journal (WAL) is copied into the file once it holds this much (SQLite's default: 1000 pages of 4 KiB),
whatever the page size: larger pages must not let the journal grow larger (it is beyond the store's cap)."""


def page_size_for(cap_bytes: int | None) -> int:
    """The page size of a new file for a store of `cap_bytes` (None: no cap): the largest power of two from
    `DEFAULT_PAGE_SIZE` to `LARGE_PAGE_SIZE` that the cap holds `PAGES_IN_CAP` times (the default cap, 512 MiB: 64 KiB;
    below 8 MiB: 4 KiB, as before)."""
    size = LARGE_PAGE_SIZE
    while size > DEFAULT_PAGE_SIZE and cap_bytes is not None and cap_bytes < PAGES_IN_CAP * size:
        size //= 2
    return size


def is_busy(exc: BaseException) -> bool:
    """A SQLite error saying the file is locked by another connection."""
    return isinstance(exc, sqlite3.OperationalError) and (
        "locked" in str(exc).lower() or "busy" in str(exc).lower()
    )


class SqliteFile:
    """The file at `path`, with the tables of `schema` (then `migrate`, for files of older versions); a file this
    makes has pages of `page_size` bytes (None: SQLite's default), one made already keeps its own."""

    def __init__(
        self,
        path: Path | str,
        schema: str,
        migrate: Callable[[sqlite3.Connection], None] | None = None,
        busy_seconds: float | None = None,
        page_size: int | None = None,
    ):
        self.path, self._schema, self._migrate = Path(path), schema, migrate
        self.busy_seconds = BUSY_SECONDS if busy_seconds is None else busy_seconds
        self.page_size = page_size
        self._checkpoint_pages: int | None = None  # `CHECKPOINT_BYTES` in the file's pages, once it is known
        self._ready = False
        self._creating = threading.Lock()  # one thread of this process makes the file at a time (`_create`)

    def _open(self) -> sqlite3.Connection:
        conn = sqlite3.connect(self.path, timeout=self.busy_seconds, isolation_level=None)
        conn.execute(f"PRAGMA busy_timeout = {int(self.busy_seconds * 1000)}")
        conn.execute(
            "PRAGMA synchronous = NORMAL"
        )  # WAL: no fsync per commit; a killed process loses nothing
        if self._checkpoint_pages is not None:
            conn.execute(f"PRAGMA wal_autocheckpoint = {self._checkpoint_pages}")
        return conn

    def _create(self) -> None:
        """Make the file (or check its tables) once: a second thread that found it not ready waits for the first and
        finds it made. Two threads making a new file at once each thought it new, and the second removed the
        journal the first had just opened ("database is locked" in a test that submitted a job while the server's
        own thread made the store)."""
        with self._creating:
            if self._ready and self.path.exists():
                return
            with _counted():
                self._create_now()

    def _create_now(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        new = not self.path.exists()
        if new:  # a journal left by a vanished file belongs to no file now
            for suffix in ("-wal", "-shm"):
                Path(f"{self.path}{suffix}").unlink(missing_ok=True)
        conn = self._open()
        try:
            # before anything is written (a file another process made meanwhile ignores it)
            if new and self.page_size is not None:
                conn.execute(f"PRAGMA page_size = {int(self.page_size)}")
            conn.execute("PRAGMA journal_mode = WAL")
            conn.executescript(self._schema)
            if self._migrate is not None:
                self._migrate(conn)
            page_size = conn.execute("PRAGMA page_size").fetchone()[0]
        finally:
            conn.close()
        self._checkpoint_pages = max(1, CHECKPOINT_BYTES // page_size)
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

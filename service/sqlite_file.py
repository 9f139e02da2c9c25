"""A SQLite file shared by the stores: made on first use (WAL journal, tables), one short connection per operation.

Short connections (30 s busy timeout, autocommit) make a store safe to use from any thread and from other
processes on the same machine.
"""
from __future__ import annotations

import sqlite3
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

BUSY_SECONDS = 30.0


class SqliteFile:
    """The file at `path`, with the tables of `schema` (then `migrate`, for files of older versions)."""

    def __init__(self, path: Path | str, schema: str, migrate: Callable[[sqlite3.Connection], None] | None = None):
        self.path, self._schema, self._migrate = Path(path), schema, migrate
        self._ready = False

    def _open(self) -> sqlite3.Connection:
        conn = sqlite3.connect(self.path, timeout=BUSY_SECONDS, isolation_level=None)
        conn.execute(f"PRAGMA busy_timeout = {int(BUSY_SECONDS * 1000)}")
        return conn

    def _create(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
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
        if not self._ready:
            self._create()
        conn = self._open()
        try:
            if rows is not None:
                conn.row_factory = rows
            yield conn
        finally:
            conn.close()

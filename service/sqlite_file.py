"""One short SQLite connection per operation (WAL journal, 30 s busy timeout, autocommit), shared by the stores.

Short connections make a store safe to use from any thread and from other processes on the same machine.
"""
from __future__ import annotations

import sqlite3
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

BUSY_SECONDS = 30.0


def _open(path: Path) -> sqlite3.Connection:
    conn = sqlite3.connect(path, timeout=BUSY_SECONDS, isolation_level=None)
    conn.execute(f"PRAGMA busy_timeout = {int(BUSY_SECONDS * 1000)}")
    return conn


def create(path: Path, schema: str, migrate: Callable[[sqlite3.Connection], None] | None = None) -> None:
    """Make the file (and its folder) in WAL mode, with `schema`'s tables; then `migrate` it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    conn = _open(path)
    try:
        conn.execute("PRAGMA journal_mode = WAL")
        conn.executescript(schema)
        if migrate is not None:
            migrate(conn)
    finally:
        conn.close()


@contextmanager
def connection(path: Path, rows: type | None = None) -> Iterator[sqlite3.Connection]:
    """A connection for one operation, closed afterwards; `rows` is its row factory (e.g. `sqlite3.Row`)."""
    conn = _open(path)
    try:
        if rows is not None:
            conn.row_factory = rows
        yield conn
    finally:
        conn.close()

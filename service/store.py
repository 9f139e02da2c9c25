"""SQLite store of jobs and their results: the single source of truth, shared by server and workers.

One short connection per operation (WAL journal, busy timeout), so the store is safe to use
from any thread and from other processes on the same machine (Dask workers write progress
and results straight into the file).

A job is claimed by one server at a time (`owner`, renewed `lease_until`); a claim whose
lease ran out, or whose owning process is gone, is taken over: this is how unfinished jobs
run again after a restart, even after `kill -9`.
"""
from __future__ import annotations

import json
import os
import socket
import sqlite3
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

STATES = ("queued", "running", "done", "failed")
UNFINISHED = ("queued", "running")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    id          TEXT PRIMARY KEY,
    key         TEXT NOT NULL UNIQUE,
    path        TEXT NOT NULL,
    request     TEXT NOT NULL,
    state       TEXT NOT NULL,
    progress    REAL NOT NULL DEFAULT 0,
    status_code INTEGER,
    result      TEXT,
    error       TEXT,
    attempts    INTEGER NOT NULL DEFAULT 0,
    owner       TEXT,
    lease_until REAL,
    created     REAL NOT NULL,
    updated     REAL NOT NULL,
    started     REAL,
    finished    REAL
);
CREATE INDEX IF NOT EXISTS jobs_state ON jobs(state);
"""


@dataclass(frozen=True)
class Job:
    id: str
    key: str
    path: str
    request: Any
    state: str
    progress: float
    status_code: int | None
    result: Any
    error: Any
    attempts: int
    owner: str | None
    lease_until: float | None
    created: float
    updated: float
    started: float | None
    finished: float | None

    @property
    def finished_ok(self) -> bool:
        return self.state == "done"


def _loads(text: str | None) -> Any:
    return None if text is None else json.loads(text)


def _dumps(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"), allow_nan=False)


def _job(row: sqlite3.Row) -> Job:
    return Job(
        id=row["id"],
        key=row["key"],
        path=row["path"],
        request=_loads(row["request"]),
        state=row["state"],
        progress=row["progress"],
        status_code=row["status_code"],
        result=_loads(row["result"]),
        error=_loads(row["error"]),
        attempts=row["attempts"],
        owner=row["owner"],
        lease_until=row["lease_until"],
        created=row["created"],
        updated=row["updated"],
        started=row["started"],
        finished=row["finished"],
    )


def owner_id() -> str:
    """Who claims jobs: `host:pid:random`, unique per process start."""
    return f"{socket.gethostname()}:{os.getpid()}:{os.urandom(4).hex()}"


def owner_is_gone(owner: str, host: str | None = None) -> bool:
    """True when `owner` names a process of this machine that no longer runs."""
    parts = owner.split(":")
    if len(parts) != 3 or parts[0] != (host or socket.gethostname()):
        return False
    try:
        pid = int(parts[1])
    except ValueError:
        return False
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except (PermissionError, OSError):
        return False
    return _is_zombie(pid)


def _is_zombie(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except (OSError, IndexError):
        return False


class Store:
    """Jobs in one SQLite file."""

    def __init__(self, path: Path | str, clock: Callable[[], float] = time.time):
        self.path = Path(path)
        self._clock = clock
        self._ready = False

    @contextmanager
    def _db(self) -> Iterator[sqlite3.Connection]:
        if not self._ready:
            self._create()
        conn = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
        try:
            conn.row_factory = sqlite3.Row
            conn.execute("PRAGMA busy_timeout = 30000")
            yield conn
        finally:
            conn.close()

    def _create(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        conn = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
        try:
            conn.execute("PRAGMA journal_mode = WAL")
            conn.executescript(_SCHEMA)
        finally:
            conn.close()
        self._ready = True

    def check(self) -> None:
        """Raise if the file cannot be read."""
        with self._db() as db:
            db.execute("SELECT 1 FROM jobs LIMIT 1").fetchall()

    # --- the API side -------------------------------------------------------------------

    def submit(self, key: str, path: str, request: Any) -> tuple[Job, bool]:
        """The job for `key`, created if new or if the last one failed; True when (re)queued."""
        now = self._clock()
        with self._db() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                row = db.execute("SELECT * FROM jobs WHERE key = ?", (key,)).fetchone()
                if row is None:
                    job_id = os.urandom(12).hex()
                    db.execute(
                        "INSERT INTO jobs (id, key, path, request, state, created, updated)"
                        " VALUES (?, ?, ?, ?, 'queued', ?, ?)",
                        (job_id, key, path, _dumps(request), now, now),
                    )
                    fresh = True
                elif row["state"] == "failed":
                    job_id = row["id"]
                    db.execute(
                        "UPDATE jobs SET state = 'queued', progress = 0, status_code = NULL, result = NULL,"
                        " error = NULL, attempts = 0, owner = NULL, lease_until = NULL, started = NULL,"
                        " finished = NULL, updated = ? WHERE id = ?",
                        (now, job_id),
                    )
                    fresh = True
                else:
                    job_id, fresh = row["id"], False
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
            return _job(db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()), fresh

    def get(self, job_id: str) -> Job | None:
        with self._db() as db:
            row = db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return None if row is None else _job(row)

    def counts(self) -> dict[str, int]:
        """Number of jobs in each state."""
        with self._db() as db:
            rows = db.execute("SELECT state, COUNT(*) AS n FROM jobs GROUP BY state").fetchall()
        found = {row["state"]: row["n"] for row in rows}
        return {state: found.get(state, 0) for state in STATES}

    # --- the dispatcher side ------------------------------------------------------------

    def claim(self, owner: str, lease_seconds: float, limit: int = 100) -> list[Job]:
        """Take the unfinished jobs nobody holds (free, lease run out, owner gone); renew ours.

        Returns every unfinished job `owner` holds afterwards, oldest first.
        """
        now = self._clock()
        with self._db() as db:
            rows = db.execute(
                "SELECT id, owner, lease_until FROM jobs WHERE state IN ('queued', 'running')"
                " ORDER BY created LIMIT ?",
                (limit,),
            ).fetchall()
            takeable = [
                row["id"]
                for row in rows
                if row["owner"] in (None, owner)
                or (row["lease_until"] or 0) < now
                or owner_is_gone(row["owner"])
            ]
            db.execute("BEGIN IMMEDIATE")
            try:
                for job_id in takeable:
                    db.execute(
                        "UPDATE jobs SET owner = ?, lease_until = ? WHERE id = ?"
                        " AND state IN ('queued', 'running')",
                        (owner, now + lease_seconds, job_id),
                    )
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
            held = db.execute(
                "SELECT * FROM jobs WHERE owner = ? AND state IN ('queued', 'running') ORDER BY created",
                (owner,),
            ).fetchall()
        return [_job(row) for row in held]

    def release(self, owner: str) -> None:
        """Give up every claim of `owner` (clean shutdown): another server may take them at once."""
        with self._db() as db:
            db.execute(
                "UPDATE jobs SET owner = NULL, lease_until = NULL WHERE owner = ?"
                " AND state IN ('queued', 'running')",
                (owner,),
            )

    def interrupted(self, job_id: str, reason: str, max_attempts: int) -> Job | None:
        """A run ended without an answer (worker lost): queue it again, or fail it after `max_attempts`."""
        now = self._clock()
        with self._db() as db:
            db.execute(
                "UPDATE jobs SET state = CASE WHEN attempts >= ? THEN 'failed' ELSE 'queued' END,"
                " error = CASE WHEN attempts >= ? THEN ? ELSE error END,"
                " finished = CASE WHEN attempts >= ? THEN ? ELSE finished END, updated = ?"
                " WHERE id = ? AND state IN ('queued', 'running')",
                (
                    max_attempts,
                    max_attempts,
                    _dumps({"detail": f"gave up after {max_attempts} interrupted runs; last: {reason}"}),
                    max_attempts,
                    now,
                    now,
                    job_id,
                ),
            )
        return self.get(job_id)

    # --- the worker side ----------------------------------------------------------------

    def begin(self, job_id: str, max_attempts: int) -> Job | None:
        """Mark a run as started; None when there is nothing to run (finished, or too many attempts)."""
        now = self._clock()
        with self._db() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                row = db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()
                if row is None or row["state"] not in UNFINISHED:
                    db.execute("COMMIT")
                    return None
                if row["attempts"] >= max_attempts:
                    db.execute(
                        "UPDATE jobs SET state = 'failed', error = ?, finished = ?, updated = ? WHERE id = ?",
                        (
                            _dumps({"detail": f"gave up: {row['attempts']} runs of this job were cut short"}),
                            now,
                            now,
                            job_id,
                        ),
                    )
                    db.execute("COMMIT")
                    return None
                db.execute(
                    "UPDATE jobs SET state = 'running', attempts = attempts + 1, progress = 0,"
                    " started = ?, updated = ? WHERE id = ?",
                    (now, now, job_id),
                )
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
            return _job(db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone())

    def report(self, job_id: str, percent: float) -> None:
        """Progress of a running job; never goes backwards."""
        percent = max(0.0, min(100.0, float(percent)))
        with self._db() as db:
            db.execute(
                "UPDATE jobs SET progress = ?, updated = ? WHERE id = ? AND state = 'running' AND progress < ?",
                (percent, self._clock(), job_id, percent),
            )

    def finish(self, job_id: str, status_code: int, body: Any) -> Job | None:
        """Record the answer of the path: done on 2xx (the body is the result), failed otherwise."""
        now = self._clock()
        ok = 200 <= status_code < 300
        with self._db() as db:
            db.execute(
                "UPDATE jobs SET state = ?, progress = CASE WHEN ? THEN 100 ELSE progress END,"
                " status_code = ?, result = ?, error = ?, finished = ?, updated = ?, owner = NULL,"
                " lease_until = NULL WHERE id = ? AND state IN ('queued', 'running')",
                (
                    "done" if ok else "failed",
                    ok,
                    status_code,
                    _dumps(body) if ok else None,
                    None if ok else _dumps(body),
                    now,
                    now,
                    job_id,
                ),
            )
        return self.get(job_id)

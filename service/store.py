"""SQLite store of jobs and their results: the single source of truth, shared by server and workers.

One short connection per operation (`service.sqlite_file`), so the store is safe to use
from any thread and from other processes on the same machine (Dask workers write progress
and results straight into the file).

A job is claimed by one server at a time (`owner`, renewed `lease_until`); a claim whose
lease ran out, or whose owning process is gone, is taken over: this is how unfinished jobs
run again after a restart, even after `kill -9`.

Each run of a job gets a fresh token (`run`): progress and the answer of a run are recorded
only while it is still the job's current run, so a run that was cancelled, or superseded by
a newer one, can neither overwrite nor resurrect the job.

The `results` table holds the answers of synchronous requests (and of finished jobs), keyed
by `service.jobs.request_key`, so that the same request again is answered from the file.

The cap (`cap_bytes`, `ORBEQ_STORE_MB`) bounds what the file keeps, whoever writes it: stored answers and jobs
(their requests, results and errors, counted in `jobs.size`) together. Every write that adds to them makes room by
deleting the oldest stored answers and finished jobs first; a job's result larger than the cap fails the job, saying
so. One stored answer is at most `answer_limit_bytes` (32 MiB by default): a larger one is served, not kept. The cap
counts the bytes kept, not the file's pages: a new file's pages are as large as the cap allows
(`service.sqlite_file.page_size_for`: 64 KiB under the default cap), so that what SQLite adds stays about 1 % of it.
"""

from __future__ import annotations

import json
import math
import os
import socket
import sqlite3
import time
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from service.sqlite_file import SqliteFile, is_busy, page_size_for

STATES = ("queued", "running", "done", "failed", "cancelled")
UNFINISHED = ("queued", "running")
FINISHED = ("done", "failed", "cancelled")
ANEW = ("failed", "cancelled")
"""A job in one of these states is queued afresh when the same request is submitted again."""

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
    finished    REAL,
    run         TEXT,
    spent       REAL NOT NULL DEFAULT 0,
    size        INTEGER NOT NULL DEFAULT 0,
    from_store  INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX IF NOT EXISTS jobs_state ON jobs(state);
CREATE TABLE IF NOT EXISTS results (
    key         TEXT PRIMARY KEY,
    path        TEXT NOT NULL,
    media_type  TEXT NOT NULL,
    body        BLOB NOT NULL,
    created     REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS health (
    id          INTEGER PRIMARY KEY,
    checked     REAL NOT NULL
);
"""

JSON_MEDIA_TYPE = "application/json"

MAX_STORED_BYTES = 32 * 1024 * 1024
"""Stored answers larger than this are served but not kept (`Store.answer_limit_bytes`)."""


def is_json_media(media_type: str) -> bool:
    """True for `application/json`, with or without parameters such as a charset."""
    return media_type.split(";")[0].strip().lower() == JSON_MEDIA_TYPE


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
    run: str | None = None
    spent: float = 0.0
    from_store: bool = False
    """Done with a stored answer to the same request (same code), not computed by this job."""

    @property
    def finished_ok(self) -> bool:
        return self.state == "done"


@dataclass(frozen=True)
class StoredAnswer:
    """A 200 answer kept in the `results` table: its media type and its bytes."""

    key: str
    path: str
    media_type: str
    body: bytes
    created: float

    @property
    def is_json(self) -> bool:
        return is_json_media(self.media_type)

    def json(self) -> Any:
        return json.loads(self.body)


class QueueFull(Exception):
    """`Store.submit` refused to queue a job: `max_queued` jobs are waiting already."""

    def __init__(self, max_queued: int):
        super().__init__(f"{max_queued} jobs are already waiting")
        self.max_queued = max_queued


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
        run=row["run"],
        spent=row["spent"] if "spent" in row.keys() else 0.0,
        from_store=bool(row["from_store"]) if "from_store" in row.keys() else False,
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


_ADDED_COLUMNS = (
    ("run", "TEXT"),
    ("spent", "REAL NOT NULL DEFAULT 0"),
    ("size", "INTEGER NOT NULL DEFAULT 0"),
    ("from_store", "INTEGER NOT NULL DEFAULT 0"),
)
"""Columns of `jobs` that files of older versions lack (their `size` reads 0 until the job is written again)."""


def _add_missing_columns(conn: sqlite3.Connection) -> None:
    """Files written by an older version lack the `_ADDED_COLUMNS`: add them (another process may race us to it),
    then the index the cap reads sizes from."""
    columns = {row[1] for row in conn.execute("PRAGMA table_info(jobs)")}
    for name, declaration in _ADDED_COLUMNS:
        if name in columns:
            continue
        try:
            conn.execute(f"ALTER TABLE jobs ADD COLUMN {name} {declaration}")
        except sqlite3.OperationalError as exc:
            if "duplicate column" not in str(exc).lower():
                raise
    # covering: the sizes and the pruning order are read without touching the rows (their large texts)
    conn.execute("CREATE INDEX IF NOT EXISTS jobs_kept ON jobs(finished, state, size, id)")


def _text_bytes(*texts: str | None) -> int:
    """Bytes of these texts in UTF-8 (None counts 0): what a job's row holds, its `size`."""
    return sum(len(text.encode("utf-8")) for text in texts if text is not None)


class Store:
    """Jobs and stored answers in one SQLite file."""

    def __init__(
        self,
        path: Path | str,
        clock: Callable[[], float] = time.time,
        busy_seconds: float | None = None,
        cap_bytes: int | None = None,
        answer_limit_bytes: int | None = MAX_STORED_BYTES,
    ):
        self.path = Path(path)
        self._clock = clock
        self.cap_bytes = cap_bytes
        self.answer_limit_bytes = answer_limit_bytes
        self._file = SqliteFile(
            self.path,
            _SCHEMA,
            _add_missing_columns,
            busy_seconds=busy_seconds,
            page_size=page_size_for(cap_bytes),  # a new file's: large pages write large answers cheaply
        )

    def _db(self) -> AbstractContextManager[sqlite3.Connection]:
        return self._file.connect(rows=sqlite3.Row)

    def check(self) -> None:
        """Raise unless the file can be read and written (one row of the `health` table is rewritten)."""
        with self._db() as db:
            db.execute("SELECT 1 FROM jobs LIMIT 1").fetchall()
            db.execute("INSERT OR REPLACE INTO health (id, checked) VALUES (1, ?)", (self._clock(),))

    def state(self) -> str:
        """What `check` finds: "ok", "locked", "read-only", "full", "missing directory" or "error: ..."."""
        try:
            self.check()
        except Exception as exc:  # noqa: BLE001 - every fault is a state to report
            return store_fault(exc)
        return "ok"

    # --- the API side -------------------------------------------------------------------

    def submit(
        self, key: str, path: str, request: Any, answer_key: str | None = None, max_queued: int | None = None
    ) -> tuple[Job, bool]:
        """The job for `key`, created if new or anew if the last one failed or was cancelled; True when (re)queued.

        When `answer_key` names a stored JSON answer, a new job is done at once with it (nothing is queued). With
        `max_queued`, a job that would wait beside that many queued ones is refused (`QueueFull`): the count and the
        insert are one transaction, so concurrent submissions never pass the limit. The cap holds (`_prune`).
        """
        now = self._clock()
        with self._db() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                row = db.execute("SELECT * FROM jobs WHERE key = ?", (key,)).fetchone()
                if row is not None and row["state"] not in ANEW:
                    job_id, fresh = row["id"], False
                else:
                    stored = _answer(db, answer_key) if answer_key else None
                    result = _dumps(stored.json()) if stored is not None and stored.is_json else None
                    if result is not None and self._over_cap(_text_bytes(result)):
                        result = None  # more than the file keeps: the job computes it, and fails saying so
                    state = "queued" if result is None else "done"
                    if state == "queued" and max_queued is not None and _queued(db) >= max_queued:
                        raise QueueFull(max_queued)
                    finished = None if result is None else now
                    status_code = None if result is None else 200
                    progress = 0 if result is None else 100
                    request_text = _dumps(request) if row is None else row["request"]
                    size = _text_bytes(request_text, result)
                    if row is None:
                        job_id = os.urandom(12).hex()
                        db.execute(
                            "INSERT INTO jobs (id, key, path, request, state, progress, status_code, result,"
                            " created, updated, finished, size, from_store)"
                            " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                            (
                                job_id,
                                key,
                                path,
                                request_text,
                                state,
                                progress,
                                status_code,
                                result,
                                now,
                                now,
                                finished,
                                size,
                                result is not None,
                            ),
                        )
                    else:
                        job_id = row["id"]
                        db.execute(
                            "UPDATE jobs SET state = ?, progress = ?, status_code = ?, result = ?, error = NULL,"
                            " attempts = 0, owner = NULL, lease_until = NULL, started = NULL, finished = ?,"
                            " run = NULL, spent = 0, updated = ?, size = ?, from_store = ? WHERE id = ?",
                            (
                                state,
                                progress,
                                status_code,
                                result,
                                finished,
                                now,
                                size,
                                result is not None,
                                job_id,
                            ),
                        )
                    fresh = result is None
                    self._prune(db, keep=job_id)
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
            return _job(db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()), fresh

    def _over_cap(self, size: int) -> bool:
        """True when `size` bytes alone pass the cap."""
        return self.cap_bytes is not None and size > self.cap_bytes

    def _prune(self, db: sqlite3.Connection, keep: str | None = None) -> None:
        """Within the cap (if any): `prune` on `db`, sparing the job `keep`."""
        if self.cap_bytes is not None:
            prune(db, self.cap_bytes, keep)

    def get(self, job_id: str) -> Job | None:
        with self._db() as db:
            row = db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return None if row is None else _job(row)

    def run_state(self, job_id: str) -> tuple[str, str | None] | None:
        """(state, current run token) of a job, None when there is no such job: what a running task checks."""
        with self._db() as db:
            row = db.execute("SELECT state, run FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return None if row is None else (row["state"], row["run"])

    def cancel(self, job_id: str, reason: str = "cancelled on request") -> tuple[Job | None, bool]:
        """Cancel an unfinished job (True); a finished one is left exactly as it is (False)."""
        now = self._clock()
        with self._db() as db:
            changed = db.execute(
                "UPDATE jobs SET state = 'cancelled', error = ?, finished = ?, updated = ?, owner = NULL,"
                " lease_until = NULL WHERE id = ? AND state IN ('queued', 'running')",
                (_dumps({"detail": reason}), now, now, job_id),
            ).rowcount
        return self.get(job_id), changed == 1

    def has_job(self, key: str) -> bool:
        """A job for `key` is queued, running or done: submitting it again adds nothing to the queue."""
        with self._db() as db:
            row = db.execute("SELECT state FROM jobs WHERE key = ?", (key,)).fetchone()
        return row is not None and row["state"] not in ANEW

    def queued(self) -> int:
        """Jobs waiting to run."""
        with self._db() as db:
            return _queued(db)

    def counts(self) -> dict[str, int]:
        """Number of jobs in each state."""
        with self._db() as db:
            rows = db.execute("SELECT state, COUNT(*) AS n FROM jobs GROUP BY state").fetchall()
        found = {row["state"]: row["n"] for row in rows}
        return {state: found.get(state, 0) for state in STATES}

    # --- the dispatcher side ------------------------------------------------------------

    def claim(self, owner: str, lease_seconds: float, limit: int = 100) -> list[Job]:
        """Take the unfinished jobs nobody holds (free, lease run out, owner gone); renew ours.

        The jobs are picked inside the write transaction, and each is taken only while its owner is still the one
        seen: two servers claiming at once never both hold a job. Returns every unfinished job `owner` holds
        afterwards, oldest first.
        """
        now = self._clock()
        with self._db() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                rows = db.execute(
                    "SELECT id, owner, lease_until FROM jobs WHERE state IN ('queued', 'running')"
                    " ORDER BY created LIMIT ?",
                    (limit,),
                ).fetchall()
                for row in rows:
                    if _takeable(row, owner, now):
                        db.execute(
                            "UPDATE jobs SET owner = ?, lease_until = ? WHERE id = ? AND owner IS ?"
                            " AND state IN ('queued', 'running')",
                            (owner, now + lease_seconds, row["id"], row["owner"]),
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
                " finished = CASE WHEN attempts >= ? THEN ? ELSE finished END,"
                " spent = spent + CASE WHEN state = 'running' AND started IS NOT NULL"
                " THEN MAX(0, updated - started) ELSE 0 END, started = NULL, updated = ?"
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

    def begin(self, job_id: str, max_attempts: int, job_seconds: float = math.inf) -> Job | None:
        """Mark a run as started, with a fresh `run` token; None when there is nothing to run.

        Nothing runs when the job is finished, when `max_attempts` runs were cut short, or when its runs so far
        (a run cut short by a crash or `kill -9` counts until its last heartbeat) took `job_seconds`: such a job
        is failed, saying so, not run again.
        """
        now = self._clock()
        with self._db() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                row = db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()
                if row is None or row["state"] not in UNFINISHED:
                    db.execute("COMMIT")
                    return None
                spent = float(row["spent"] or 0) + _run_seconds(row)
                reason = None
                if spent >= job_seconds:
                    reason = (
                        f"gave up: the runs of this job took {spent:.0f} s, over its time limit of {job_seconds:g} s "
                        "(set ORBEQ_JOB_SECONDS to allow longer jobs); it is not run again"
                    )
                elif row["attempts"] >= max_attempts:
                    reason = f"gave up: {row['attempts']} runs of this job were cut short"
                if reason is not None:
                    db.execute(
                        "UPDATE jobs SET state = 'failed', error = ?, finished = ?, updated = ?, spent = ?,"
                        " started = NULL WHERE id = ?",
                        (_dumps({"detail": reason}), now, now, spent, job_id),
                    )
                    db.execute("COMMIT")
                    return None
                db.execute(
                    "UPDATE jobs SET state = 'running', attempts = attempts + 1, progress = 0,"
                    " started = ?, updated = ?, run = ?, spent = ? WHERE id = ?",
                    (now, now, os.urandom(8).hex(), spent, job_id),
                )
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
            return _job(db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone())

    def heartbeat(self, job_id: str, run: str) -> None:
        """The run `run` is alive: its time so far counts against the job's limit even if it is cut short."""
        with self._db() as db:
            db.execute(
                "UPDATE jobs SET updated = ? WHERE id = ? AND state = 'running' AND run = ?",
                (self._clock(), job_id, run),
            )

    def report(self, job_id: str, percent: float, run: str | None = None) -> None:
        """Progress of a running job (of its run `run`, when given); never goes backwards."""
        percent = max(0.0, min(100.0, float(percent)))
        with self._db() as db:
            db.execute(
                "UPDATE jobs SET progress = ?, updated = ? WHERE id = ? AND state = 'running' AND progress < ?"
                " AND (? IS NULL OR run = ?)",
                (percent, self._clock(), job_id, percent, run, run),
            )

    def finish(
        self,
        job_id: str,
        status_code: int | None,
        body: Any,
        run: str | None = None,
        from_store: bool = False,
    ) -> Job | None:
        """Record the answer of the path: done on 2xx (the body is the result), failed otherwise; `from_store`: the
        answer is a stored one, not computed by this job.

        `status_code` None: the run ended without an answer of the path (e.g. its time limit); `body` is the error.
        With `run`, only that run may finish the job; a finished job stays as it is. A result larger than the cap
        fails the job, saying so; room for the rest is made by pruning the oldest (`prune`).
        """
        now = self._clock()
        ok = status_code is not None and 200 <= status_code < 300
        result = _dumps(body) if ok else None
        error = None if ok else _dumps(body)
        if result is not None and self._over_cap(_text_bytes(result)):
            error = _dumps({"detail": too_large(_text_bytes(result), self.cap_bytes)})
            ok, result = False, None
        with self._db() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                db.execute(
                    "UPDATE jobs SET state = ?, progress = CASE WHEN ? THEN 100 ELSE progress END,"
                    " status_code = ?, result = ?, error = ?, finished = ?, updated = ?, owner = NULL,"
                    " lease_until = NULL, size = length(CAST(request AS BLOB)) + ?, from_store = ?"
                    " WHERE id = ? AND state IN ('queued', 'running') AND (? IS NULL OR run = ?)",
                    (
                        "done" if ok else "failed",
                        ok,
                        status_code,
                        result,
                        error,
                        now,
                        now,
                        _text_bytes(result, error),
                        ok and from_store,
                        job_id,
                        run,
                        run,
                    ),
                )
                self._prune(db, keep=job_id)
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
        return self.get(job_id)

    # --- stored answers -----------------------------------------------------------------

    def keeps(self, size: int) -> bool:
        """True when an answer of `size` bytes is small enough to keep (within `answer_limit_bytes` and the cap)."""
        limit = self.answer_limit_bytes
        return (limit is None or size <= limit) and not self._over_cap(size)

    def save_answer(self, key: str, path: str, media_type: str, body: bytes) -> bool:
        """Keep a 200 answer for `key` (the first one stays: answers to one key are the same); False when it is too
        large to keep (over `answer_limit_bytes` or the cap). Room is made by pruning the oldest (`prune`)."""
        if not self.keeps(len(body)):
            return False
        with self._db() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                db.execute(
                    "INSERT OR IGNORE INTO results (key, path, media_type, body, created) VALUES (?, ?, ?, ?, ?)",
                    (key, path, media_type, sqlite3.Binary(body), self._clock()),
                )
                self._prune(db)
                db.execute("COMMIT")
            except BaseException:
                db.execute("ROLLBACK")
                raise
        return True

    def stored_bytes(self) -> int:
        """Bytes the cap counts: stored answers' bodies and jobs' sizes."""
        with self._db() as db:
            return _stored_bytes(db)

    def answers_bytes(self) -> int:
        """Bytes of the stored answers' bodies."""
        with self._db() as db:
            return db.execute("SELECT COALESCE(SUM(length(body)), 0) FROM results").fetchone()[0]

    def answer(self, key: str) -> StoredAnswer | None:
        """The stored answer for `key`, if any."""
        with self._db() as db:
            return _answer(db, key)

    def answers_count(self) -> int:
        with self._db() as db:
            return db.execute("SELECT COUNT(*) FROM results").fetchone()[0]


def _takeable(row: sqlite3.Row, owner: str, now: float) -> bool:
    """A job `owner` may claim: free or its own, its lease run out, or its owner's process gone."""
    return row["owner"] in (None, owner) or (row["lease_until"] or 0) < now or owner_is_gone(row["owner"])


def _queued(db: sqlite3.Connection) -> int:
    """Jobs waiting to run, read on `db` (inside its transaction, if one is open)."""
    return db.execute("SELECT COUNT(*) FROM jobs WHERE state = 'queued'").fetchone()[0]


def too_large(size: int, cap: int | None) -> str:
    """Why a job's result of `size` bytes is not kept: it is larger than the store's cap."""
    return (
        f"the answer is {size} bytes, more than the store keeps ({cap} bytes, ORBEQ_STORE_MB): "
        "split the request into smaller ones or raise ORBEQ_STORE_MB"
    )


def _stored_bytes(db: sqlite3.Connection) -> int:
    """Bytes of the stored answers' bodies and of the jobs' rows (their `size`), read on `db`."""
    answers = db.execute("SELECT COALESCE(SUM(length(body)), 0) FROM results").fetchone()[0]
    jobs = db.execute("SELECT COALESCE(SUM(size), 0) FROM jobs INDEXED BY jobs_kept").fetchone()[0]
    return int(answers) + int(jobs)


_PRUNABLE = (
    "SELECT 0 AS kind, key AS id, length(body) AS size, created AS at FROM results"
    " UNION ALL SELECT 1, id, size, finished FROM jobs INDEXED BY jobs_kept"
    " WHERE finished IS NOT NULL AND state IN ('done', 'failed', 'cancelled') AND id IS NOT ?"
    " ORDER BY at, kind, id"
)
"""Stored answers and finished jobs, oldest first: what `prune` deletes."""


def prune(db: sqlite3.Connection, cap: int, keep: str | None = None) -> None:
    """Delete the oldest stored answers and finished jobs (not the job `keep`) until `_stored_bytes` is at most `cap`.

    Unfinished jobs are never deleted: their requests count, but only finished work makes room."""
    total = _stored_bytes(db)
    if total <= cap:
        return
    doomed: tuple[list[str], list[str]] = ([], [])
    for kind, name, size, _ in db.execute(_PRUNABLE, (keep,)):
        if total <= cap:
            break
        doomed[kind].append(name)
        total -= size
    for table, column, names in (("results", "key", doomed[0]), ("jobs", "id", doomed[1])):
        for i in range(0, len(names), 500):
            chunk = names[i : i + 500]
            db.execute(f"DELETE FROM {table} WHERE {column} IN ({','.join('?' * len(chunk))})", chunk)


def _run_seconds(row: sqlite3.Row) -> float:
    """Seconds of the job's current run cut short (state running, started): until its last sign of life."""
    if row["state"] != "running" or row["started"] is None:
        return 0.0
    return max(0.0, float(row["updated"]) - float(row["started"]))


def store_fault(exc: BaseException) -> str:
    """A short name of what is wrong with the file."""
    text = str(exc).lower()
    if is_busy(exc):
        return "locked"
    if "readonly" in text or "read-only" in text or isinstance(exc, PermissionError):
        return "read-only"
    if "full" in text or getattr(exc, "errno", None) == 28:
        return "full"
    if "unable to open" in text:
        return "cannot open the file"
    return f"error: {type(exc).__name__}: {str(exc)[:200]}"


def _answer(db: sqlite3.Connection, key: str) -> StoredAnswer | None:
    row = db.execute("SELECT * FROM results WHERE key = ?", (key,)).fetchone()
    if row is None:
        return None
    return StoredAnswer(row["key"], row["path"], row["media_type"], bytes(row["body"]), row["created"])

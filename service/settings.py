"""Settings of the service, read once from the environment; tests build their own.

| variable | default | meaning |
|---|---|---|
| `ORBEQ_DB` | `$XDG_STATE_HOME/orbeq/orbeq.sqlite3` (`~/.local/state/...`) | SQLite file holding jobs and results |
| `ORBEQ_DASK_SCHEDULER` | unset: an in-process `LocalCluster` | address of a running `dask scheduler`, e.g. `tcp://127.0.0.1:8786` |
| `ORBEQ_DASK_THREADS` | `2` | worker threads of the in-process cluster |
| `ORBEQ_DASK_DASHBOARD` | unset: no Dask HTTP at all | `host:port` where the in-process cluster serves Dask's dashboard routes |
| `ORBEQ_SYNC_BUDGET` | `10` | estimated seconds (this machine's) a synchronous request may take; more is 413 (use `/v1/jobs`) |
| `ORBEQ_SYNC_SECONDS` | the budget, at least 5 | wall seconds a synchronous request is waited for; a solve still running goes on as a job (202) |
| `ORBEQ_RUN_JOBS` | `1` | `0`: store submitted jobs but leave running them to another server on the same store |
| `ORBEQ_APP` | `service.app:app` | the application a job runs its path on, `module:attribute` (an app or a factory) |
| `ORBEQ_MAX_ATTEMPTS` | `3` | a job whose runs were cut short (crash, kill) this many times is failed |
| `ORBEQ_LEASE` | `15` | seconds a server's claim on a job lasts without renewal |
| `ORBEQ_JOB_SECONDS` | `3600` | a run of a job older than this is stopped (at its next progress report) and the job fails |
| `ORBEQ_STORE_RESULTS` | `1` | `0`: do not keep synchronous answers in the store nor answer repeated requests from it |
| `ORBEQ_SYNC_LIMIT` | 6 x `ORBEQ_SYNC_BUDGET`, at least the budget + 10 (60) | wall-clock seconds after which a synchronous request's process is killed (413) |
| `ORBEQ_MEMORY_MB` | `2048` | memory a synchronous request or a job may map beyond the server's own (RLIMIT_AS) |
| `ORBEQ_SYNC_WORKERS` | number of cores | synchronous requests computed at once; the next wait up to `ORBEQ_SYNC_WAIT` s, then 429 |
| `ORBEQ_SYNC_WAIT` | `10` | seconds a synchronous request waits for a free slot before 429 |
| `ORBEQ_MAX_RUNNING` | number of cores | jobs this server runs at once, synchronous requests handed off to a job included |
| `ORBEQ_MAX_QUEUED` | `100` | waiting jobs beyond which a new one is refused (429 with Retry-After), a handed-off request too |
| `ORBEQ_MAX_BODY` | `1048576` | bytes of a request body; longer bodies are refused (413) before they are read |
| `ORBEQ_STORE_MB` | `512` | megabytes of stored answers and jobs in the file; the oldest answers and finished jobs are deleted beyond it |
| `ORBEQ_DB_BUSY` | `2` | seconds to wait for a locked SQLite file before answering 503 |
| `ORBEQ_HEADER_SECONDS` | `10` | seconds a connection has to send its request headers (`service.http_server`); slower ones are closed |
| `ORBEQ_BODY_SECONDS` | `60` | seconds a request has to send its body; a slower one is answered 408 and its connection closed |
| `ORBEQ_CALIBRATE` | `1` | `0`: no timed solve at start (the machine's factor stays 1; each cost class is still re-estimated by its own solves) |

Every model request, synchronous or a job, is computed in a forked child process
(`service.isolation`), killed at its wall-clock limit, on cancel and when its client disconnects.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path


def default_db_path(env: Mapping[str, str] = os.environ) -> Path:
    """The per-user state file: `$XDG_STATE_HOME/orbeq/orbeq.sqlite3`."""
    state_home = env.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(state_home) / "orbeq" / "orbeq.sqlite3"


def cores() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


MIN_SYNC_SECONDS = 5.0
"""The least wall time a synchronous request is waited for unless ORBEQ_SYNC_SECONDS says otherwise."""


def _flag(text: str) -> bool:
    return text.strip().lower() not in ("0", "false", "no", "off", "")


@dataclass(frozen=True)
class Settings:
    db_path: Path
    dask_scheduler: str | None = None
    dask_threads: int = 2
    dask_dashboard: str | None = None
    sync_budget_seconds: float = 10.0
    run_jobs: bool = True
    app_ref: str = "service.app:app"
    max_attempts: int = 3
    lease_seconds: float = 15.0
    poll_seconds: float = 0.5
    job_seconds: float = 3600.0
    store_results: bool = True
    sync_limit_seconds: float | None = None
    memory_mb: float = 2048.0
    sync_workers: int = field(default_factory=cores)
    sync_wait_seconds: float = 10.0
    max_running: int = field(default_factory=cores)
    max_queued: int = 100
    max_body_bytes: int = 1 << 20
    store_mb: float = 512.0
    db_busy_seconds: float = 2.0
    calibrate: bool = True
    sync_seconds: float | None = None
    header_seconds: float = 10.0
    body_seconds: float = 60.0

    def __post_init__(self) -> None:
        if not self.job_seconds > 0:
            raise ValueError(
                f"ORBEQ_JOB_SECONDS must be a positive number of seconds, not {self.job_seconds!r}"
            )
        if self.sync_seconds is not None and not self.sync_seconds > 0:
            raise ValueError(f"ORBEQ_SYNC_SECONDS must be positive, not {self.sync_seconds!r}")
        if self.sync_limit_seconds is not None and not self.sync_limit_seconds > 0:
            raise ValueError(f"ORBEQ_SYNC_LIMIT must be positive, not {self.sync_limit_seconds!r}")
        for name in (
            "memory_mb",
            "sync_wait_seconds",
            "store_mb",
            "db_busy_seconds",
            "header_seconds",
            "body_seconds",
        ):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, not {getattr(self, name)!r}")
        for name in ("sync_workers", "max_running", "max_queued", "max_body_bytes"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be at least 1, not {getattr(self, name)!r}")

    @property
    def sync_limit(self) -> float:
        """Seconds after which a synchronous request is killed: ORBEQ_SYNC_LIMIT, by default 6 x the budget
        (at least the budget + 10 s):
        the budget is an estimate on a quiet machine, and a loaded one takes up to four times as long (issue 14);
        a route that stops itself at the budget, keeping its work (a synchronous atlas), has room to do so."""
        return (
            self.sync_limit_seconds
            if self.sync_limit_seconds is not None
            else max(6 * self.sync_budget_seconds, self.sync_budget_seconds + 10)
        )

    @property
    def hand_off_seconds(self) -> float:
        """Wall seconds a synchronous request is waited for before its running solve is moved to a job:
        ORBEQ_SYNC_SECONDS, by default the budget but at least `MIN_SYNC_SECONDS` (a route that refuses a request
        over its budget does so from the child within that: a tiny budget means 413s, not jobs)."""
        if self.sync_seconds is not None:
            return self.sync_seconds
        return max(self.sync_budget_seconds, MIN_SYNC_SECONDS)

    @property
    def memory_bytes(self) -> int:
        return int(self.memory_mb * 2**20)

    @property
    def store_bytes(self) -> int:
        """The store's cap in bytes (`ORBEQ_STORE_MB`): what every `Store` opened on the file keeps at most."""
        return int(self.store_mb * 2**20)

    @classmethod
    def from_env(cls, env: Mapping[str, str] = os.environ) -> Settings:
        """Settings from `ORBEQ_*` variables, defaults for the rest."""
        return cls(
            db_path=Path(env["ORBEQ_DB"]) if env.get("ORBEQ_DB") else default_db_path(env),
            dask_scheduler=env.get("ORBEQ_DASK_SCHEDULER") or None,
            dask_threads=int(env.get("ORBEQ_DASK_THREADS", "2")),
            dask_dashboard=env.get("ORBEQ_DASK_DASHBOARD") or None,
            sync_budget_seconds=float(env.get("ORBEQ_SYNC_BUDGET", "10")),
            run_jobs=_flag(env.get("ORBEQ_RUN_JOBS", "1")),
            app_ref=env.get("ORBEQ_APP") or "service.app:app",
            max_attempts=int(env.get("ORBEQ_MAX_ATTEMPTS", "3")),
            lease_seconds=float(env.get("ORBEQ_LEASE", "15")),
            job_seconds=float(env.get("ORBEQ_JOB_SECONDS", "3600")),
            store_results=_flag(env.get("ORBEQ_STORE_RESULTS", "1")),
            sync_limit_seconds=float(env["ORBEQ_SYNC_LIMIT"]) if env.get("ORBEQ_SYNC_LIMIT") else None,
            memory_mb=float(env.get("ORBEQ_MEMORY_MB", "2048")),
            sync_workers=int(env.get("ORBEQ_SYNC_WORKERS") or cores()),
            sync_wait_seconds=float(env.get("ORBEQ_SYNC_WAIT", "10")),
            max_running=int(env.get("ORBEQ_MAX_RUNNING") or cores()),
            max_queued=int(env.get("ORBEQ_MAX_QUEUED", "100")),
            max_body_bytes=int(env.get("ORBEQ_MAX_BODY", str(1 << 20))),
            store_mb=float(env.get("ORBEQ_STORE_MB", "512")),
            db_busy_seconds=float(env.get("ORBEQ_DB_BUSY", "2")),
            calibrate=_flag(env.get("ORBEQ_CALIBRATE", "1")),
            sync_seconds=float(env["ORBEQ_SYNC_SECONDS"]) if env.get("ORBEQ_SYNC_SECONDS") else None,
            header_seconds=float(env.get("ORBEQ_HEADER_SECONDS", "10")),
            body_seconds=float(env.get("ORBEQ_BODY_SECONDS", "60")),
        )

    def with_(self, **changes) -> Settings:
        """A copy with some fields changed."""
        return replace(self, **changes)

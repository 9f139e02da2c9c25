"""Settings of the service, read once from the environment; tests build their own.

| variable | default | meaning |
|---|---|---|
| `ORBEQ_DB` | `$XDG_STATE_HOME/orbeq/orbeq.sqlite3` (`~/.local/state/...`) | SQLite file holding jobs and results |
| `ORBEQ_DASK_SCHEDULER` | unset: an in-process `LocalCluster` | address of a running `dask scheduler`, e.g. `tcp://127.0.0.1:8786` |
| `ORBEQ_DASK_THREADS` | `2` | worker threads of the in-process cluster |
| `ORBEQ_SYNC_BUDGET` | `10` | seconds a synchronous request may take; longer work must go through `/v1/jobs` |
| `ORBEQ_RUN_JOBS` | `1` | `0`: store submitted jobs but leave running them to another server on the same store |
| `ORBEQ_APP` | `service.app:app` | the application a job runs its path on, `module:attribute` (an app or a factory) |
| `ORBEQ_MAX_ATTEMPTS` | `3` | a job whose runs were cut short (crash, kill) this many times is failed |
| `ORBEQ_LEASE` | `15` | seconds a server's claim on a job lasts without renewal |
| `ORBEQ_JOB_SECONDS` | `3600` | a run of a job older than this is stopped (at its next progress report) and the job fails |
| `ORBEQ_STORE_RESULTS` | `1` | `0`: do not keep synchronous answers in the store nor answer repeated requests from it |

The time limit is cooperative, like cancelling: a computation step that reports no progress
(one Groebner basis, one linear solve) cannot be interrupted in the middle; the job stops at
the first report after the limit.
"""
from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path


def default_db_path(env: Mapping[str, str] = os.environ) -> Path:
    """The per-user state file: `$XDG_STATE_HOME/orbeq/orbeq.sqlite3`."""
    state_home = env.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(state_home) / "orbeq" / "orbeq.sqlite3"


def _flag(text: str) -> bool:
    return text.strip().lower() not in ("0", "false", "no", "off", "")


@dataclass(frozen=True)
class Settings:
    db_path: Path
    dask_scheduler: str | None = None
    dask_threads: int = 2
    sync_budget_seconds: float = 10.0
    run_jobs: bool = True
    app_ref: str = "service.app:app"
    max_attempts: int = 3
    lease_seconds: float = 15.0
    poll_seconds: float = 0.5
    job_seconds: float = 3600.0
    store_results: bool = True

    def __post_init__(self) -> None:
        if not self.job_seconds > 0:
            raise ValueError(f"ORBEQ_JOB_SECONDS must be a positive number of seconds, not {self.job_seconds!r}")

    @classmethod
    def from_env(cls, env: Mapping[str, str] = os.environ) -> Settings:
        """Settings from `ORBEQ_*` variables, defaults for the rest."""
        return cls(
            db_path=Path(env["ORBEQ_DB"]) if env.get("ORBEQ_DB") else default_db_path(env),
            dask_scheduler=env.get("ORBEQ_DASK_SCHEDULER") or None,
            dask_threads=int(env.get("ORBEQ_DASK_THREADS", "2")),
            sync_budget_seconds=float(env.get("ORBEQ_SYNC_BUDGET", "10")),
            run_jobs=_flag(env.get("ORBEQ_RUN_JOBS", "1")),
            app_ref=env.get("ORBEQ_APP") or "service.app:app",
            max_attempts=int(env.get("ORBEQ_MAX_ATTEMPTS", "3")),
            lease_seconds=float(env.get("ORBEQ_LEASE", "15")),
            job_seconds=float(env.get("ORBEQ_JOB_SECONDS", "3600")),
            store_results=_flag(env.get("ORBEQ_STORE_RESULTS", "1")),
        )

    def with_(self, **changes) -> Settings:
        """A copy with some fields changed."""
        return replace(self, **changes)

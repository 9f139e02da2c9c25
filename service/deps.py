"""What a route may ask for (FastAPI `Depends`): the settings, the job store and runner, the atlas point store, the
measured speed and the request's time budget, all from the application that serves the request (`create_app` puts them on its state).

Routes take these as parameters instead of reaching into `request.app.state`, so each route reads as its inputs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from fastapi import Request

from service.atlas_store import PointStore
from service.budget import Budget
from service.cost import Speed
from service.jobs import answer_key, running_job
from service.runner import JobRunner
from service.settings import Settings
from service.store import Store


def get_settings(request: Request) -> Settings:
    """The settings the application was created with."""
    return request.app.state.settings


def get_store(request: Request) -> Store:
    """The SQLite store of jobs and answers."""
    return request.app.state.store


def get_runner(request: Request) -> JobRunner:
    """The job runner (Dask) of the application."""
    return request.app.state.runner


def get_speed(request: Request) -> Speed:
    """This machine's seconds per cost-model second as the application measures them (`service.cost`)."""
    return request.app.state.speed


def get_point_store(request: Request) -> PointStore:
    """The counted atlas points, in the same SQLite file, keyed with the application's version."""
    return PointStore(request.app.state.settings.db_path, request.app.version)


def sync_budget(request: Request) -> Budget:
    """The budget of this request: the settings' synchronous budget, unlimited inside a job."""
    if running_job() is not None:
        return Budget(math.inf)
    settings = getattr(request.app.state, "settings", None)
    return Budget(float(getattr(settings, "sync_budget_seconds", 10.0)))


StoredJson = Callable[[str, Any], "str | None"]
"""`stored(path, request)`: the stored JSON answer (text) of POST `request` to `path`, None when there is none."""


def stored_json(request: Request) -> StoredJson:
    """The stored answers of this application's store (nothing when `ORBEQ_STORE_RESULTS=0` or unreadable)."""
    app = request.app
    settings = getattr(app.state, "settings", None)
    store = getattr(app.state, "store", None)

    def stored(path: str, body: Any) -> str | None:
        if store is None or not getattr(settings, "store_results", False):
            return None
        key = answer_key(app, path, body)
        try:
            found = store.answer(key) if key is not None else None
        except Exception:  # noqa: BLE001 - a store that cannot be read only costs a computation
            return None
        return found.body.decode("utf-8") if found is not None and found.is_json else None

    return stored

"""What identifies a request: its path, its JSON as the route's model reads it, and the code version.

The same request in any spelling (key order, "1/2" or 0.5) is one key; a changed code is another.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any

from fastapi import FastAPI
from fastapi.routing import APIRoute
from pydantic import ValidationError

from service.jobs.introspection import JOBS_PATH, body_model, find_post_route


def request_key(path: str, request: Any, version: str) -> str:
    """The identity of a request: same path, same JSON (keys in any order), same version."""
    text = json.dumps({"v": version, "path": path, "request": request}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def answer_version(app: FastAPI) -> str:
    """The version that keys stored answers: the app's, plus the fingerprint of its code when create_app set one."""
    return getattr(app.state, "answer_version", None) or app.version


def canonical_request(route: APIRoute | None, request: Any) -> Any | None:
    """The request as its route's model reads it, dumped back (exact numbers as reduced fractions, defaults filled):
    the same request in any spelling ("1/2", 0.5, "0.50") is one key. None when the model refuses it."""
    model = body_model(route) if route is not None else None
    if model is None:
        return request
    try:
        return model.model_validate(request).model_dump(mode="json", by_alias=True)
    except (ValidationError, ValueError, TypeError):
        return None


def answer_key(app: FastAPI, path: str, request: Any) -> str | None:
    """The `results` key of `request` on `path` of `app`; None when the route refuses the request."""
    canonical = canonical_request(find_post_route(app, path), request)
    return None if canonical is None else request_key(path, canonical, answer_version(app))


def is_model_path(path: str) -> bool:
    """A path whose answers are stored: under /v1/, jobs excepted."""
    return path.startswith("/v1/") and not (path == JOBS_PATH or path.startswith(JOBS_PATH + "/"))

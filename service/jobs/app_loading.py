"""The application a job runs, named `module:attribute` (ORBEQ_APP, by default `service.app:app`)."""

from __future__ import annotations

import importlib
from functools import lru_cache

from fastapi import FastAPI


def load_app(app_ref: str) -> FastAPI:
    """The application named `module:attribute`, the attribute an app or a factory of one."""
    return _load_app(app_ref)


@lru_cache(maxsize=8)
def _load_app(app_ref: str) -> FastAPI:
    module_name, _, attribute = app_ref.partition(":")
    target = getattr(importlib.import_module(module_name), attribute or "app")
    if not isinstance(target, FastAPI):
        target = target()
    if not isinstance(target, FastAPI):
        raise TypeError(f"{app_ref} is not a FastAPI application nor a factory of one")
    return target

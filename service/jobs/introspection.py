"""The application's POST routes, found by path, and the pydantic model of a route's body."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from fastapi import FastAPI
from fastapi.routing import APIRoute
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails
from starlette.routing import compile_path

JOBS_PATH = "/v1/jobs"


def _post_routes(routes, prefix: str = "") -> Iterator[tuple[str, APIRoute]]:
    """(full path template, route) of every POST route, through included routers of any FastAPI version."""
    for route in routes:
        if isinstance(route, APIRoute):
            if route.methods and "POST" in route.methods:
                yield prefix + route.path, route
            continue
        inner = getattr(route, "original_router", None)
        if inner is not None:
            context = getattr(route, "include_context", None)
            yield from _post_routes(inner.routes, prefix + str(getattr(context, "prefix", "") or ""))


def find_post_route(app: FastAPI, path: str) -> APIRoute | None:
    """The route of `app` answering POST `path`, jobs excepted."""
    if path == JOBS_PATH or path.startswith(JOBS_PATH + "/"):
        return None
    for template, route in _post_routes(app.router.routes):
        regex, _, _ = compile_path(template)
        if regex.match(path):
            return route
    return None


class PostRoutes:
    """find_post_route, remembered per path (a handful of model paths; at most 1024 kept)."""

    def __init__(self, app: FastAPI):
        self.app = app
        self._known: dict[str, APIRoute] = {}

    def __call__(self, path: str) -> APIRoute | None:
        if path not in self._known:
            route = find_post_route(self.app, path)
            if route is None or len(self._known) >= 1024:
                return route
            self._known[path] = route
        return self._known[path]


def body_model(route: APIRoute) -> type[BaseModel] | None:
    """The pydantic model of the route's whole body, when it has exactly one."""
    params = route.dependant.body_params
    if len(params) != 1:
        return None
    annotation = params[0].field_info.annotation
    embed = getattr(params[0].field_info, "embed", False)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel) and not embed:
        return annotation
    return None


def validation_errors(route: APIRoute, request: Any) -> list[ErrorDetails] | None:
    """Field-level errors of `request` for the route's body model, None when it validates (or has none)."""
    model = body_model(route)
    if model is None:
        return None
    try:
        model.model_validate(request)
    except ValidationError as exc:
        return exc.errors(include_url=False)
    return None

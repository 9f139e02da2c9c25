"""The routers the app mounts, explicitly and in this order (the OpenAPI page's order)."""

from __future__ import annotations

from fastapi import APIRouter

from service import explorer
from service.routes import (
    atlas,
    chain,
    jobs,
    precession,
    rigid_body,
    rigid_body_figure,
    three_body,
    two_body,
    two_body_figure,
)

ROUTERS: list[APIRouter] = [
    atlas.router,
    chain.router,
    jobs.router,
    precession.router,
    rigid_body.router,
    rigid_body_figure.router,
    three_body.router,
    two_body.router,
    two_body_figure.router,
    explorer.router,  # the explorer page at /
]
"""Every router of the API, explicitly: a new one is added to this list."""

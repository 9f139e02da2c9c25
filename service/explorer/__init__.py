"""The explorer: a page at / that drives the API from a browser (forms, results table, figures, jobs).

Forms for every equilibria route, the chain (/v1/chain/equilibria, 1 to 6 bodies, presets of seed 000 and 001),
precession and the atlas; a results table with verdicts, margins and `feasible` (and why not); a 3-D view of the
selected equilibrium drawn on a canvas by the page itself (drag to turn, wheel to zoom) and a gallery of the stable
ones; the atlas's grid points as computed. Each answer says where it came from (computed now, the store, a job).

Plain HTML, CSS and JavaScript files of this folder, served by `router` (no CDN, no build step, nothing fetched
from elsewhere: it works air-gapped). The page only calls the public endpoints (/v1/..., /v1/jobs), as any client.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, HTTPException
from fastapi.responses import FileResponse, RedirectResponse

FOLDER = Path(__file__).resolve().parent
ASSETS = {
    "explorer.js": "text/javascript; charset=utf-8",
    "explorer.css": "text/css; charset=utf-8",
}
"""The files the page loads besides itself, with their media types (nothing else in the folder is served)."""

router = APIRouter(include_in_schema=False)


@router.get("/")
def page() -> FileResponse:
    """The explorer page."""
    return FileResponse(FOLDER / "index.html", media_type="text/html; charset=utf-8")


@router.get("/explorer")
def page_alias() -> RedirectResponse:
    return RedirectResponse("/", status_code=307)


@router.get("/explorer/{name}")
def asset(name: str) -> FileResponse:
    """One of the page's own scripts or stylesheets."""
    media_type = ASSETS.get(name)
    if media_type is None:
        raise HTTPException(status_code=404, detail=f"no such file of the explorer: {name[:64]}")
    return FileResponse(FOLDER / name, media_type=media_type, headers={"Cache-Control": "no-cache"})

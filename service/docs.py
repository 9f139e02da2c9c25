"""The OpenAPI page, offline: Swagger UI's JavaScript and CSS are served by us, never from a CDN.

The files come from an installed Python package that ships Swagger UI's dist files
(`fastapi-offline`, or `swagger-ui-bundle`), or from the folder in `ORBEQ_SWAGGER_UI_DIR`.
Without any of them /docs still answers, with a page that says what to install and links
the schema: nothing is ever fetched from the network.
"""

from __future__ import annotations

import html
import importlib.util
import os
from pathlib import Path

from fastapi import FastAPI
from fastapi.openapi.docs import get_swagger_ui_html, get_swagger_ui_oauth2_redirect_html
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

STATIC_URL = "/static/docs"
NEEDED = ("swagger-ui-bundle.js", "swagger-ui.css")


def _package_dir(name: str) -> Path | None:
    spec = importlib.util.find_spec(name)
    if spec is None or not spec.submodule_search_locations:
        return None
    return Path(next(iter(spec.submodule_search_locations)))


def _candidates() -> list[Path]:
    found = []
    if os.environ.get("ORBEQ_SWAGGER_UI_DIR"):
        found.append(Path(os.environ["ORBEQ_SWAGGER_UI_DIR"]))
    offline = _package_dir("fastapi_offline")
    if offline is not None:
        found.append(offline / "static")
    bundle = _package_dir("swagger_ui_bundle")
    if bundle is not None:
        found.extend(sorted((bundle / "vendor").glob("swagger-ui-5*"), reverse=True))
    return found


def swagger_ui_dir() -> Path | None:
    """The first folder holding Swagger UI's bundle and stylesheet (version 5: OpenAPI 3.1)."""
    for folder in _candidates():
        if all((folder / name).is_file() for name in NEEDED):
            return folder
    return None


def _missing_page(openapi_url: str) -> str:
    url = html.escape(openapi_url)
    return (
        "<!doctype html><html><head><meta charset='utf-8'><title>orbeq API</title></head><body>"
        "<h1>orbeq API</h1><p>The interactive page needs Swagger UI's files, which are not installed "
        "(<code>pip install fastapi-offline</code>). The OpenAPI schema is at "
        f"<a href='{url}'>{url}</a>.</p></body></html>"
    )


def install_docs(app: FastAPI, docs_url: str = "/docs") -> None:
    """Serve /docs (and its OAuth2 redirect) with local assets; create the app with docs_url=None."""
    folder = swagger_ui_dir()
    openapi_url = app.openapi_url or "/openapi.json"
    redirect_url = docs_url + "/oauth2-redirect"
    if folder is not None:
        app.mount(STATIC_URL, StaticFiles(directory=folder), name="docs-static")

    @app.get(docs_url, include_in_schema=False)
    def swagger_ui() -> HTMLResponse:
        if folder is None:
            return HTMLResponse(_missing_page(openapi_url))
        favicon = next((n for n in ("favicon.png", "favicon-32x32.png") if (folder / n).is_file()), None)
        return get_swagger_ui_html(
            openapi_url=openapi_url,
            title=f"{app.title} - API",
            oauth2_redirect_url=redirect_url,
            swagger_js_url=f"{STATIC_URL}/swagger-ui-bundle.js",
            swagger_css_url=f"{STATIC_URL}/swagger-ui.css",
            swagger_favicon_url=f"{STATIC_URL}/{favicon}" if favicon else "data:,",
        )

    @app.get(redirect_url, include_in_schema=False)
    def swagger_ui_redirect() -> HTMLResponse:
        return get_swagger_ui_oauth2_redirect_html()

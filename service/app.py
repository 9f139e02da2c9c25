"""The FastAPI application: thin routes over the library, models at the edge."""
from __future__ import annotations

from fastapi import FastAPI
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse

from service.routes import discover


def create_app() -> FastAPI:
    """Build the application with every model's router mounted under /v1."""
    app = FastAPI(
        title="orbeq",
        version="0.1.0",
        description=(
            "Equilibrium orientations of multi-body satellites on a circular orbit, "
            "computed exactly (Groebner bases) and certified (interval arithmetic), "
            "with stability verdicts."
        ),
    )

    @app.exception_handler(RequestValidationError)
    async def _validation_error(request, exc: RequestValidationError):
        errors = [
            {"loc": list(e.get("loc", ())), "msg": e.get("msg", ""), "type": e.get("type", "")}
            for e in exc.errors()
        ]
        return JSONResponse(status_code=422, content={"detail": errors})

    @app.get("/healthz", tags=["service"])
    def healthz() -> dict:
        return {"status": "ok"}

    for router in discover():
        app.include_router(router)
    return app


app = create_app()

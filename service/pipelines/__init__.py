"""Each model's pipeline as a plain function, request model in, answer model out, free of the web framework.

The routes call them; so does the CLI (`orbeq call`), which imports only the pipeline of the path it calls.
`PIPELINES` maps an endpoint to the module that holds its `Request` model and its `answer(req, budget)`.
"""

from __future__ import annotations

import importlib
from types import ModuleType

PIPELINES = {
    "/v1/two-body/equilibria": "service.pipelines.two_body",
    "/v1/rigid-body/equilibria": "service.pipelines.rigid_body",
    "/v1/chain/equilibria": "service.pipelines.chain",
}


def pipeline(path: str) -> ModuleType | None:
    """The pipeline module of an endpoint path (imported now), None for the endpoints that have none."""
    name = PIPELINES.get(path.rstrip("/"))
    return importlib.import_module(name) if name else None

"""The models an atlas can sweep, by the name requests use: the one place that lists them.

`count_points` is the unit of work sent to a Dask worker: a run of points of one model, exact parameters as strings
(`count_point` one of them).
"""

from __future__ import annotations

import gc
import threading
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from fractions import Fraction

from mechanics.atlas.spec import AtlasModel
from mechanics.chain.atlas import CHAIN_ATLAS
from mechanics.rigid_body.atlas import RIGID_BODY_ATLAS
from mechanics.two_body.atlas import TWO_BODY_ATLAS

MODELS: dict[str, AtlasModel] = {
    "two-body": TWO_BODY_ATLAS,
    "rigid-body": RIGID_BODY_ATLAS,
    "chain": CHAIN_ATLAS,
}


def count_point(model: str, params: Mapping[str, str]) -> dict:
    """Count one point given exact parameters as strings."""
    with collector_paused():
        return MODELS[model].count({k: Fraction(v) for k, v in params.items()}).to_dict()


def count_points(model: str, batch: Sequence[Mapping[str, str]]) -> list[dict]:
    """Count a run of points in order (neighbours on the grid: their strata are met again, groebner.strata); the
    unit of work sent to a Dask worker."""
    return [count_point(model, params) for params in batch]


class _CollectorPause:
    """Python's cycle collector off while any point is counted (nested, or in several threads), back as it was after.

    A count at a generic point makes no reference cycles (refcounting frees all it allocates; tests/atlas checks it),
    yet the collector would walk its young objects hundreds of times a point (about 2 % of an atlas point). Cycles made
    meanwhile (an exception's traceback in a count, a Dask worker's own threads) are collected once no count runs.
    """

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.depth = 0
        self.was_enabled = True

    @contextmanager
    def __call__(self) -> Iterator[None]:
        with self.lock:
            if self.depth == 0:
                self.was_enabled = gc.isenabled()
                gc.disable()
            self.depth += 1
        try:
            yield
        finally:
            with self.lock:
                self.depth -= 1
                if self.depth == 0 and self.was_enabled:
                    gc.enable()


collector_paused = _CollectorPause()

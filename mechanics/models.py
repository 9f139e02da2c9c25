"""The models an atlas can sweep, by the name requests use: the one place that lists them.

`count_point` is the unit of work sent to a Dask worker: one point of one model, exact parameters as strings.
"""

from __future__ import annotations

from collections.abc import Mapping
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
    """Count one point given exact parameters as strings; the unit of work sent to a Dask worker."""
    return MODELS[model].count({k: Fraction(v) for k, v in params.items()}).to_dict()

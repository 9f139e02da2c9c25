"""Figure requests for the spatial models: the equilibria request plus how to draw it."""

from __future__ import annotations

from typing import Literal

from pydantic import ConfigDict, Field

from schemas.common import Strict
from schemas.rigid_body import EXAMPLE as RIGID_BODY_EXAMPLE
from schemas.rigid_body import RigidBodyRequest
from schemas.two_body import PHYSICAL_EXAMPLE, TwoBodyRequest

Which = Literal["stable", "not-unstable", "all"]

WHICH_DESCRIPTION = (
    "which equilibria to draw by verdict: 'stable' (energy-stable only), 'not-unstable' (every verdict but "
    "'unstable': stable, linearly stable, undetermined), 'all'"
)


class DrawingOptions(Strict):
    """How to lay out a page of spatial equilibria."""

    columns: int = Field(4, ge=1, le=8, description="panels per row")
    merge: bool = Field(
        True, description="one panel per distinct picture (equilibria that draw the same, with a count)"
    )
    max_panels: int = Field(
        48, ge=1, le=600, description="at most this many panels; the title says when some are left out"
    )
    families: bool = Field(True, description="also draw one member of each family when the answer gives one")


class RigidBodyFigureRequest(RigidBodyRequest, DrawingOptions):
    """One body's equilibria (the /v1/rigid-body/equilibria request) and the drawing options."""

    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"examples": [{**RIGID_BODY_EXAMPLE, "which": "stable"}]}
    )

    which: Which = Field("all", description=WHICH_DESCRIPTION)


class TwoBodyFigureRequest(TwoBodyRequest, DrawingOptions):
    """Two hinged bodies' equilibria (the /v1/two-body/equilibria request) and the drawing options.

    The default draws the equilibria that are not proven unstable: the candidates for a design.
    """

    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"examples": [{**PHYSICAL_EXAMPLE, "which": "stable"}]}
    )

    which: Which = Field("not-unstable", description=WHICH_DESCRIPTION)


def equilibria_request(req: DrawingOptions, model_cls):
    """The equilibria request inside a figure request (the drawing options dropped), as the equilibria route takes it."""
    return model_cls.model_validate({name: getattr(req, name) for name in model_cls.model_fields})

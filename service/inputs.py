"""Requests -> the models' parameters: the one place that reads the edge's schemas into mechanics types.

Routes, the cost estimate and the figures read a request the same way from here (routes.two_body, cost,
routes.two_body_figure used to share the route module's private helpers).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, SupportsFloat

from mechanics.core.geometry.parameters import (
    HingedBody,
    Inertia,
    TwoBodyCoefficients,
    dimensionless_coefficients,
    two_body_coefficients,
)
from schemas.two_body import TwoBodyRequest

if TYPE_CHECKING:
    from mechanics.chain.model import ChainModel
    from mechanics.drawing.spatial import Matrix, Vector
    from schemas.chain import ChainRequest


def chain_model(req: ChainRequest) -> ChainModel:
    """A chain request as the library's exact description (the pipeline, the gate's estimate and the figure)."""
    from mechanics.chain.model import ChainBody, ChainModel  # a two-body request never loads the chain model

    return ChainModel(
        tuple(
            ChainBody(mass=b.mass, inertia=b.tensor(), prev=b.hinges()[0], next=b.hinges()[1])
            for b in req.bodies
        ),
        planar=req.planar,
    )


def hinged_body(b) -> HingedBody:
    """A request's body (mass, principal moments, hinge a_i on its x axis) as the model's HingedBody."""
    return HingedBody(mass=b.mass, inertia=Inertia(b.inertia.A, b.inertia.B, b.inertia.C), hinge=b.hinge)


def two_bodies(req: TwoBodyRequest) -> tuple[HingedBody, HingedBody] | None:
    """The physical bodies of a two-body request; None for dimensionless input (it has no kinetic energy)."""
    if req.dimensionless is not None:
        return None
    return hinged_body(req.body1), hinged_body(req.body2)


def coefficients_of(req: TwoBodyRequest) -> TwoBodyCoefficients:
    """The coefficients D1, D2, D3, K of V (seed 001) of a two-body request, physical or dimensionless."""
    if req.dimensionless is not None:
        d = req.dimensionless
        return dimensionless_coefficients(d.m1, d.m2, d.n1, d.n2, d.coupling_sign)
    return two_body_coefficients(hinged_body(req.body1), hinged_body(req.body2))


def vector3(v: Sequence[SupportsFloat]) -> Vector:
    """Three numbers of an answer or a request (a hinge point, a row of a matrix) as the drawing's vector."""
    x, y, z = v
    return (float(x), float(y), float(z))


def matrix3(m: Sequence[Sequence[SupportsFloat]]) -> Matrix:
    """A 3 x 3 matrix of an answer (a direction-cosine matrix, rows X, Y, Z) as the drawing's matrix."""
    a, b, c = m
    return (vector3(a), vector3(b), vector3(c))

"""What a request will cost, told before it runs: the case of the parameters and the bit size of their rationals.

`mechanics.two_body.cost` tells the case (generic, families, axisymmetric, K = 0) for small rationals. The
Groebner basis over Q grows with the coefficients' size: measured on the 2-core build machine (one solve,
generic point m = (17/10, 1/2), n = (1/3, 5/7) each shifted by 1/q): small ratios 9-13 s, q of 8 digits
(ratios of about 60 bits) 18.7 s, q of 16 digits (about 110 bits) 35 s; with 60-digit (400-bit) rationals a solve ran for over six minutes (issue 14). The factor
1 + b/120 + (b/250)^2 of the extra bits b over the 14-bit baseline (m = 27/10 and the like) follows these figures and grows faster
beyond them (the growth of a Groebner basis in the coefficient size is not linear).

`request_estimate` gives the cost of a job submission (`POST /v1/jobs`) so that work beyond the job time limit
is refused before it is queued.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from mechanics.core.parameters import TwoBodyCoefficients
from mechanics.two_body.cost import SolveCost, two_body_cost
from schemas.atlas import AtlasFigureRequest, AtlasRequest
from schemas.two_body import TwoBodyRequest
from service.inputs import coefficients_of

BASELINE_BITS = 14
"""Bit size (numerator plus denominator) of the rationals the case figures were measured at."""


def ratio_bits(value: Fraction) -> int:
    """Bits of numerator plus denominator of an exact rational."""
    value = Fraction(value)
    return abs(value.numerator).bit_length() + value.denominator.bit_length()


def coefficient_bits(c: TwoBodyCoefficients) -> int:
    """The largest bit size among the coefficients (2.1), scaled by K (or the first nonzero one): the paper's m_i, n_i."""
    entries = [*c.D1, *c.D2, *c.D3, c.K]
    reference = c.K if c.K != 0 else next((x for x in entries if x != 0), Fraction(1))
    return max(ratio_bits(Fraction(x) / reference) for x in entries if x != 0) if any(entries) else 0


def bit_factor(bits: int) -> float:
    """How many times longer than at the baseline a solve with `bits`-bit coefficients takes (fit above)."""
    extra = max(0, bits - BASELINE_BITS)
    return 1.0 + extra / 120.0 + (extra / 250.0) ** 2


def two_body_estimate(c: TwoBodyCoefficients) -> SolveCost:
    """`mechanics.two_body.cost` at `c`, scaled by the bit size of its coefficients."""
    base = two_body_cost(c)
    bits = coefficient_bits(c)
    factor = bit_factor(bits)
    if factor < 1.05:
        return base
    return SolveCost(base.seconds * factor, f"{base.case}, {bits}-bit coefficients")


def parameters_factor(values: list[Fraction]) -> float:
    """The bit factor of an atlas: its fixed values and sweep ends (grid points between them are no larger)."""
    return bit_factor(max((ratio_bits(v) for v in values), default=0))


def atlas_point_seconds(model: str, values: list[Fraction]) -> float:
    """One atlas point of `model`: its typical solve, for two bodies scaled by the bit size of the atlas's rationals
    (its fixed values and sweep ends), as a two-body solve is (`two_body_estimate`)."""
    from mechanics.models import MODELS  # the atlases (and sympy, for their boundaries) only when asked

    per_point = MODELS[model].seconds_per_point
    if model == "two-body":
        per_point *= parameters_factor(values)
    return per_point


@dataclass(frozen=True)
class Estimate:
    seconds: float
    what: str


def request_estimate(path: str, request: Any) -> Estimate | None:
    """The estimated seconds of a request on `path` (already validated), None for paths without an estimate."""
    if path in ("/v1/two-body/equilibria", "/v1/two-body/figure"):
        fields = TwoBodyRequest.model_fields
        physics = {k: v for k, v in request.items() if k in fields}  # a figure request adds drawing options
        cost = two_body_estimate(coefficients_of(TwoBodyRequest.model_validate(physics)))
        return Estimate(cost.seconds, f"a two-body solve at {cost.case}")
    if path in ("/v1/atlas", "/v1/atlas/csv", "/v1/atlas/figure"):
        req = (AtlasFigureRequest if path == "/v1/atlas/figure" else AtlasRequest).model_validate(request)
        size = 1
        for s in req.sweep:
            size *= s.steps
        per_point = atlas_point_seconds(
            req.model, [*req.fixed.values(), *(x for s in req.sweep for x in (s.start, s.stop))]
        )
        edges = size * len(req.sweep)
        return Estimate((size + min(edges, size) * req.refine / 4) * per_point, f"an atlas of {size} points")
    return None

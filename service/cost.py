"""What a request will cost, told before it runs, in this machine's seconds.

One cost model per solve, in the model's seconds: `mechanics.two_body.cost.solve_cost` (the case of the parameters
and the bit size of their rationals) for a two-body request and for every point of a two-body atlas (the atlas
model's `seconds_per_point` is the same function), `seconds_per_point` of the other atlas models.

`SPEED` turns the model's seconds into this machine's: per model, the median of measured / estimated over its last
solves (`Speed.WINDOW`), recorded by the server around each synchronous solve (`service.gate`) and once at start
from a fixed small solve (`calibrate`); a model not measured yet takes the median of all models (the machine), and
with nothing measured the factor is 1. The synchronous budget and the job time limit are compared with these
calibrated estimates.

`request_estimate` gives the cost of a request on a path that has an estimate (two-body, atlas): the gate refuses
work over the budget before it runs, and a job submission beyond the job time limit before it is queued.
"""

from __future__ import annotations

import itertools
import statistics
import threading
from collections import deque
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from mechanics.atlas.spec import AtlasSpec, Sweep
from mechanics.core.parameters import TwoBodyCoefficients
from mechanics.two_body.cost import (
    BASELINE_BITS,
    GENERIC_SECONDS,
    SolveCost,
    bit_factor,
    coefficient_bits,
    ratio_bits,
    solve_cost,
)
from schemas.two_body import TwoBodyRequest
from service.inputs import coefficients_of

if (
    TYPE_CHECKING
):  # the atlas's request models load only with an atlas request (`orbeq call` of one solve skips them)
    from schemas.atlas import AtlasRequest

__all__ = [
    "BASELINE_BITS",
    "SPEED",
    "Estimate",
    "Speed",
    "atlas_point_seconds",
    "bit_factor",
    "coefficient_bits",
    "ratio_bits",
    "request_estimate",
    "two_body_estimate",
]


class Speed:
    """This machine's seconds per model second, per model: the median ratio measured / estimated of recent solves."""

    WINDOW = 15
    """Solves per model the median is taken over."""

    BOUNDS = (0.02, 50.0)
    """A ratio is clipped to these (a solve answered from a cache, a machine stalled by a debugger)."""

    def __init__(self, window: int = WINDOW):
        self.window = window
        self._ratios: dict[str, deque[float]] = {}
        self._lock = threading.Lock()

    def record(self, model: str, estimated: float, measured: float) -> None:
        """One solve of `model`: estimated in the model's seconds, measured in wall seconds."""
        if not (estimated > 0 and measured >= 0):
            return
        low, high = self.BOUNDS
        ratio = min(high, max(low, measured / estimated))
        with self._lock:
            self._ratios.setdefault(model, deque(maxlen=self.window)).append(ratio)

    def factor(self, model: str) -> float:
        """Wall seconds per model second of `model`: its median, else the median of every model's, else 1."""
        with self._lock:
            own = list(self._ratios.get(model, ()))
            every = [r for ratios in self._ratios.values() for r in ratios]
        if own:
            return statistics.median(own)
        return statistics.median(every) if every else 1.0

    def snapshot(self) -> dict[str, dict[str, float]]:
        """Per model: the factor and how many solves it is the median of."""
        with self._lock:
            models = {m: len(r) for m, r in self._ratios.items()}
        return {m: {"factor": self.factor(m), "solves": n} for m, n in models.items()}

    def clear(self) -> None:
        with self._lock:
            self._ratios.clear()


SPEED = Speed()
"""The speed estimates use when no other is given: factor 1 (the model's seconds) until `use` names the serving
application's (`create_app` gives each application its own `Speed`; its forked children compute with a copy)."""


def use(speed: Speed) -> None:
    """Make `speed` the one estimates use in this process (a child computing for an application does this)."""
    global SPEED
    SPEED = speed


CALIBRATION = (
    "/v1/two-body/equilibria",
    {"dimensionless": {"m1": "17/10", "m2": "1/2", "n1": "1/3", "n2": "5/7"}},
)
"""The fixed small solve timed at start (SPEC's generic point: about a second of one core)."""


def calibrate(app: Any, speed: Speed, seconds: float = 120.0) -> float | None:
    """Time `CALIBRATION` in a child process of `app` and record it in `speed`; the factor, None if it failed."""
    import json
    import time

    from service.gate import answer_in_child
    from service.isolation import Stopped, run_isolated

    path, request = CALIBRATION
    estimate = request_estimate(path, request, Speed())
    start = time.monotonic()
    try:
        status, _, _ = run_isolated(
            answer_in_child,
            (app, path, json.dumps(request).encode(), "application/json"),
            seconds=seconds,
            purpose="calibration",
        )
    except Stopped:
        return None
    if status != 200 or estimate is None:
        return None
    speed.record(estimate.model, estimate.model_seconds, time.monotonic() - start)
    return speed.factor(estimate.model)


@dataclass(frozen=True)
class Estimate:
    """The cost of a request: `seconds` on this machine, `model_seconds` in its cost model, of `model`."""

    seconds: float
    what: str
    model: str = ""
    model_seconds: float = 0.0


def calibrated(model: str, model_seconds: float, speed: Speed | None = None) -> float:
    """The model's seconds as this machine's."""
    return model_seconds * (speed or SPEED).factor(model)


def two_body_estimate(c: TwoBodyCoefficients, speed: Speed | None = None) -> SolveCost:
    """The seconds a two-body solve at `c` takes on this machine: `mechanics.two_body.cost.solve_cost`, calibrated."""
    cost = solve_cost(c)
    return SolveCost(calibrated("two-body", cost.seconds, speed), cost.case)


def parameters_factor(values: list[Fraction]) -> float:
    """The bit factor of an atlas: its fixed values and sweep ends (grid points between them are no larger)."""
    return bit_factor(max((ratio_bits(v) for v in values), default=0))


def atlas_point_seconds(model: str, values: list[Fraction], speed: Speed | None = None) -> float:
    """One atlas point of `model` on this machine when only the atlas's numbers are known (its fixed values and sweep
    ends, not their names): for two bodies the model's generic solve at their bit size, as `solve_cost` has it.
    Given the atlas itself, `spec_point_seconds` judges each point's case."""
    if model == "two-body":
        return calibrated(model, GENERIC_SECONDS * parameters_factor(values), speed)
    return calibrated(model, model_point_seconds(model, {}), speed)


def model_point_seconds(model: str, p: dict) -> float:
    """The model's seconds of one point of `model` (`seconds_per_point(p)`; a plain number is taken as it is)."""
    from mechanics.models import MODELS  # the atlases (and sympy, for their boundaries) only when asked

    per_point = MODELS[model].seconds_per_point
    return float(per_point(p)) if callable(per_point) else float(per_point)


SAMPLES_PER_AXIS = 8
"""An atlas is estimated from up to this many values per swept axis (its ends included)."""


def _sample(steps: int) -> list[int]:
    if steps <= SAMPLES_PER_AXIS:
        return list(range(steps))
    return sorted({round(i * (steps - 1) / (SAMPLES_PER_AXIS - 1)) for i in range(SAMPLES_PER_AXIS)})


def spec_point_seconds(spec: AtlasSpec, speed: Speed | None = None) -> float:
    """The mean seconds of one point of the atlas on this machine: the model's cost of each point of a sub-grid
    (every point up to 8 per axis, else 8 evenly spaced ones, the ends included), calibrated."""
    indices = itertools.product(*(_sample(s.steps) for s in spec.sweeps))
    costs = [model_point_seconds(spec.model, spec.params(index)) for index in indices]
    return calibrated(spec.model, statistics.fmean(costs), speed) if costs else 0.0


def atlas_spec(req: AtlasRequest) -> AtlasSpec:
    """The grid an atlas request sweeps."""
    if req.chain is not None:  # every field of the chain not swept is fixed, by its path
        swept = {s.name for s in req.sweep}
        fixed = {k: v for k, v in req.chain.leaves().items() if k not in swept}
        return AtlasSpec(req.model, fixed, tuple(Sweep(s.name, s.start, s.stop, s.steps) for s in req.sweep))
    fixed = dict(req.fixed)
    if req.model == "two-body":
        fixed["coupling_sign"] = Fraction(req.coupling_sign)
    return AtlasSpec(req.model, fixed, tuple(Sweep(s.name, s.start, s.stop, s.steps) for s in req.sweep))


TWO_BODY_PATHS = ("/v1/two-body/equilibria", "/v1/two-body/figure")
ATLAS_PATHS = ("/v1/atlas", "/v1/atlas/csv", "/v1/atlas/figure")


def request_estimate(path: str, request: Any, speed: Speed | None = None) -> Estimate | None:
    """The estimated seconds of a request on `path` (already validated), None for paths without an estimate."""
    speed = speed or SPEED
    if path in TWO_BODY_PATHS:
        fields = TwoBodyRequest.model_fields
        physics = {k: v for k, v in request.items() if k in fields}  # a figure request adds drawing options
        cost = solve_cost(coefficients_of(TwoBodyRequest.model_validate(physics)))
        return Estimate(
            calibrated("two-body", cost.seconds, speed),
            f"a two-body solve at {cost.case}",
            "two-body",
            cost.seconds,
        )
    if path in ATLAS_PATHS:
        from schemas.atlas import AtlasFigureRequest, AtlasRequest

        req = (AtlasFigureRequest if path == "/v1/atlas/figure" else AtlasRequest).model_validate(request)
        spec = atlas_spec(req)
        edges = spec.size * len(req.sweep)
        points = spec.size + min(edges, spec.size) * req.refine / 4
        seconds = points * spec_point_seconds(spec, speed)
        factor = speed.factor(req.model)
        return Estimate(seconds, f"an atlas of {spec.size} points", req.model, seconds / factor)
    return None

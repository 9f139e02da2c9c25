"""What a request will cost, told before it runs, in this machine's seconds.

One cost model per solve, in the model's seconds: `mechanics.two_body.cost.solve_cost` (the case of the parameters
and the bit size of their rationals) for a two-body request and for every point of a two-body atlas (the atlas
model's `seconds_per_point` is the same function), `seconds_per_point` of the other atlas models.

A `Speed` turns the model's seconds into this machine's, and no client can move the machine's part of it:

- the machine's factor (per model) is the median measured / estimated of the fixed small solve timed at start
  (`calibrate`), which no request chooses; with nothing calibrated it is 1 (the model's seconds);
- a synchronous solve (`service.gate`) re-estimates only its own cost class (the case of its parameters): the
  median of the class's recent ratios with `Speed.PRIOR` votes for the machine's factor, so that a few slow requests
  of a class change nothing; the ratios decay (`Speed.MAX_AGE`), and a class stays within `Speed.CLASS_RANGE` of
  the machine.

The synchronous budget and the job time limit are compared with these calibrated estimates.

One source of truth: each application has its own `Speed` (`app.state.speed`); its gate estimates with it, and it
is the one in use (`serving`, `current_speed`) while the application serves a request, so that the route's estimate
is the gate's, in the server and in its forked children alike. Outside a request (`orbeq call`, a test) the estimates
use `SPEED`, a neutral speed nothing records into (factor 1).

`request_estimate` gives the cost of a request on a path that has an estimate (two-body, chain, atlas): the gate
refuses work over the budget before it runs, and a job submission beyond the job time limit (or out of every engine's
reach) before it is queued.
"""

from __future__ import annotations

import contextvars
import itertools
import statistics
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from mechanics.atlas.spec import AtlasSpec, Sweep
from mechanics.core.geometry.parameters import TwoBodyCoefficients
from mechanics.two_body.cost import (
    BASELINE_BITS,
    GENERIC_SECONDS,
    SolveCost,
    bit_factor,
    coefficient_bits,
    ratio_bits,
    solve_cost,
    two_body_cost,
)
from schemas.two_body import TwoBodyRequest
from service.inputs import coefficients_of

if (
    TYPE_CHECKING
):  # the atlas's request models load only with an atlas request (`orbeq call` of one solve skips them)
    from schemas.atlas import AtlasRequest
    from schemas.chain import ChainRequest

__all__ = [
    "BASELINE_BITS",
    "SPEED",
    "Estimate",
    "Speed",
    "atlas_point_seconds",
    "bit_factor",
    "coefficient_bits",
    "current_speed",
    "ratio_bits",
    "request_estimate",
    "serving",
    "two_body_estimate",
]


Ratio = tuple[float, float]
"""(when recorded, measured / estimated) of one solve of a cost class."""


class Speed:
    """This machine's seconds per model second: the machine's factor per model (its calibration), and per cost class
    (the case of a solve's parameters) the same re-estimated by that class's own recent solves, within bounds."""

    WINDOW = 15
    """Ratios the medians are taken over: per model for the machine, per cost class for a class."""

    BOUNDS = (0.02, 50.0)
    """A ratio is clipped to these (a solve answered from a cache, a machine stalled by a debugger)."""

    PRIOR = 3
    """Votes for the machine's factor in a class's median: fewer of the class's own solves than these leave it where
    it is, so one or two slow requests move nothing."""

    CLASS_RANGE = (0.25, 20.0)
    """A class's factor stays within these multiples of the machine's."""

    MAX_AGE = 900.0
    """Seconds a class's ratio counts: a class that looked slow (or fast) is forgotten after that."""

    MAX_CLASSES = 64
    """Classes remembered; the one measured longest ago is forgotten first."""

    BUILD_MACHINE = 0.5
    """The calibration's factor (`CALIBRATION`, a two-body solve) on the build machine under the load the other
    models' costs were measured at (load average 2-3, mechanics.chain.cost): 0.56-0.63 with two busy processes
    beside it, 0.15-0.22 idle (session 27, `calibrate` run 5 and 6 times). The two-body model's seconds carry a
    margin of about 5x over that machine's idle time (mechanics.two_body.cost); the other models' costs are that
    machine's seconds (the chain's, the rigid body's atlas point). So a model with no calibration of its own takes
    the calibration's factor over this: idle here 0.4, and a chain's estimate then meets its time over HTTP (four free
    bodies 16 s against 11-17 s, three 1.6 s against 1.2-1.7 s, two off the axes 2 s against 1-2.5 s). Before, it
    took the calibration's factor itself, 2-3 times short: four free bodies were estimated at 7.9 s, so a request
    ran synchronously for 10 s before it was handed off as a job instead of being told at once to use one."""

    def __init__(self, window: int = WINDOW, clock: Callable[[], float] = time.monotonic):
        self.window, self._clock = window, clock
        self._machine: dict[str, deque[float]] = {}
        self._classes: dict[tuple[str, str], deque[Ratio]] = {}
        self._lock = threading.Lock()

    def record(self, model: str, estimated: float, measured: float, case: str | None = None) -> None:
        """One solve of `model`: estimated in the model's seconds, measured in wall seconds. Without `case` it measures
        the machine (the calibration's fixed solve, never a client's); with one, that cost class only."""
        ratio = clipped_ratio(estimated, measured)
        if ratio is None:
            return
        with self._lock:
            if case is None:
                self._machine.setdefault(model, deque(maxlen=self.window)).append(ratio)
                return
            key = (model, case)
            kept = self._classes.pop(key, None) or deque(maxlen=self.window)
            kept.append((self._clock(), ratio))
            self._classes[key] = kept  # the most recently measured class last
            while len(self._classes) > self.MAX_CLASSES:
                del self._classes[next(iter(self._classes))]

    def factor(self, model: str, case: str | None = None) -> float:
        """Wall seconds per model second of `model` (the machine's factor), or of its cost class `case`."""
        with self._lock:
            machine = self._machine_factor(model)
            recent = [] if case is None else self._recent(model, case)
        return machine if case is None else class_factor(machine, recent, self.PRIOR, self.CLASS_RANGE)

    def _machine_factor(self, model: str) -> float:
        """The median of the model's calibrations, else of every model's over `BUILD_MACHINE`, else 1 (under the
        lock)."""
        own = list(self._machine.get(model, ()))
        if own:
            return statistics.median(own)
        every = [r for ratios in self._machine.values() for r in ratios]
        return statistics.median(every) / self.BUILD_MACHINE if every else 1.0

    def _recent(self, model: str, case: str) -> list[float]:
        """The class's ratios younger than `MAX_AGE` (under the lock)."""
        oldest = self._clock() - self.MAX_AGE
        return [r for when, r in self._classes.get((model, case), ()) if when >= oldest]

    def snapshot(self) -> dict[str, dict[str, Any]]:
        """Per model: the machine's factor, how many calibrations it is the median of, and each class's factor."""
        with self._lock:
            counts = {m: len(r) for m, r in self._machine.items()}
            cases = list(self._classes)
        models = sorted({*counts, *(m for m, _ in cases)})
        return {
            m: {
                "factor": self.factor(m),
                "solves": counts.get(m, 0),
                "classes": {c: self.factor(m, c) for model, c in cases if model == m},
            }
            for m in models
        }

    def clear(self) -> None:
        with self._lock:
            self._machine.clear()
            self._classes.clear()


def clipped_ratio(estimated: float, measured: float) -> float | None:
    """measured / estimated within `Speed.BOUNDS`; None when there is nothing to learn (no estimate)."""
    if not (estimated > 0 and measured >= 0):
        return None
    low, high = Speed.BOUNDS
    return min(high, max(low, measured / estimated))


def class_factor(machine: float, recent: list[float], prior: int, bounds: tuple[float, float]) -> float:
    """A class's factor: the median of its recent ratios with `prior` votes for the machine's, within `bounds` of it."""
    if not recent:
        return machine
    median = statistics.median([machine] * prior + recent)
    low, high = bounds
    return min(machine * high, max(machine * low, median))


class _Neutral(Speed):
    """A speed nothing moves: factor 1 for every model and class."""

    def record(self, model: str, estimated: float, measured: float, case: str | None = None) -> None:
        return None


SPEED: Speed = _Neutral()
"""The neutral speed (factor 1, the model's seconds): what estimates use outside a request of an application (`orbeq
call`, a test). Nothing records into it; each application has its own (`create_app`)."""

_serving: contextvars.ContextVar[Speed | None] = contextvars.ContextVar("orbeq_speed", default=None)


def current_speed() -> Speed:
    """The speed of the application serving this request (`serving`), else the neutral `SPEED`."""
    return _serving.get() or SPEED


@contextmanager
def serving(speed: Speed | None) -> Iterator[None]:
    """Make `speed` the one every estimate made in this context uses (the gate does this for each request)."""
    token = _serving.set(speed)
    try:
        yield
    finally:
        _serving.reset(token)


CALIBRATION = (
    "/v1/two-body/equilibria",
    {"dimensionless": {"m1": "17/10", "m2": "1/2", "n1": "1/3", "n2": "5/7"}},
)
"""The fixed small solve timed at start (SPEC's generic point: about a second of one core)."""


def calibrate(app: Any, speed: Speed, seconds: float = 120.0) -> float | None:
    """Time `CALIBRATION` in a child process of `app` and record it in `speed`; the factor, None if it failed."""
    import json

    from service.child_request import answer_in_child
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
    speed.record(estimate.model, estimate.model_seconds, time.monotonic() - start)  # the machine's, no class
    return speed.factor(estimate.model)


@dataclass(frozen=True)
class Estimate:
    """The cost of a request: `seconds` on this machine, `model_seconds` in its cost model, of `model`; `case` is its
    cost class (None: the machine's factor applies, e.g. an atlas)."""

    seconds: float
    what: str
    model: str = ""
    model_seconds: float = 0.0
    case: str | None = None


def calibrated(
    model: str, model_seconds: float, speed: Speed | None = None, case: str | None = None
) -> float:
    """The model's seconds as this machine's (for the cost class `case`, when given)."""
    return model_seconds * (speed or current_speed()).factor(model, case)


def two_body_class(c: TwoBodyCoefficients) -> str:
    """The cost class of a two-body solve: the case of its parameters, whatever the size of their numbers."""
    return two_body_cost(c).case


def two_body_estimate(c: TwoBodyCoefficients, speed: Speed | None = None) -> SolveCost:
    """The seconds a two-body solve at `c` takes on this machine: `mechanics.two_body.cost.solve_cost`, calibrated
    for its class."""
    cost = solve_cost(c)
    return SolveCost(calibrated("two-body", cost.seconds, speed, two_body_class(c)), cost.case)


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
CHAIN_PATHS = ("/v1/chain/equilibria", "/v1/chain/figure")


def chain_estimate(request: Any, speed: Speed | None = None) -> Estimate:
    """A chain request's seconds (`chain_request_estimate`) from its JSON (a figure request adds drawing options)."""
    from schemas.chain import ChainRequest

    fields = ChainRequest.model_fields
    return chain_request_estimate(
        ChainRequest.model_validate({k: v for k, v in request.items() if k in fields}), speed
    )


def chain_request_estimate(req: ChainRequest, speed: Speed | None = None) -> Estimate:
    """A chain request's seconds on this machine: the cost of the engine its structure calls for
    (`mechanics.chain.cost`), times the bit factor of its numbers (the two-body engine's own cost has it already),
    calibrated; inf where no engine reaches it. The gate and the pipeline both judge the budget by it."""
    from mechanics.chain.cost import chain_cost
    from mechanics.chain.engines import engine_for
    from service.inputs import chain_model

    model = chain_model(req)
    cost = chain_cost(model)
    scale = 1.0 if engine_for(model) == "strata" else parameters_factor(list(req.leaves().values()))
    seconds = cost.seconds * scale
    return Estimate(calibrated("chain", seconds, speed), cost.case, "chain", seconds)


def request_estimate(path: str, request: Any, speed: Speed | None = None) -> Estimate | None:
    """The estimated seconds of a request on `path` (already validated), None for paths without an estimate."""
    speed = speed or current_speed()
    if path in TWO_BODY_PATHS:
        fields = TwoBodyRequest.model_fields
        physics = {k: v for k, v in request.items() if k in fields}  # a figure request adds drawing options
        c = coefficients_of(TwoBodyRequest.model_validate(physics))
        cost, case = solve_cost(c), two_body_class(c)
        return Estimate(
            calibrated("two-body", cost.seconds, speed, case),
            f"a two-body solve at {cost.case}",
            "two-body",
            cost.seconds,
            case,
        )
    if path in CHAIN_PATHS:
        return chain_estimate(request, speed)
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

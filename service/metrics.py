"""Prometheus metrics: requests (count, latency by route template), answers from the store, jobs (by state), the Dask runner.

Each application has its own registry, so several apps in one process (tests) never clash.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from prometheus_client import CONTENT_TYPE_LATEST, CollectorRegistry, Counter, Histogram, generate_latest
from prometheus_client.core import CounterMetricFamily, GaugeMetricFamily
from starlette.types import ASGIApp, Message, Receive, Scope, Send

LATENCY_BUCKETS = (0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60)


class Metrics:
    """The registry of one application and the instruments in it."""

    def __init__(self) -> None:
        self.registry = CollectorRegistry(auto_describe=True)
        self.requests = Counter(
            "orbeq_http_requests",
            "HTTP requests answered, by method, route template and status code.",
            ("method", "route", "status"),
            registry=self.registry,
        )
        self.latency = Histogram(
            "orbeq_http_request_duration_seconds",
            "Time to answer an HTTP request, by method and route template.",
            ("method", "route"),
            buckets=LATENCY_BUCKETS,
            registry=self.registry,
        )
        self.stored = Counter(
            "orbeq_stored_answers_served",
            "Synchronous requests answered from the store (asked before), by route template.",
            ("route",),
            registry=self.registry,
        )
        self.in_flight = 0

    def watch_jobs(
        self,
        counts: Callable[[], dict[str, int]],
        running: Callable[[], int],
        answers: Callable[[], int] | None = None,
    ) -> None:
        """Report the job queue (and the number of stored answers) at every scrape, read from the store."""
        self.registry.register(_JobCollector(counts, running, answers))

    def watch_processes(self, speed=None) -> None:
        """Report the child processes started (`service.isolation.STARTED`) and the measured speed (a
        `service.cost.Speed`)."""
        self.registry.register(_ProcessCollector(speed))

    def render(self) -> tuple[bytes, str]:
        return generate_latest(self.registry), CONTENT_TYPE_LATEST


class _JobCollector:
    def __init__(self, counts: Callable[[], dict[str, int]], running: Callable[[], int], answers=None):
        self._counts, self._running, self._answers = counts, running, answers

    def describe(self):
        return []

    def collect(self):
        jobs = GaugeMetricFamily("orbeq_jobs", "Jobs in the store, by state.", labels=["state"])
        try:
            for state, n in self._counts().items():
                jobs.add_metric([state], n)
        except Exception:
            pass
        yield jobs
        yield GaugeMetricFamily(
            "orbeq_jobs_dispatched",
            "Jobs this server has handed to Dask and not yet seen end.",
            value=self._running(),
        )
        if self._answers is not None:
            try:
                yield GaugeMetricFamily(
                    "orbeq_stored_answers", "Answers kept in the store.", value=self._answers()
                )
            except Exception:
                pass


class _ProcessCollector:
    """Children started by purpose (a solve of a request or of a job is one child), and the speed factors."""

    PURPOSES = ("request", "job", "read", "calibration", "other")

    def __init__(self, speed=None):
        self.speed = speed

    def describe(self):
        return []

    def collect(self):
        from service.isolation import STARTED

        children = CounterMetricFamily(
            "orbeq_children",
            "Child processes started, by purpose (request, job: one per solve).",
            labels=["purpose"],
        )
        for purpose in self.PURPOSES:
            children.add_metric([purpose], STARTED.get(purpose, 0))
        yield children
        speed = GaugeMetricFamily(
            "orbeq_speed_factor",
            "This machine's seconds per second of the cost model, by model (median of its calibrations).",
            labels=["model"],
        )
        classes = GaugeMetricFamily(
            "orbeq_class_speed_factor",
            "The same re-estimated for a cost class by its own recent solves (bounded; clients move no other).",
            labels=["model", "case"],
        )
        for model, seen in (self.speed.snapshot() if self.speed is not None else {}).items():
            speed.add_metric([model], seen["factor"])
            for case, factor in seen.get("classes", {}).items():
                classes.add_metric([model, case], factor)
        yield speed
        yield classes


def route_template(scope: Scope) -> str:
    """The matched route's path template (bounded label values), or "unmatched"."""
    route = scope.get("route")
    path = getattr(route, "path", None)
    return path if isinstance(path, str) else "unmatched"


METHODS = frozenset({"GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS"})
"""Method labels; any other method is counted as "other" (a made-up method must not add a series)."""


def method_label(method: str) -> str:
    return method if method in METHODS else "other"


class MetricsMiddleware:
    """Pure ASGI middleware: counts and times every HTTP request."""

    def __init__(self, app: ASGIApp, metrics: Metrics):
        self.app, self.metrics = app, metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        start = time.perf_counter()
        status = {"code": 500}

        async def send_and_watch(message: Message) -> None:
            if message["type"] == "http.response.start":
                status["code"] = message["status"]
            await send(message)

        try:
            await self.app(scope, receive, send_and_watch)
        finally:
            route = route_template(scope)
            method = method_label(scope.get("method", "GET"))
            self.metrics.requests.labels(method, route, str(status["code"])).inc()
            self.metrics.latency.labels(method, route).observe(time.perf_counter() - start)

"""The synchronous budget: what a request may cost before it must go through a job (no web framework here)."""

from __future__ import annotations

import math
from dataclasses import dataclass


class UseAJob(Exception):
    """This request is too long for a synchronous answer: submit it to /v1/jobs."""

    status_code = 413

    def __init__(
        self, reason: str, estimated_seconds: float | None = None, budget_seconds: float | None = None
    ):
        super().__init__(reason)
        self.reason = reason
        self.estimated_seconds = estimated_seconds
        self.budget_seconds = budget_seconds


@dataclass(frozen=True)
class Budget:
    """Seconds a request may take before it must go through a job; unlimited inside a job."""

    seconds: float

    @property
    def unlimited(self) -> bool:
        return math.isinf(self.seconds)

    def allows(self, estimated_seconds: float) -> bool:
        return estimated_seconds <= self.seconds

    def require(self, estimated_seconds: float, what: str = "this request") -> None:
        """Raise `UseAJob` when `estimated_seconds` exceeds the budget."""
        if not self.allows(estimated_seconds):
            raise self.refusal(estimated_seconds, what)

    def refusal(self, estimated_seconds: float, what: str = "this request") -> UseAJob:
        """The `UseAJob` of `what`, estimated at `estimated_seconds`: why it does not fit the budget."""
        return UseAJob(
            f"{what} would take about {estimated_seconds:.3g} s, more than the synchronous budget of "
            f"{self.seconds:.3g} s",
            estimated_seconds,
            self.seconds,
        )

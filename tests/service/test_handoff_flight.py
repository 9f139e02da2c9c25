"""A flight whose request stopped waiting (handed off, then stopped) leaves no 'Future exception was never retrieved'
in the log (session 27: a request handed off to a queued job logged that traceback when its flight was stopped)."""

from __future__ import annotations

import asyncio
import gc
import logging
import threading
import time

from service.jobs.handoff import Flight, Watch


def fails_later() -> None:
    """The child's work: it fails after the request stopped waiting."""
    time.sleep(0.3)
    raise RuntimeError("stopped after the hand-off")


def test_a_flight_ending_in_an_exception_after_its_wait_logs_nothing(caplog):
    async def request() -> Flight:
        flight = Flight(fails_later, (), seconds=30, memory_bytes=None, watch=Watch(threading.Event(), 30))
        assert not await flight.wait(0.05)  # the budget passes: the request goes on without it
        while not flight.future.done():
            await asyncio.sleep(0.05)
        await asyncio.sleep(0.1)  # the loop copies the outcome into its wrapper
        return flight

    with caplog.at_level(logging.ERROR, logger="asyncio"):
        flight = asyncio.run(request())
        assert flight.future.exception() is not None  # the outcome is kept where its readers look
        del flight  # the loop's wrapper of the outcome goes with it
        gc.collect()
    assert not [r for r in caplog.records if "never retrieved" in r.getMessage()]

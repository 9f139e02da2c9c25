"""The gate's computing slots (`service.slots`): a freed slot goes to the waiter of the earliest arrival plus estimate;
a wait that runs out, a waiter cancelled, a waiter on another event loop, none loses or doubles a slot."""

from __future__ import annotations

import asyncio
import doctest
import threading

from hypothesis import given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

import service.slots
from service.slots import UNKNOWN_SECONDS, Slots


def test_the_module_example():
    result = doctest.testmod(service.slots, verbose=False)
    assert result.attempted and not result.failed


class Clock:
    """A clock the test moves: arrivals at exactly the times it says, whatever the machine's load."""

    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


async def _served_order(estimates: list[float | None], gap: float) -> list[int]:
    """Waiters arriving `gap` s apart with `estimates` behind one busy slot; the order the slot serves them in."""
    clock = Clock()
    slots, served = Slots(1, clock), []
    assert await slots.acquire(None, wait=1)

    async def waiter(k: int, estimate: float | None) -> None:
        assert await slots.acquire(estimate, wait=60)
        served.append(k)
        slots.release()

    tasks = []
    for k, estimate in enumerate(estimates):
        clock.now = k * gap
        tasks.append(asyncio.create_task(waiter(k, estimate)))
        await asyncio.sleep(0)  # the waiter arrives now
    assert slots.waiting == len(estimates)
    slots.release()
    await asyncio.gather(*tasks)
    assert slots.waiting == 0
    return served


@hsettings(max_examples=30, deadline=None)
@given(st.lists(st.one_of(st.none(), st.floats(0, 30)), min_size=1, max_size=8))
def test_waiters_are_served_by_arrival_plus_estimate(estimates):
    gap = 0.25
    served = asyncio.run(_served_order(estimates, gap))
    keys = [(k * gap + (UNKNOWN_SECONDS if e is None else e), k) for k, e in enumerate(estimates)]
    assert served == [k for _, k in sorted(keys)]  # every waiter once, by arrival + estimate, ties by arrival


def test_a_long_request_is_passed_over_only_by_those_arriving_within_its_estimate():
    # "slow" (5 s) arrived 0.3 s before "cheap" (0.1 s): cheap first; "old" (1 s) arrived long before both
    async def run() -> list[str]:
        clock = Clock()
        slots, served = Slots(1, clock), []
        assert await slots.acquire(None, wait=1)

        async def waiter(name: str, estimate: float) -> None:
            assert await slots.acquire(estimate, wait=60)
            served.append(name)
            slots.release()

        old = asyncio.create_task(waiter("old", 1.0))
        await asyncio.sleep(0)
        clock.now = 1.2
        slow = asyncio.create_task(waiter("slow", 5.0))
        await asyncio.sleep(0)
        clock.now = 1.5
        cheap = asyncio.create_task(waiter("cheap", 0.1))
        await asyncio.sleep(0)
        slots.release()
        await asyncio.gather(old, slow, cheap)
        return served

    assert asyncio.run(run()) == ["old", "cheap", "slow"]


def test_a_wait_that_runs_out_or_is_cancelled_gives_nothing_away():
    async def run() -> None:
        slots = Slots(1)
        assert await slots.acquire(0.0, wait=1)
        assert not await slots.acquire(0.0, wait=0.05)  # the slot stays busy: refused after the wait
        cancelled = asyncio.create_task(slots.acquire(0.0, wait=60))
        await asyncio.sleep(0.01)
        cancelled.cancel()
        await asyncio.gather(cancelled, return_exceptions=True)
        assert slots.waiting == 0
        slots.release()  # nobody waits: the slot is free again, once
        assert await slots.acquire(0.0, wait=0.05)
        assert not await slots.acquire(0.0, wait=0.05)

    asyncio.run(run())


def test_a_slot_given_as_its_waiter_is_cancelled_passes_on():
    async def run() -> None:
        slots = Slots(1)
        assert await slots.acquire(0.0, wait=1)
        first = asyncio.create_task(slots.acquire(0.0, wait=60))
        second = asyncio.create_task(slots.acquire(1.0, wait=60))
        await asyncio.sleep(0.01)
        slots.release()  # scheduled for `first` on this loop...
        first.cancel()  # ...which stops waiting before it runs
        await asyncio.gather(first, return_exceptions=True)
        assert await asyncio.wait_for(second, 5)

    asyncio.run(run())


def test_waiters_on_other_event_loops_are_woken_on_their_own():
    slots, got = Slots(1), []
    assert asyncio.run(slots.acquire(None, wait=1))

    def waiter() -> None:  # waits long: a test run beside busy threads may stall this process for seconds
        got.append(asyncio.run(slots.acquire(None, wait=300)))

    threads = [threading.Thread(target=waiter) for _ in range(3)]
    for t in threads:
        t.start()
    for served in range(3):
        assert asyncio.run(_until(lambda: slots.waiting + len(got) == 3, 120))
        assert len(got) == served  # nobody is woken without a release
        slots.release()
        assert asyncio.run(_until(lambda n=served: len(got) > n, 120))
    for t in threads:
        t.join(120)
    assert got == [True, True, True]


async def _until(condition, seconds: float) -> bool:
    for _ in range(int(seconds / 0.01)):
        if condition():
            return True
        await asyncio.sleep(0.01)
    return condition()

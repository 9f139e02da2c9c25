"""Identical concurrent synchronous requests share one computation (issue 29, item 4 of "What to build").

Before: ten identical concurrent synchronous requests started ten children.
"""

from __future__ import annotations

import asyncio
import time
from concurrent.futures import ThreadPoolExecutor

import nap_app
from fastapi.testclient import TestClient

from service.isolation import STARTED
from service.settings import Settings
from service.shared import Audience, InFlight, request_fingerprint


def settings_for(db, **changes) -> Settings:
    return Settings(
        db_path=db,
        app_ref=nap_app.APP_REF,
        sync_budget_seconds=60.0,
        calibrate=False,
        store_results=False,
        run_jobs=False,
        sync_workers=2,
    ).with_(**changes)


def test_ten_identical_concurrent_requests_start_one_child(tmp_path):
    with TestClient(nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3"))) as c:
        before = STARTED["request"]
        with ThreadPoolExecutor(10) as pool:
            answers = list(
                pool.map(lambda _: c.post("/v1/test/nap", json={"seconds": 1.5, "steps": 3}), range(10))
            )
        children = STARTED["request"] - before
    assert [a.status_code for a in answers] == [200] * 10
    assert all(a.json() == {"slept": 1.5, "steps": 3} for a in answers)
    assert children == 1


def test_different_requests_are_computed_apart(tmp_path):
    with TestClient(nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3"))) as c:
        before = STARTED["request"]
        with ThreadPoolExecutor(2) as pool:
            bodies = [{"seconds": 0.5, "steps": 1}, {"seconds": 0.5, "steps": 2}]
            answers = list(pool.map(lambda body: c.post("/v1/test/nap", json=body), bodies))
        children = STARTED["request"] - before
    assert [a.json()["steps"] for a in answers] == [1, 2] and children == 2


def test_the_fingerprint_tells_path_content_type_and_body_apart():
    one = request_fingerprint("/v1/a", "application/json", b"{}")
    assert one == request_fingerprint("/v1/a", "application/json", b"{}")
    assert one != request_fingerprint("/v1/b", "application/json", b"{}")
    assert one != request_fingerprint("/v1/a", "application/ld+json", b"{}")
    assert request_fingerprint("/v1/a", "x", b"y") != request_fingerprint("/v1/a", "xy", b"")
    assert one != request_fingerprint("/v1/a", "application/json", b"{}", "0.1.0+another-engine")


def receiver(disconnect: asyncio.Event):
    """An ASGI `receive` that says http.disconnect once `disconnect` is set."""

    async def receive() -> dict:
        await disconnect.wait()
        return {"type": "http.disconnect"}

    return receive


def test_a_shared_computation_is_stopped_only_when_every_client_has_gone():
    async def scenario() -> tuple[list[bool], list[int]]:
        in_flight: InFlight[int] = InFlight()
        release, first_left, second_left = asyncio.Event(), asyncio.Event(), asyncio.Event()
        seen: list[bool] = []
        calls: list[int] = []

        async def compute(audience: Audience) -> int:
            calls.append(1)
            await asyncio.sleep(0.05)  # the second client joins
            first_left.set()
            await asyncio.sleep(0.05)
            seen.append(audience.gone.is_set())  # one client left, one waits
            second_left.set()
            await asyncio.sleep(0.05)
            seen.append(audience.gone.is_set())  # both left
            await release.wait()
            return 7

        leader = asyncio.ensure_future(in_flight.answer("k", receiver(first_left), compute))
        await asyncio.sleep(0)
        joiner = asyncio.ensure_future(in_flight.answer("k", receiver(second_left), compute))
        await asyncio.sleep(0.2)
        assert in_flight.joined("k") == 1
        release.set()
        return seen, [await leader, await joiner, len(calls)]

    seen, outcome = asyncio.run(scenario())
    assert seen == [False, True] and outcome == [7, 7, 1]


def test_a_failed_computation_fails_every_client_and_the_next_request_computes_anew():
    async def scenario() -> list[str]:
        in_flight: InFlight[int] = InFlight()
        never = asyncio.Event()

        async def failing(audience: Audience) -> int:
            await asyncio.sleep(0.05)
            raise RuntimeError("broken")

        outcomes = await asyncio.gather(
            *(in_flight.answer("k", receiver(never), failing) for _ in range(3)), return_exceptions=True
        )

        async def fine(audience: Audience) -> int:
            return 1

        return [str(o) for o in outcomes] + [str(await in_flight.answer("k", receiver(never), fine))]

    assert asyncio.run(scenario()) == ["broken", "broken", "broken", "1"]


def test_an_answer_kept_lingers_for_identical_requests_and_then_is_computed_anew():
    """The window the linger closes: the stored-answer middleware writes a 200 only after the gate gives it, so an
    identical request just after would find neither the store's copy nor the computation (a second child)."""

    async def scenario() -> list[int]:
        in_flight: InFlight[int] = InFlight(linger=0.2, keep=lambda answer: answer % 2 == 0)
        never = asyncio.Event()
        calls: list[int] = []

        def answering(value: int):
            async def compute(audience: Audience) -> int:
                calls.append(value)
                return value

            return compute

        first = await in_flight.answer("even", receiver(never), answering(2))
        again = await in_flight.answer("even", receiver(never), answering(4))  # within the linger: shared
        assert in_flight.joined("even") == 1
        await asyncio.sleep(0.3)
        later = await in_flight.answer("even", receiver(never), answering(6))  # after it: computed anew
        odd = await in_flight.answer("odd", receiver(never), answering(1))
        odd_again = await in_flight.answer("odd", receiver(never), answering(3))  # not kept: computed anew
        return [first, again, later, odd, odd_again, *calls]

    assert asyncio.run(scenario()) == [2, 2, 6, 1, 3, 2, 6, 1, 3]


def test_an_identical_request_while_the_answer_is_being_stored_starts_no_second_child(tmp_path):
    """The stored-answer middleware writes a 200 after the gate has given it: an identical request in between finds
    neither the store's copy nor the computation in flight, and used to start a second child."""
    import threading

    with TestClient(nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3", store_results=True))) as c:
        store = c.app.state.store  # type: ignore[attr-defined]
        writing, save = threading.Event(), store.save_answer

        def slow_save(*args, **kwargs):
            writing.set()
            time.sleep(0.5)
            return save(*args, **kwargs)

        store.save_answer = slow_save
        before = STARTED["request"]
        body = {"seconds": 0.2, "steps": 1}
        with ThreadPoolExecutor(1) as pool:
            first = pool.submit(c.post, "/v1/test/nap", json=body)
            assert writing.wait(30)
            second = c.post("/v1/test/nap", json=body)
            answers = [first.result(), second]
        children = STARTED["request"] - before
    assert [a.status_code for a in answers] == [200, 200] and answers[0].json() == answers[1].json()
    assert children == 1

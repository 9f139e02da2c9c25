"""Identical concurrent synchronous requests share one computation (issue 29, item 4 of "What to build").

Before: ten identical concurrent synchronous requests started ten children.
"""

from __future__ import annotations

import asyncio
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

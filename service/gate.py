"""The door of the service: bodies bounded before they are read, long numbers kept exact, model work in a child.

Two pure ASGI middlewares: `BodyLimit` in front of the application (1, 2), `Isolated` just before the routes (3).

1. A body longer than `ORBEQ_MAX_BODY` bytes (default 1 MiB) is answered 413, from its Content-Length before a
   byte is read, or as soon as the bytes read pass the limit; one that takes longer than `ORBEQ_BODY_SECONDS` to
   arrive is answered 408 (a slow request head is `service.http_server`'s). A body under /v1/ that is not declared
   JSON is answered 415 (`service.media`: one rule for every POST, before the store or a route sees it).
2. A JSON body under /v1/ whose numbers have more significant digits than a float keeps (over 15) is rewritten
   with those numbers as strings of their exact decimal text, so that no JSON number is rounded through a float
   (`schemas.exact` reads strings exactly). Parsing happens in a worker thread, never on the event loop.
3. A POST to a model path is computed in a forked child process (`service.isolation`), unless it is refused at
   once without computing: its model refuses the body (the route's validation answers 422, the endpoint never
   runs) or a two-body estimate is over the budget (the gate answers the route's 413 itself). At most
   `ORBEQ_SYNC_WORKERS` at once (the next wait up to `ORBEQ_SYNC_WAIT` s, then 429 with Retry-After; a freed slot
   goes to the waiter of the earliest arrival plus estimate, `service.slots`: cheap requests first), killed
   after `ORBEQ_SYNC_LIMIT` s (413: submit it as a job), when it maps more than `ORBEQ_MEMORY_MB` beyond the
   server (413), or when the client disconnects. A solve still running after `ORBEQ_SYNC_SECONDS` goes on as a job
   within the jobs' limits (`service.jobs.handoff`). Identical concurrent requests share one child and its answer
   (`service.shared`). The event loop only moves bytes. Every answer of a request that started a child names that
   child (`CHILD_HEADER`), so a client can count the children its requests started.

Nothing computes in the server process: on its side of a request `service.progress.no_computing` holds, so a route
that would start a solve there is refused (500, a bug) rather than run without a child. The application's measured
speed (`app.state.speed`) is the one every estimate of the request uses (`service.cost.serving`): the gate's screen
and the route's own check, in the server and in the child, read the same factors.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import json
import logging
import secrets
from collections.abc import Awaitable, Callable
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass
from decimal import Decimal
from typing import TYPE_CHECKING, Any

from fastapi import FastAPI
from starlette.concurrency import run_in_threadpool
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.budget import Budget
from service.child_request import answer_in_child
from service.cost import serving
from service.isolation import OverMemory, OverTime, Stopped, StoppedOnRequest, in_child, run_isolated
from service.jobs import JOBS_PATH, PostRoutes, answer_version, is_model_path
from service.jobs.handoff import Flight, Watch, hand_off
from service.jobs.limits import OverLimit
from service.media import unsupported_media
from service.progress import no_computing
from service.settings import Settings
from service.shared import Audience, InFlight, request_fingerprint
from service.slots import Slots

if TYPE_CHECKING:
    from service.cost import Estimate, Speed

log = logging.getLogger("orbeq.gate")

FLOAT_DIGITS = 15
"""Significant digits a JSON number may have and still be read as a float without loss (IEEE double)."""

BODY_METHODS = {"POST", "PUT", "PATCH"}


class BodyTooLarge(Exception):
    pass


async def read_body(receive: Receive, limit: int) -> bytes:
    """The whole request body; `BodyTooLarge` as soon as it passes `limit` bytes."""
    chunks, size = [], 0
    while True:
        message = await receive()
        if message["type"] != "http.request":
            break
        chunk = message.get("body", b"")
        size += len(chunk)
        if size > limit:
            raise BodyTooLarge()
        chunks.append(chunk)
        if not message.get("more_body", False):
            break
    return b"".join(chunks)


def _rounded(text: str) -> bool:
    """True when the float of a JSON number's text is not the number itself read back (rounded, overflowed to
    infinity or underflowed to zero). A number of at most 15 significant digits in the float range reads back."""
    number = Decimal(text)
    if not number.is_finite() or len(number.as_tuple().digits) > FLOAT_DIGITS:
        return True
    value = float(text)
    return value != value or value in (float("inf"), float("-inf")) or Decimal(repr(value)) != number


def exact_numbers(body: bytes) -> bytes:
    """`body` with every JSON number that a float would round (or overflow) turned into a string of its text.

    Bodies that are not JSON, or hold no such number, come back unchanged (the route judges them).
    """
    found = []

    def keep(text: str) -> Any:
        if _rounded(text):
            found.append(text)
            return _Exact(text)
        return float(text)

    try:
        value = json.loads(body, parse_float=keep)
    except (ValueError, RecursionError, UnicodeDecodeError):
        return body
    if not found:
        return body
    try:
        return json.dumps(value, default=str, separators=(",", ":")).encode("utf-8")
    except (ValueError, RecursionError):
        return body


LARGE_BODY = 64 * 1024
"""Bodies over this many bytes are read in a forked child: building a megabyte of nested JSON values in the server
holds its GIL (allocation, the collector) long enough to stall the event loop even from a worker thread."""


def _rewritten(body: bytes) -> bytes | None:
    """In the child: `exact_numbers(body)`, None when unchanged (nothing to send back)."""
    out = exact_numbers(body)
    return None if out is body else out


def exact_numbers_apart(body: bytes, memory_bytes: int | None = None) -> bytes:
    """`exact_numbers(body)`, computed in a child process for a large body (unchanged if that child fails)."""
    if len(body) <= LARGE_BODY:
        return exact_numbers(body)
    try:
        out = run_isolated(_rewritten, (body,), seconds=30.0, memory_bytes=memory_bytes, purpose="read")
    except Stopped as exc:
        log.warning("could not read a body of %d bytes for long numbers: %s", len(body), exc)
        return body
    return body if out is None else out


class _Exact(str):
    """A number's text carried through `json.dumps` as a string."""


def json_response(
    status: int, content: Any, headers: dict[str, str] | None = None
) -> tuple[int, list, bytes]:
    body = json.dumps(content, separators=(",", ":")).encode("utf-8")
    out = [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
    out += [(k.encode("latin-1"), v.encode("latin-1")) for k, v in (headers or {}).items()]
    return status, out, body


async def send_answer(send: Send, status: int, headers: list, body: bytes) -> None:
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": body, "more_body": False})


def _replaying(body: bytes, receive: Receive) -> Receive:
    sent = False

    async def replay() -> Message:
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        return await receive()

    return replay


def refused(route, body: bytes) -> bool:
    """True when the route's body model refuses `body` (not JSON, or invalid): it answers 422 without computing.

    Validation is what FastAPI does before the route runs, so a refused body never reaches a solve in the server."""
    from pydantic import ValidationError

    from service.jobs import body_model

    model = body_model(route)
    if model is None:
        return False
    try:
        model.model_validate(json.loads(body))  # as FastAPI reads it: json.loads, then the model
    except (ValidationError, ValueError, TypeError, RecursionError):
        return True
    return False


PRECHECKED = ("/v1/two-body/equilibria", "/v1/two-body/figure", "/v1/chain/equilibria")
"""Paths whose routes check the budget with exactly `service.cost.request_estimate`, before any solve: the gate
answers their 413 itself (a chain out of any engine's reach, estimate inf, gets its route's own reason)."""


@dataclass(frozen=True)
class Screened:
    """What the gate knows of a request before any work: `refused` by its route's model (422 without computing),
    its `estimate` (this machine's seconds; None on paths without one) and `over_budget` (a 413 the gate answers)."""

    refused: bool = False
    estimate: Estimate | None = None
    over_budget: bool = False


def screened(route, path: str, body: bytes, budget_seconds: float, speed: Speed | None = None) -> Screened:
    """The screen of a request: its model refuses the body, or (on the paths that estimate it the same way as their
    route) its estimate is over the budget. Neither needs a slot nor a child. A large body is not read here (in the
    server) at all: the child reads it and answers, 422 as the case may be."""
    if len(body) > LARGE_BODY:
        return Screened()
    if refused(route, body):
        return Screened(refused=True)
    from service.cost import request_estimate

    try:
        estimate = request_estimate(path, json.loads(body), speed)
    except Exception:  # noqa: BLE001 - no estimate: the child computes and the route decides
        return Screened()
    over = estimate is not None and path in PRECHECKED and budget_seconds < estimate.seconds < float("inf")
    return Screened(estimate=estimate, over_budget=over)


def answered_at_once(route, path: str, body: bytes, budget_seconds: float) -> bool:
    """True when the request is refused without computing (`screened`)."""
    screen = screened(route, path, body, budget_seconds)
    return screen.refused or screen.over_budget


def over_budget_answer(path: str, estimate: Estimate, budget_seconds: float) -> tuple[int, list, bytes]:
    """The route's 413 for a request whose estimate is over the budget, answered by the gate (no route runs)."""
    from service.errors import use_a_job_body

    exc = Budget(budget_seconds).refusal(estimate.seconds, estimate.what)
    return json_response(exc.status_code, use_a_job_body(path, exc))


def refusal(exc: OverLimit) -> tuple[int, list, bytes]:
    """The answer of a job the limits refuse (413, 429 with Retry-After)."""
    return json_response(
        exc.status_code, {"detail": exc.detail}, {k.lower(): v for k, v in exc.headers.items()}
    )


MEASURED = ("/v1/two-body/equilibria",)
"""Paths whose answers time the cost model: one solve each (a figure or an atlas may come from stored answers)."""


def recorder(
    speed: Speed | None, path: str, estimate: Estimate | None, flight: Flight
) -> Callable[[concurrent.futures.Future], None]:
    """A done-callback of `flight`: a 200 answer's wall time against its estimate re-estimates its cost class in the
    application's speed (never the machine's factor: only the calibration measures that)."""

    def record(future: concurrent.futures.Future) -> None:
        if speed is None or estimate is None or path not in MEASURED or not estimate.model:
            return
        if estimate.case is None or future.cancelled() or future.exception() is not None:
            return
        if future.result()[0] == 200 and flight.seconds is not None:
            speed.record(estimate.model, estimate.model_seconds, flight.seconds, estimate.case)

    return record


def body_too_slow(seconds: float) -> tuple[int, list, bytes]:
    """The 408 of a body that did not arrive within `seconds` (the connection is closed: a slowloris gains nothing)."""
    return json_response(
        408,
        {"detail": f"the request body did not arrive within {seconds:g} s (ORBEQ_BODY_SECONDS)"},
        {"connection": "close"},
    )


class BodyLimit:
    """Pure ASGI middleware: bodies bounded in size and in time before they are read, long JSON numbers kept exact."""

    def __init__(self, app: ASGIApp, settings: Settings):
        self.app, self.settings = app, settings

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope.get("method") not in BODY_METHODS or in_child():
            await self.app(scope, receive, send)
            return
        limit = self.settings.max_body_bytes
        headers = {k.lower(): v for k, v in scope.get("headers", [])}
        try:
            declared = int(headers.get(b"content-length", b"0") or 0)
        except ValueError:
            declared = 0
        try:
            if declared > limit:
                raise BodyTooLarge()
            body = await asyncio.wait_for(read_body(receive, limit), self.settings.body_seconds)
        except TimeoutError:
            await send_answer(send, *body_too_slow(self.settings.body_seconds))
            return
        except BodyTooLarge:
            await send_answer(
                send,
                *json_response(
                    413,
                    {
                        "detail": f"the request body is larger than the limit of {limit} bytes (ORBEQ_MAX_BODY)"
                    },
                    {"connection": "close"},
                ),
            )
            return
        if scope.get("path", "").startswith("/v1/") and body:
            wrong = unsupported_media(headers.get(b"content-type", b"").decode("latin-1"), body)
            if wrong is not None:
                await send_answer(send, *json_response(415, {"detail": wrong}))
                return
            body = await run_in_threadpool(exact_numbers_apart, body, self.settings.memory_bytes)
        await self.app(scope, _replaying(body, receive), send)


LINGER_SECONDS = 5.0
"""How long an answer the store will keep stays shared with identical requests after it is given (`service.shared`):
long enough for the stored-answer middleware to write it, so that none of them starts a second child meanwhile."""


class Isolated:
    """Pure ASGI middleware: a POST to a model path is computed in a killable child process; every request is served
    with the application's speed (`serving`) and, in the server process, with nothing computing (`no_computing`)."""

    def __init__(self, app: ASGIApp, api: FastAPI, settings: Settings):
        self.app, self.api, self.settings = app, api, settings
        self._route = PostRoutes(api)
        self._slots = Slots(settings.sync_workers)
        linger = LINGER_SECONDS if settings.store_results else 0.0  # the window exists only with a store
        self._in_flight: InFlight[tuple[int, list, bytes]] = InFlight(linger, self._to_be_stored)

    def _to_be_stored(self, answer: tuple[int, list, bytes]) -> bool:
        """True for an answer the stored-answer middleware keeps (a 200 the store keeps: `Store.keeps`)."""
        store = getattr(self.api.state, "store", None)
        return answer[0] == 200 and store is not None and store.keeps(len(answer[2]))

    @property
    def _speed(self) -> Speed | None:
        return getattr(self.api.state, "speed", None)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        with serving(self._speed), self._server_side():
            await self._gate(scope, receive, send)

    @staticmethod
    def _server_side() -> AbstractContextManager:
        """In the server process nothing computes (`no_computing`); in a child, the route does."""
        return nullcontext() if in_child() else no_computing("in the server process, outside a child")

    async def _gate(self, scope: Scope, receive: Receive, send: Send) -> None:
        path = scope.get("path", "")
        if scope["type"] != "http" or scope.get("method") != "POST" or not is_model_path(path) or in_child():
            await self.app(scope, receive, send)
            return
        route = self._route(path)
        if route is None:
            await self.app(scope, receive, send)
            return
        body = await read_body(receive, max(self.settings.max_body_bytes, 1) * 4)
        budget = self.settings.sync_budget_seconds
        screen = await run_in_threadpool(screened, route, path, body, budget, self._speed)
        if screen.refused:  # 422 from the route's validation: the endpoint, and any solve, never runs
            await self.app(scope, _replaying(body, receive), send)
            return
        scope["route"] = route  # the metrics label this request by its route template
        if screen.over_budget and screen.estimate is not None:
            await send_answer(send, *over_budget_answer(path, screen.estimate, budget))  # no route, no child
            return
        headers = {k.lower(): v for k, v in scope.get("headers", [])}
        content_type = headers.get(b"content-type", b"application/json").decode("latin-1")
        query = scope.get("query_string", b"").decode("latin-1")
        target = f"{path}?{query}" if query else path
        await send_answer(
            send,
            *await self._isolated(route, target, body, content_type, receive, screen.estimate, not query),
        )

    async def _isolated(
        self,
        route,
        path: str,
        body: bytes,
        content_type: str,
        receive: Receive,
        estimate: Estimate | None = None,
        may_hand_off: bool = True,
    ) -> tuple[int, list, bytes]:
        """The answer of a model request computed in a child; identical concurrent ones share it (`service.shared`)."""
        key = request_fingerprint(path, content_type, body, answer_version(self.api))

        def compute(audience: Audience) -> Awaitable[tuple[int, list, bytes]]:
            return self._computed(route, path, body, content_type, audience, estimate, may_hand_off)

        return await self._in_flight.answer(key, receive, compute)

    async def _computed(
        self,
        route,
        path: str,
        body: bytes,
        content_type: str,
        audience: Audience,
        estimate: Estimate | None,
        may_hand_off: bool,
    ) -> tuple[int, list, bytes]:
        """A slot, a child, and its answer (or the job it became); stopped once every waiting client has gone."""
        wait = self.settings.sync_wait_seconds
        if not await self._slots.acquire(estimate.seconds if estimate is not None else None, wait):
            return json_response(
                429,
                {
                    "detail": f"all {self.settings.sync_workers} computing slots stayed busy for {wait:g} s; "
                    f"try again later or submit the request as a job (POST {JOBS_PATH})"
                },
                {"retry-after": str(max(1, round(wait)))},
            )
        limit, wait_for = self.settings.sync_limit, self.settings.hand_off_seconds
        hand_off_at = wait_for if may_hand_off and self.settings.run_jobs and wait_for < limit else None
        child = new_child_token()  # from here on every answer names the child (CHILD_HEADER)
        flight = Flight(
            answer_in_child,
            (self.api, path, body, content_type),
            seconds=self.settings.job_seconds if hand_off_at is not None else limit,
            memory_bytes=self.settings.memory_bytes,
            watch=Watch(audience.gone, limit),
        )
        flight.future.add_done_callback(recorder(self._speed, path, estimate, flight))
        try:
            if not await flight.wait(hand_off_at):
                try:
                    job = await run_in_threadpool(hand_off, self.api, route, path, body, flight, estimate)
                except OverLimit as exc:  # a job the limits refuse: its flight is stopped, after it ran
                    return naming_child(refusal(exc), child)
                if job is not None:
                    return naming_child(accepted(job, wait_for), child, goes_on_as_job(flight))
                await flight.wait(None)  # no job to hand it to: the synchronous limit still holds
            return naming_child(self._answer(flight, path, limit), child)
        finally:
            self._slots.release()

    def _answer(self, flight: Flight, path: str, limit: float) -> tuple[int, list, bytes]:
        """The HTTP answer of an ended flight: the child's, or why there is none."""
        try:
            return flight.future.result()
        except (OverTime, StoppedOnRequest) as exc:
            if isinstance(exc, StoppedOnRequest) and not flight.watch.over_limit:
                return json_response(499, {"detail": f"stopped: {exc}"})
            return json_response(
                413,
                {
                    "detail": f"this request ran longer than the synchronous limit of {limit:g} s (ORBEQ_SYNC_LIMIT) and "
                    f"was stopped. Submit it as a job: POST {JOBS_PATH} with "
                    f'{{"path": "{path}", "request": <this body>}}, then GET {JOBS_PATH}/{{id}}.',
                    "use": JOBS_PATH,
                    "job": {"path": path},
                    "limit_seconds": limit,
                },
            )
        except OverMemory as exc:
            return json_response(413, {"detail": f"this request {exc} (ORBEQ_MEMORY_MB)", "use": JOBS_PATH})
        except Stopped as exc:
            log.error("the child computing POST %s failed: %s", path, exc)
            return json_response(
                500, {"detail": f"internal error in the computing process ({str(exc)[:200]})"}
            )


CHILD_HEADER = "x-orbeq-child"
"""On every answer of a request that started a child (`Isolated`), whatever became of it (answered, refused at the
hand-off after running, stopped at a limit, handed off): a token naming that child, the same for every identical
request that shared it, followed by " job" when the child goes on as its job's run (the job's one attempt is that
child). Answers from the store, refusals at the gate and busy slots (429) carry none: no child was started for them."""


def new_child_token() -> str:
    """A token naming one child in its answers: random, so it tells nothing of how many requests came before."""
    return secrets.token_hex(8)


def naming_child(
    answer: tuple[int, list, bytes], token: str, as_job: bool = False
) -> tuple[int, list, bytes]:
    """`answer` with `CHILD_HEADER` naming the child that computed (or began computing) it; `as_job`: that child
    goes on as its job's run."""
    status, headers, body = answer
    value = f"{token} job" if as_job else token
    return status, [*headers, (CHILD_HEADER.encode("latin-1"), value.encode("latin-1"))], body


def goes_on_as_job(flight: Flight) -> bool:
    """True when `hand_off` made the flight's child the run of its job (watched by that job's supervisor); False
    when the flight was stopped (the request's job is another run, or waits queued)."""
    return flight.adopted


def accepted(job, waited: float) -> tuple[int, list, bytes]:
    """202: the request ran past the `waited` seconds of a synchronous answer and goes on as `job`; its URL in
    Location."""
    from service.jobs.status import job_status

    location = f"{JOBS_PATH}/{job.id}"
    return json_response(
        202,
        job_status(job).model_dump(mode="json"),
        {"location": location, "retry-after": "1", "x-orbeq-waited": f"{waited:g}"},
    )

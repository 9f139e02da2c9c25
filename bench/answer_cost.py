"""Benchmark: what a two-body answer costs beyond its solve (issue 29, item 7).

    python bench/answer_cost.py [--runs R]

The physical two-body example (schemas.two_body.PHYSICAL_EXAMPLE: 576 equilibria with verdicts, feasibility and
quaternions, about 2.7 MB of JSON). A request is computed in a child forked from the server, which computes nothing
itself (`service.gate`): so each figure here is measured in a child forked from this process, which computes nothing
either, and finds what the request's child finds. Prints the median over R runs of

- the solve alone (`solve_two_body`);
- the steps of the answer after it, in one child: the verdicts (mechanics), the response model (`response_of`,
  the verdicts included) and its JSON;
- the whole answer over HTTP: the server (uvicorn, in a thread of this process, on a free loopback port, as
  `orbeq serve` runs it) and an HTTP client (httpx) reading the whole answer: the gate, the child, the store's key
  and read, the bytes (the store's write follows the answer); each run under a new answer version, so that none is
  answered from the store;
- its floor: the same request with the pipeline's answer made beforehand (in a child), so that the request's child
  only serializes it: what the answer costs whatever its solve and verdicts (the gate, the fork, the application's
  first request in the child, the JSON, the store). The server builds its routes at start-up
  (`service.app.warm_routes`, in its lifespan), so the child's first request finds them built;
  the store's file is a new one, with the pages of the default cap (`service.sqlite_file.page_size_for`);

as wall time and as CPU time (a busy machine stretches the wall times more than the CPU times; an answer's CPU time
counts its child's whole life, its teardown after the answer included), and the ratio of the answer to the solve. Each step starts without what an earlier step of its child kept (`fresh`): the response model's
verdicts are computed again, as in an answer.
"""

from __future__ import annotations

import argparse
import resource
import socket
import statistics
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import httpx  # noqa: E402
import uvicorn  # noqa: E402
from fastapi import FastAPI  # noqa: E402

import service.routes.two_body as route  # noqa: E402
from mechanics.core.verdicts.pencil import exact_spectrum_cache_clear  # noqa: E402
from mechanics.two_body.equilibria import solve_two_body  # noqa: E402
from mechanics.two_body.verdicts import two_body_verdicts  # noqa: E402
from schemas.two_body import PHYSICAL_EXAMPLE, TwoBodyRequest, TwoBodyResponse  # noqa: E402
from service.app import create_app  # noqa: E402
from service.http_server import server_options  # noqa: E402
from service.inputs import coefficients_of, two_bodies  # noqa: E402
from service.isolation import run_isolated  # noqa: E402
from service.pipelines.two_body import response_of  # noqa: E402
from service.settings import Settings  # noqa: E402

PATH = "/v1/two-body/equilibria"
CHILD_SECONDS = 300.0

Seconds = tuple[float, float]
"""Wall and CPU seconds."""


def cpu_seconds() -> float:
    """CPU time of this process and of its ended children (a request's child is waited for), in microseconds' steps."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def timed(f: Callable[[], Any]) -> tuple[Seconds, Any]:
    """Wall and CPU seconds of one call of f, and its result."""
    w, c = time.perf_counter(), cpu_seconds()
    out = f()
    return (time.perf_counter() - w, cpu_seconds() - c), out


def solve_in_child() -> Seconds:
    """Run in a child: the solve of the example."""
    coefficients = coefficients_of(TwoBodyRequest.model_validate(PHYSICAL_EXAMPLE))
    seconds, _ = timed(lambda: solve_two_body(coefficients))
    return seconds


def fresh() -> None:
    """Forget what the verdicts keep between calls (`mechanics.core.verdicts.pencil`): a step starts as an answer does."""
    exact_spectrum_cache_clear()


def steps_in_child() -> dict[str, Any]:
    """Run in a child: the solve, then each step of the answer after it, and the answer's size."""
    req = TwoBodyRequest.model_validate(PHYSICAL_EXAMPLE)
    result = solve_two_body(coefficients_of(req))
    fresh()
    verdicts, _ = timed(lambda: two_body_verdicts(result, two_bodies(req)))
    fresh()
    model, response = timed(lambda: response_of(req, result, 0.0))
    text, _ = timed(response.model_dump_json)
    return {"verdicts": verdicts, "model": model, "json": text, "equilibria": len(result.equilibria)}


def answer_in_child() -> TwoBodyResponse:
    """Run in a child: the pipeline's answer to the example, sent back to be served as made (`floor_answers`)."""
    req = TwoBodyRequest.model_validate(PHYSICAL_EXAMPLE)
    return response_of(req, solve_two_body(coefficients_of(req)), 0.0)


def reaped() -> None:
    """Wait for the children this process reaps aside (`service.isolation`, after their answers): their CPU time is
    then counted."""
    for thread in threading.enumerate():
        if thread.name.startswith("reap-"):
            thread.join()


class Server:
    """The application served by uvicorn in a thread on a free loopback port, and an HTTP client to it."""

    def __init__(self, app: FastAPI, settings: Settings):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        config = uvicorn.Config(
            app, host="127.0.0.1", port=port, log_level="warning", **server_options(settings)
        )
        self.app, self.server = app, uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, name="uvicorn", daemon=True)
        self.client = httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=CHILD_SECONDS)

    def __enter__(self) -> Server:
        self.thread.start()
        while not self.server.started:
            if not self.thread.is_alive():
                raise SystemExit("the server did not start")
            time.sleep(0.01)
        return self

    def __exit__(self, *exc: object) -> None:
        self.client.close()
        self.server.should_exit = True
        self.thread.join()


def floor_answers(server: Server, made: TwoBodyResponse, runs: int) -> list[Seconds]:
    """`http_answers` with the route's pipeline answering `made` at once: what an answer costs beyond its pipeline."""
    pipeline = route.answer
    route.answer = lambda req, budget: made
    try:
        return http_answers(server, runs)[0]
    finally:
        route.answer = pipeline


def median(runs: list[Seconds]) -> Seconds:
    return statistics.median(w for w, _ in runs), statistics.median(c for _, c in runs)


def http_answers(server: Server, runs: int) -> tuple[list[Seconds], int]:
    """Wall and CPU seconds of each whole answer over HTTP, and the answer's size in bytes."""
    state = server.app.state
    version, size, out = state.answer_version, 0, []
    for n in range(runs):
        state.answer_version = f"{version}+bench{n}"  # a new key: the store misses, computes and keeps it
        reaped()
        w, c = time.perf_counter(), cpu_seconds()
        r = server.client.post(PATH, json=PHYSICAL_EXAMPLE)
        wall = time.perf_counter() - w
        reaped()
        out.append((wall, cpu_seconds() - c))
        if r.status_code != 200 or r.headers.get("x-orbeq-stored") != "false":
            raise SystemExit(f"unexpected answer {r.status_code}: {r.text[:300]}")
        size = len(r.content)
    return out, size


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    solves, steps, answers, floors = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        settings = replace(Settings.from_env(), calibrate=False, db_path=Path(tmp) / "orbeq.sqlite3")
        with Server(create_app(settings), settings) as server:
            http_answers(server, 1)  # the store file, the routes' first call
            made = run_isolated(answer_in_child, seconds=CHILD_SECONDS, purpose="bench")
            for _ in range(args.runs):  # interleaved, so that a change of the machine's load touches them all
                solves.append(run_isolated(solve_in_child, seconds=CHILD_SECONDS, purpose="bench"))
                steps.append(run_isolated(steps_in_child, seconds=CHILD_SECONDS, purpose="bench"))
                answer, size = http_answers(server, 1)
                answers += answer
                floors += floor_answers(server, made, 1)
    solve, http, floor = median(solves), median(answers), median(floors)
    print(f"two-body physical example: {steps[0]['equilibria']} equilibria, {size / 1e6:.2f} MB of JSON")
    print(f"median of {args.runs} runs      wall s   CPU s")
    rows = [
        ("solve", solve),
        ("  verdicts", median([s["verdicts"] for s in steps])),
        ("  response model", median([s["model"] for s in steps])),
        ("  its JSON", median([s["json"] for s in steps])),
        ("answer over HTTP", http),
        ("  its floor", floor),
    ]
    for name, (wall, cpu) in rows:
        print(f"{name:22s} {wall:7.3f} {cpu:7.3f}")
    print(f"answer / solve        {http[0] / solve[0]:7.2f}x {http[1] / solve[1]:6.2f}x")
    print(f"floor / solve         {floor[0] / solve[0]:7.2f}x {floor[1] / solve[1]:6.2f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

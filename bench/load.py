"""Load bench: N concurrent clients for D seconds against a mix of requests, on loopback only.

    python bench/load.py                      # starts its own `orbeq serve` on a free 127.0.0.1 port
    python bench/load.py --clients 50 --duration 60
    python bench/load.py --url http://127.0.0.1:8000 --pid 1234   # an already running server
    python bench/load.py --clients 20 --duration 60 --hostile 4     # 4 more clients sending hostile requests

Prints requests per second, p50/p99 latency (overall and per kind of request), the error
count (an unexpected status or a failed request; must be 0) and the server's resident memory
before and after. With `--hostile N`, N further clients send a hostile mix (a two-body solve with
60-digit rationals, the same as a job, generic two-body solves that do run, a 2 MiB body, deep
nesting, made-up methods); the cheap requests' p99 with and without them is the figure to watch.
Every loop is bounded by the duration; the script stops by itself and exits 1 when there was any error.

    python bench/load.py --mix hostile --clients 12 --duration 75   # cheap and hostile requests mixed (issue 29)

`--mix hostile`: every client draws from cheap requests (examples/two-body-equilibria.json,
examples/rigid-body-equilibria.json, generic two-body and rigid-body points of its own) and hostile ones (the two-body
degenerate classes m1 m2 = 1, n1 n2 = 1 and the mirror m1 = -n2, 60-digit rationals near m1 = m2 = n1 = n2 = 1, a
spatial chain of three, which must be a 202 job or a 413, a planar chain of six, non-ASCII digits, a wrong content
type, 50 KB of junk, missing fields), while side tasks send bursts of identical concurrent requests, submit distinct
jobs until the queue is full (ORBEQ_MAX_QUEUED: 429), poll /healthz every 0.2 s and sample the server's child
processes (psutil, every 20 ms). It prints the cheap requests' p50/p99, /healthz's worst latency, the count of each
status (5xx must be 0), and the child processes the server started (orbeq_children_total, by purpose) against the
computations its answers name: every answer of a request that started a child names it (X-Orbeq-Child, one token for
the identical requests that shared it), whatever became of it: a 200, a 429 or 413 after it ran (the job queue full at
the hand-off, a limit), a 202 (" job" when the child goes on as its job's run), plus the runs of jobs (their attempts;
a handed-off child is its job's one attempt, counted once). An answer's status alone does not tell: a 429 or a 413 may
come after a child ran for the hand-off's ORBEQ_SYNC_SECONDS (issue 29, item 8: the mirror class's solves, refused
at the hand-off while the flood kept the queue full, were the children counted against no computation). It exits 1 on
any 5xx, failed request, status outside a kind's expected set, or children not equal to the computations.
"""

from __future__ import annotations

import argparse
import asyncio
import ipaddress
import json
import os
import random
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlparse

import httpx
import psutil

# the repository first: tests/groebner/ (no __init__) must not shadow the package groebner
sys.path[:0] = [str(Path(__file__).resolve().parents[1]), str(Path(__file__).resolve().parents[1] / "tests")]
from processes import stop  # noqa: E402

PRECESSION = "/v1/cylindrical-precession/stability"


@dataclass(frozen=True)
class Kind:
    name: str
    weight: int
    method: str
    path: str
    body: object = None
    expected: tuple[int, ...] = (200,)


@dataclass
class Tally:
    latencies: dict[str, list[float]] = field(default_factory=dict)
    errors: dict[str, int] = field(default_factory=dict)
    examples: list[str] = field(default_factory=list)

    def record(self, kind: str, seconds: float, error: str | None) -> None:
        self.latencies.setdefault(kind, []).append(seconds)
        if error is not None:
            self.errors[kind] = self.errors.get(kind, 0) + 1
            if len(self.examples) < 5:
                self.examples.append(f"{kind}: {error}")


def loopback_only(url: str) -> None:
    host = urlparse(url).hostname or ""
    try:
        ok = ipaddress.ip_address(host).is_loopback
    except ValueError:
        ok = host == "localhost"
    if not ok:
        sys.exit(f"refusing to load {url}: this bench only targets loopback addresses")


def rss_bytes(pid: int | None) -> int | None:
    if pid is None:
        return None
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    except OSError:
        return None
    return None


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(db: Path, log: Path) -> tuple[subprocess.Popen, str]:
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORBEQ_")}
    env["ORBEQ_DB"] = str(db)
    script = Path(sys.executable).with_name("orbeq")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "service.cli"]
    with open(log, "ab") as out:
        proc = subprocess.Popen(
            command + ["serve", "--host", "127.0.0.1", "--port", str(port)],
            env=env,
            stdout=out,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            sys.exit(f"server exited with {proc.returncode}; see {log}")
        try:
            if httpx.get(url + "/healthz", timeout=2).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            pass
        time.sleep(0.2)
    proc.kill()
    sys.exit(f"server not up in 60 s; see {log}")


def stop_server(proc: subprocess.Popen) -> None:
    stop(proc)


def request_mix(paths: set[str], job_id: str | None, job_submission: dict | None) -> list[Kind]:
    kinds = [
        Kind("healthz", 30, "GET", "/healthz"),
        Kind("metrics", 5, "GET", "/metrics"),
        Kind(
            "invalid job (422)", 10, "POST", "/v1/jobs", {"path": "/v1/no-such-model", "request": {}}, (422,)
        ),
        Kind("unknown job (404)", 5, "GET", "/v1/jobs/0000", None, (404,)),
    ]
    if job_submission is not None:
        kinds.append(Kind("repeated job (from the store)", 20, "POST", "/v1/jobs", job_submission, (202,)))
    if job_id is not None:
        kinds.append(Kind("job status", 20, "GET", f"/v1/jobs/{job_id}"))
    if PRECESSION in paths:
        kinds.append(
            Kind(
                "precession, invalid (422)", 10, "POST", PRECESSION, {"alpha": "x", "eccentricity": 2}, (422,)
            )
        )
    return kinds


BIG = "12345678901234567890123456789012345678901234567890123456789"
SIXTY_DIGITS = {
    "dimensionless": {
        "m1": f"{BIG}7/{BIG}1",
        "m2": f"{BIG}3/{BIG}9",
        "n1": f"{BIG}1/{BIG}3",
        "n2": f"{BIG}9/{BIG}7",
    }
}
TWO_BODY = "/v1/two-body/equilibria"


def hostile_mix(rng: random.Random) -> list[Kind]:
    """Requests an attacker or a careless client sends; each kind lists the answers a sound server may give."""
    generic = {"dimensionless": {"m1": f"17/{rng.randint(10, 99)}", "m2": "1/2", "n1": "1/3", "n2": "5/7"}}
    return [
        Kind(
            "hostile: 60-digit two-body", 3, "POST", TWO_BODY, SIXTY_DIGITS, (202, 413, 429)
        ),  # 202: a job now
        Kind(
            "hostile: 60-digit two-body job",
            2,
            "POST",
            "/v1/jobs",
            {"path": TWO_BODY, "request": SIXTY_DIGITS},
            (202, 413, 429),
        ),
        Kind("hostile: generic two-body", 2, "POST", TWO_BODY, generic, (200, 202, 413, 429)),
        Kind("hostile: 2 MiB body", 2, "POST", TWO_BODY, {"pad": "x" * (2 << 20)}, (413,)),
        Kind("hostile: deep nesting", 2, "POST", TWO_BODY, None, (400, 413, 422)),
        Kind("hostile: made-up method", 2, "BREW", "/healthz", None, (405,)),
    ]


DEEP = b"[" * 100_000 + b"]" * 100_000


async def hostile_loop(client: httpx.AsyncClient, stop_at: float, tally: Tally, rng: random.Random) -> None:
    while time.monotonic() < stop_at:
        kinds = hostile_mix(rng)
        kind = rng.choices(kinds, [k.weight for k in kinds])[0]
        start = time.perf_counter()
        error = None
        try:
            if kind.name.endswith("deep nesting"):
                response = await client.post(
                    kind.path, content=DEEP, headers={"content-type": "application/json"}
                )
            else:  # a solve that runs may take the synchronous limit (60 s) and a wait for a slot
                response = await client.request(kind.method, kind.path, json=kind.body, timeout=90)
            if response.status_code not in kind.expected:
                error = f"status {response.status_code}: {response.text[:200]}"
        except httpx.HTTPError as exc:
            error = f"{type(exc).__name__}: {exc}"
        tally.record(kind.name, time.perf_counter() - start, error)


async def client_loop(
    client: httpx.AsyncClient,
    kinds: list[Kind],
    weights: list[int],
    stop_at: float,
    tally: Tally,
    rng: random.Random,
) -> None:
    while time.monotonic() < stop_at:
        kind = rng.choices(kinds, weights)[0]
        start = time.perf_counter()
        error = None
        try:
            response = await client.request(kind.method, kind.path, json=kind.body)
            if response.status_code not in kind.expected:
                error = f"status {response.status_code}: {response.text[:200]}"
        except httpx.HTTPError as exc:
            error = f"{type(exc).__name__}: {exc}"
        tally.record(kind.name, time.perf_counter() - start, error)


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))] if ordered else float("nan")


async def run(
    url: str, clients: int, duration: float, seed: int, hostile: int = 0
) -> tuple[Tally, float, list[Kind]]:
    limits = httpx.Limits(max_connections=clients + hostile, max_keepalive_connections=clients + hostile)
    async with httpx.AsyncClient(base_url=url, timeout=httpx.Timeout(30.0), limits=limits) as client:
        paths = set((await client.get("/openapi.json")).json().get("paths", {}))
        job_id = submission = None
        if PRECESSION in paths:
            submission = {"path": PRECESSION, "request": {"alpha": "1.2", "eccentricity": "0.1"}}
            job = await client.post("/v1/jobs", json=submission)
            if job.status_code == 202:
                job_id = job.json()["id"]
                deadline = time.monotonic() + 120
                while time.monotonic() < deadline:  # let it finish: afterwards it is served from the store
                    state = (await client.get(f"/v1/jobs/{job_id}")).json()["state"]
                    if state in ("done", "failed"):
                        break
                    await asyncio.sleep(0.25)
        kinds = request_mix(paths, job_id, submission)
        weights = [k.weight for k in kinds]
        tally = Tally()
        rng = random.Random(seed)
        started = time.monotonic()
        stop_at = started + duration
        loops = [
            client_loop(client, kinds, weights, stop_at, tally, random.Random(rng.random()))
            for _ in range(clients)
        ]
        loops += [hostile_loop(client, stop_at, tally, random.Random(rng.random())) for _ in range(hostile)]
        await asyncio.gather(*loops)
        return tally, time.monotonic() - started, kinds


# ---------------------------------------------------------------- --mix hostile (issue 29, item 8)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RIGID = "/v1/rigid-body/equilibria"
CHAIN = "/v1/chain/equilibria"
JOBS = "/v1/jobs"
REFUSED = (413, 415, 422, 429)
"""Answers that may come without any computation; a 413 or 429 may also come after a child ran (at the hand-off, at a
limit), and a 422 from a solve near a bifurcation: the answer then names its child (X-Orbeq-Child)."""
CHILD = "x-orbeq-child"
"""The header naming the child of an answer (`service.gate.CHILD_HEADER`)."""
SOUND = (200, 202, 413, 429)
"""What a sound server may answer to a request that does run: done, a job now, over the budget, busy."""
CHEAP = (200, 202, 429)
"""A cheap request under load: answered, or (slots busy) a job now or busy; the per-kind counts show which."""


def chain_request(n: int, planar: bool, seed: int) -> dict:
    """A chain of n bodies in general position: tensors with products of inertia, hinge points off the axes."""
    r = random.Random(seed)
    bodies = []
    for i in range(n):
        J = [["0"] * 3 for _ in range(3)]
        for a in range(3):
            J[a][a] = (
                f"{r.randint(80, 120)}/2"  # 40..60: every triangle inequality holds, products stay small
            )
        for a in range(3):
            for b in range(a):
                if not (planar and 1 in (a, b)):  # planar: y a principal axis, on the orbit normal
                    J[a][b] = J[b][a] = f"{r.randint(-3, 3)}/{r.randint(1, 5)}"

        def point() -> list[str]:
            return ["0" if planar and k == 1 else f"{r.randint(-9, 9)}/{r.randint(1, 5)}" for k in range(3)]

        body: dict = {"mass": str(r.randint(1, 20)), "inertia_tensor": J}
        if i:
            body["prev"] = point()
        if i < n - 1:
            body["next"] = point()
        bodies.append(body)
    return {"bodies": bodies, "planar": planar}


def dimensionless(m1: str, m2: str, n1: str, n2: str, **extra) -> dict:
    return {"dimensionless": {"m1": m1, "m2": m2, "n1": n1, "n2": n2, **extra}}


def rigid_point(rng: random.Random, scale: int = 30) -> dict:
    """A rigid body with distinct moments A < B < C <= A + B (the triangle inequality), drawn afresh."""
    A = rng.randint(scale, 2 * scale)
    B = rng.randint(2 * scale + 1, 3 * scale)
    return {"inertia": {"A": A, "B": B, "C": rng.randint(3 * scale + 1, A + B)}}


MIRROR = dimensionless("2", "1/2", "-1/2", "-2", coupling_sign=1)
"""m1 m2 = 1 and n1 n2 = 1 with the mirror m1 = -n2: the two-body class with the most families."""
DIGITS = ("1234567890" * 6)[:59]


@dataclass(frozen=True)
class Sent:
    """One request of the hostile mix: what to send and which answers are sound."""

    name: str
    path: str
    body: object = None
    expected: tuple[int, ...] = (200,)
    content: bytes | None = None
    content_type: str = "application/json"
    cheap: bool = False


def cheap_request(rng: random.Random) -> Sent:
    """The requests whose latency is the figure: the examples (stored after their first answer) and fresh points."""
    k = rng.random()
    if k < 0.3:
        return Sent(
            "cheap: example two-body",
            TWO_BODY,
            json.loads((EXAMPLES / "two-body-equilibria.json").read_text()),
            CHEAP,
            cheap=True,
        )
    if k < 0.6:
        return Sent(
            "cheap: example rigid-body",
            RIGID,
            json.loads((EXAMPLES / "rigid-body-equilibria.json").read_text()),
            CHEAP,
            cheap=True,
        )
    if k < 0.8:
        body = rigid_point(rng)
        return Sent("cheap: rigid-body point", RIGID, body, CHEAP, cheap=True)
    body = dimensionless(f"17/{rng.randint(11, 99)}", "1/2", "1/3", f"5/{rng.randint(6, 13)}")
    return Sent("cheap: generic two-body point", TWO_BODY, body, CHEAP, cheap=True)


def hostile_request(rng: random.Random) -> Sent:
    """One hostile request, drawn with the weights below; fresh numbers where a stored answer would hide the work."""
    j = rng.randint(2, 9)
    near = dimensionless(
        f"{DIGITS}{rng.randint(1, 9)}/{DIGITS}1",
        f"{DIGITS}3/{DIGITS}9",
        f"{DIGITS}1/{DIGITS}3",
        f"{DIGITS}9/{DIGITS}7",
    )
    choices: list[tuple[int, Sent]] = [
        (4, Sent("hostile: mirror m1 m2 = n1 n2 = 1, m1 = -n2", TWO_BODY, MIRROR, SOUND)),
        (3, Sent("hostile: m1 m2 = 1", TWO_BODY, dimensionless(f"{j}/3", f"3/{j}", "1/3", "5/7"), SOUND)),
        (3, Sent("hostile: n1 n2 = 1", TWO_BODY, dimensionless("17/10", "1/2", f"{j}/5", f"5/{j}"), SOUND)),
        (3, Sent("hostile: 60 digits near m = n = 1", TWO_BODY, near, SOUND + (422,))),
        (
            2,
            Sent(
                "hostile: 60 digits near 1, job", JOBS, {"path": TWO_BODY, "request": near}, (202, 413, 429)
            ),
        ),
        (
            2,
            Sent(
                "hostile: spatial chain of three",
                CHAIN,
                chain_request(3, False, rng.randint(1, 3)),
                (202, 413),
            ),
        ),
        (
            1,
            Sent(
                "hostile: spatial chain of three, job",
                JOBS,
                {"path": CHAIN, "request": chain_request(3, False, rng.randint(1, 3))},
                (202, 429),
            ),
        ),
        (2, Sent("hostile: planar chain of six", CHAIN, chain_request(6, True, rng.randint(1, 3)), SOUND)),
        (
            3,
            Sent(
                "hostile: non-ASCII digits",
                TWO_BODY,
                dimensionless("\u0661\u0667/\u0661\u0660", "1/2", "1/3", "5/7"),
                (422,),
            ),
        ),
        (
            3,
            Sent(
                "hostile: wrong content type",
                TWO_BODY,
                None,
                (415,),
                json.dumps(MIRROR).encode(),
                "text/plain",
            ),
        ),
        (2, Sent("hostile: 50 KB junk", TWO_BODY, None, (400, 422), rng.randbytes(50 * 1024))),
        (3, Sent("hostile: missing fields", TWO_BODY, {"dimensionless": {"m1": "17/10"}}, (422,))),
        (1, Sent("hostile: missing bodies", CHAIN, {"planar": True}, (422,))),
    ]
    return rng.choices([c for _, c in choices], [w for w, _ in choices])[0]


@dataclass
class Seen:
    """What the hostile run saw: latencies and statuses per kind, what was computed, the jobs made."""

    latencies: dict[str, list[float]] = field(default_factory=dict)
    statuses: dict[str, Counter] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)
    unexpected: int = 0
    computed_sync: set[str] = field(default_factory=set)
    """(path, body) of the synchronous answers computed now (200, not from the store): identical ones count once."""
    computed_answers: int = 0
    """Those answers, each one: identical concurrent requests share one computation, so this is an upper bound."""
    children: dict[str, Counter] = field(default_factory=dict)
    """The children the answers name (X-Orbeq-Child): token -> the statuses of the answers that named it."""
    children_as_jobs: set[str] = field(default_factory=set)
    """Those of them that went on as their job's run (" job"): that job's attempt is the same child."""
    computed_by_body: dict[str, set[str]] = field(default_factory=dict)
    """(path, body) of a 200 computed now -> the children that computed it: more than one is a computation repeated
    that the store or the sharing of identical requests should have spared."""
    jobs: set[str] = field(default_factory=set)
    health: list[float] = field(default_factory=list)
    health_bad: Counter = field(default_factory=Counter)
    flood: dict = field(default_factory=dict)
    bursts: list[str] = field(default_factory=list)

    def record(self, sent: Sent, seconds: float, response: httpx.Response | None, error: str | None) -> None:
        self.latencies.setdefault(sent.name, []).append(seconds)
        status = "failed" if response is None else str(response.status_code)
        self.statuses.setdefault(sent.name, Counter())[status] += 1
        if response is not None:
            what = (
                sent.path
                + " "
                + (json.dumps(sent.body, sort_keys=True) if sent.body is not None else repr(sent.content))
            )
            token, _, became = response.headers.get(CHILD, "").partition(" ")
            if response.status_code == 200 and response.headers.get("x-orbeq-stored") == "false":
                self.computed_answers += 1
                self.computed_sync.add(what)
                token = token or f"unnamed: {what}"  # a server that names no child: one per distinct answer
                self.computed_by_body.setdefault(what, set()).add(token)
            if token:
                self.children.setdefault(token, Counter())[str(response.status_code)] += 1
                if became == "job":
                    self.children_as_jobs.add(token)
            if response.status_code == 202:
                job = job_of(response)
                if job:
                    self.jobs.add(job)
            if response.status_code not in sent.expected:
                error = f"status {response.status_code}: {response.text[:160]}"
        if error is not None:
            self.unexpected += 1
            if len(self.errors) < 8:
                self.errors.append(f"{sent.name}: {error}")


def job_of(response: httpx.Response) -> str | None:
    """The job id of a 202: from its Location, or the body of POST /v1/jobs."""
    location = response.headers.get("location", "")
    if "/v1/jobs/" in location:
        return location.rsplit("/", 1)[-1]
    try:
        return response.json().get("id")
    except ValueError:
        return None


async def send(client: httpx.AsyncClient, sent: Sent, seen: Seen) -> httpx.Response | None:
    start = time.perf_counter()
    response = error = None
    try:
        if sent.content is not None:
            response = await client.post(
                sent.path, content=sent.content, headers={"content-type": sent.content_type}
            )
        else:
            response = await client.post(sent.path, json=sent.body)
    except httpx.HTTPError as exc:
        error = f"{type(exc).__name__}: {exc}"
    seen.record(sent, time.perf_counter() - start, response, error)
    return response


async def mixed_client(
    client: httpx.AsyncClient, stop_at: float, seen: Seen, rng: random.Random, share: float
) -> None:
    """Cheap requests, and hostile ones with probability `share`, back to back until the stop."""
    while time.monotonic() < stop_at:
        sent = hostile_request(rng) if rng.random() < share else cheap_request(rng)
        await send(client, sent, seen)


async def bursts(
    client: httpx.AsyncClient, stop_at: float, seen: Seen, rng: random.Random, size: int = 8
) -> None:
    """Every few seconds `size` identical requests at once, on a fresh point (so not from the store): one
    synchronous two-body solve, then one job submission; identical ones must share one computation, one job."""
    k = 0
    while time.monotonic() < stop_at - 5:
        k += 1
        if k % 2:
            body = dimensionless(f"19/{rng.randint(11, 99)}", "2/3", "1/7", f"3/{rng.randint(4, 11)}")
            sent = Sent("burst: identical two-body x8", TWO_BODY, body, SOUND)
        else:
            body = rigid_point(rng)
            sent = Sent("burst: identical job x8", JOBS, {"path": RIGID, "request": body}, (202, 429))
        answers = await asyncio.gather(*(send(client, sent, seen) for _ in range(size)))
        codes = Counter(r.status_code if r is not None else "failed" for r in answers)
        ids = {job_of(r) for r in answers if r is not None and r.status_code == 202}
        bodies = {r.content for r in answers if r is not None and r.status_code == 200}
        children = {r.headers[CHILD].split(" ")[0] for r in answers if r is not None and CHILD in r.headers}
        seen.bursts.append(
            f"{sent.name}: {dict(codes)}, distinct 200 bodies {len(bodies)}, distinct job ids {len(ids)}, "
            f"children named {len(children)}"
        )
        await asyncio.sleep(4 + rng.random() * 2)


async def flood(
    client: httpx.AsyncClient, stop_at: float, seen: Seen, rng: random.Random, most: int = 400
) -> None:
    """Two long jobs take the running slots, then distinct jobs are submitted until one is refused (429):
    the queue is then full (ORBEQ_MAX_QUEUED) for the rest of the run."""
    for seed in (11, 12):
        await send(
            client,
            Sent(
                "flood: spatial chain of three, job",
                JOBS,
                {"path": CHAIN, "request": chain_request(3, False, seed)},
                (202, 429),
            ),
            seen,
        )
    await asyncio.sleep(2)
    accepted, first = 0, None
    while time.monotonic() < stop_at and accepted < most:
        body = rigid_point(rng, 300)
        response = await send(
            client, Sent("flood: distinct jobs", JOBS, {"path": RIGID, "request": body}, (202, 429)), seen
        )
        if response is not None and response.status_code == 429:
            first = response
            break
        accepted += response is not None and response.status_code == 202
    seen.flood = {
        "accepted before the first 429": accepted,
        "429": None
        if first is None
        else {"retry-after": first.headers.get("retry-after"), "detail": first.text[:160]},
    }
    while first is not None and time.monotonic() < stop_at:  # and keep knocking: the queue must stay bounded
        body = rigid_point(rng, 300)
        await send(
            client, Sent("flood: distinct jobs", JOBS, {"path": RIGID, "request": body}, (202, 429)), seen
        )
        await asyncio.sleep(1)


async def poll_health(url: str, stop_at: float, seen: Seen) -> None:
    """GET /healthz every 0.2 s on a connection of its own: its latency is the server's responsiveness."""
    async with httpx.AsyncClient(base_url=url, timeout=30) as client:
        while time.monotonic() < stop_at:
            start = time.perf_counter()
            try:
                response = await client.get("/healthz")
                if response.status_code != 200:
                    seen.health_bad[str(response.status_code)] += 1
            except httpx.HTTPError as exc:
                seen.health_bad[type(exc).__name__] += 1
            seconds = time.perf_counter() - start
            seen.health.append(seconds)
            await asyncio.sleep(max(0.0, 0.2 - seconds))


class Children(threading.Thread):
    """The server's child processes (recursive), sampled every `every` seconds: the distinct pids seen."""

    def __init__(self, pid: int, every: float = 0.02):
        super().__init__(daemon=True, name="children")
        self.server, self.every = psutil.Process(pid), every
        self.pids: set[int] = set()
        self.first: set[int] | None = None
        self.most = 0
        self.samples = 0
        self.done = threading.Event()

    def run(self) -> None:
        while not self.done.is_set():
            try:
                now = {c.pid for c in self.server.children(recursive=True)}
            except psutil.Error:
                return
            if self.first is None:
                self.first = now  # e.g. the start's calibration, counted in /metrics before the run
            self.pids |= now
            self.most = max(self.most, len(now))
            self.samples += 1
            self.done.wait(self.every)


def children_started(metrics: str) -> dict[str, float]:
    """orbeq_children_total by purpose, from /metrics."""
    out = {}
    for line in metrics.splitlines():
        if line.startswith("orbeq_children_total{"):
            purpose = line.split('purpose="', 1)[1].split('"', 1)[0]
            out[purpose] = float(line.rsplit(" ", 1)[1])
    return out


async def run_hostile(
    url: str, pid: int | None, clients: int, duration: float, seed: int, share: float
) -> tuple[Seen, dict]:
    rng = random.Random(seed)
    seen = Seen()
    limits = httpx.Limits(max_connections=clients + 16, max_keepalive_connections=clients + 16)
    sampler = Children(pid) if pid is not None else None
    async with httpx.AsyncClient(base_url=url, timeout=httpx.Timeout(60.0), limits=limits) as client:
        before = children_started((await client.get("/metrics")).text)
        if sampler is not None:
            sampler.start()
        started = time.monotonic()
        stop_at = started + duration
        tasks = [
            mixed_client(client, stop_at, seen, random.Random(rng.random()), share) for _ in range(clients)
        ]
        tasks += [
            bursts(client, stop_at, seen, random.Random(rng.random())),
            flood(client, stop_at, seen, random.Random(rng.random())),
            poll_health(url, stop_at, seen),
        ]
        await asyncio.gather(*tasks)
        elapsed = time.monotonic() - started
        # nothing new may start while we count: queued jobs are cancelled first, then the runs that started are read
        for job in sorted(seen.jobs):
            if (await client.get(f"/v1/jobs/{job}")).json().get("state") == "queued":
                await client.post(f"/v1/jobs/{job}/cancel")
        # a job counts as computed when a run of it started (attempts) and it was not answered from the store
        states: Counter = Counter()
        ran: Counter = Counter()
        failed: list[str] = []
        for job in sorted(seen.jobs):
            status = (await client.get(f"/v1/jobs/{job}")).json()
            states[status.get("state")] += 1
            if status.get("attempts") and not status.get("from_store"):
                ran[f"{status.get('path')} {status.get('state')}"] += status["attempts"]
            if status.get("state") == "failed" and len(failed) < 3:
                failed.append(f"{status.get('path')}: {str(status.get('error'))[:200]}")
            if status.get("state") == "running":
                await client.post(f"/v1/jobs/{job}/cancel")  # leave nothing running on a server of someone's
        await asyncio.sleep(1)  # the children of the last answers and of the cancelled jobs exit
        if sampler is not None:
            sampler.done.set()
            sampler.join(5)
        after = children_started((await client.get("/metrics")).text)
    facts = {
        "elapsed": elapsed,
        "children before": before,
        "children after": after,
        "job states": dict(states),
        "job runs": dict(ran),
        "jobs that ran": sum(ran.values()),
        "failed jobs": failed,
        "sampled pids": None if sampler is None else len(sampler.pids),
        "alive at start": None if sampler is None else len(sampler.first or ()),
        "most at once": None if sampler is None else sampler.most,
        "samples": None if sampler is None else sampler.samples,
    }
    return seen, facts


def computations(seen: Seen, job_runs: int) -> dict:
    """What the answers say was computed: the children they name (each once, however many identical requests shared
    it, whatever its answer) and the runs of jobs, less those runs that are a handed-off request's child."""
    named = len(seen.children)
    outcomes: Counter = Counter()
    for statuses in seen.children.values():
        outcomes[",".join(sorted(statuses))] += 1
    return {
        "named children": named,
        "by answer": dict(sorted(outcomes.items())),
        "job runs": job_runs,
        "handed-off runs": len(seen.children_as_jobs),
        "total": named + job_runs - len(seen.children_as_jobs),
        "computed twice": sorted(what for what, tokens in seen.computed_by_body.items() if len(tokens) > 1),
    }


def report_hostile(seen: Seen, facts: dict, clients: int) -> int:
    cheap = [s for name, values in seen.latencies.items() if name.startswith("cheap") for s in values]
    everything = sum(len(v) for v in seen.latencies.values())
    total: Counter = Counter()
    for counts in seen.statuses.values():
        total.update(counts)
    server_errors = sum(n for status, n in total.items() if status.startswith("5"))
    ms = lambda v: f"{1000 * v:.0f} ms"  # noqa: E731
    print(f"--mix hostile: {clients} clients, {facts['elapsed']:.1f} s, {everything} requests")
    print(
        f"cheap requests: n={len(cheap)}, p50 {ms(percentile(cheap, 0.5))}, p99 {ms(percentile(cheap, 0.99))}"
    )
    health = seen.health
    print(
        f"/healthz every 0.2 s: n={len(health)}, p50 {ms(percentile(health, 0.5))}, p99 {ms(percentile(health, 0.99))}, "
        f"worst {ms(max(health) if health else float('nan'))}, not 200: {dict(seen.health_bad) or 0}"
    )
    print(f"5xx: {server_errors}")
    print("statuses: " + ", ".join(f"{k}: {v}" for k, v in sorted(total.items())))
    for name in sorted(seen.statuses):
        values = seen.latencies[name]
        print(
            f"  {name:46s} n={len(values):5d} p50={ms(percentile(values, 0.5)):>8s} p99={ms(percentile(values, 0.99)):>8s}  "
            + " ".join(f"{k}:{v}" for k, v in sorted(seen.statuses[name].items()))
        )
    for line in seen.bursts:
        print(f"  {line}")
    print(f"queue flood: {seen.flood}")
    delta = {
        k: facts["children after"].get(k, 0) - facts["children before"].get(k, 0)
        for k in facts["children after"]
    }
    delta = {k: int(v) for k, v in delta.items() if v}
    done = computations(seen, facts["jobs that ran"])
    print(
        f"computed: {done['total']} = {done['named children']} children named by the answers, by their statuses "
        f"{done['by answer']} ({len(seen.computed_sync)} distinct synchronous answers computed now, "
        f"{seen.computed_answers} such answers) + {facts['jobs that ran']} runs of jobs {facts['job runs']} "
        f"- {done['handed-off runs']} of them a handed-off request's child; {len(seen.jobs)} jobs seen, "
        f"at the end {facts['job states']}"
    )
    started = delta.get("request", 0) + delta.get("job", 0)
    same = started == done["total"]
    print(
        f"children started (request + job) {started} {'=' if same else '!='} {done['total']} computed; "
        f"answers computed twice: {len(done['computed twice'])}"
    )
    for what in done["computed twice"][:3]:
        print(f"  computed twice: {what[:160]}")
    print(
        f"server's children: {facts['sampled pids']} distinct pids in {facts['samples']} samples "
        f"({facts['alive at start']} alive at the start, at most {facts['most at once']} at once); "
        f"orbeq_children_total during the run: {delta} (sum {sum(delta.values())})"
    )
    for line in facts["failed jobs"]:
        print(f"  failed job: {line}")
    print(f"unexpected answers or failed requests: {seen.unexpected}")
    for line in seen.errors:
        print(f"  e.g. {line}")
    return 1 if server_errors or seen.unexpected or not same else 0


def report(tally: Tally, elapsed: float, clients: int, before: int | None, after: int | None) -> int:
    everything = [s for values in tally.latencies.values() for s in values]
    cheap = [s for name, values in tally.latencies.items() if not name.startswith("hostile") for s in values]
    errors = sum(tally.errors.values())
    mib = lambda b: "n/a" if b is None else f"{b / 2**20:.1f} MiB"  # noqa: E731
    print(f"clients: {clients}, duration: {elapsed:.1f} s, requests: {len(everything)}")
    print(f"requests per second: {len(everything) / elapsed:.1f}")
    print(
        f"latency p50: {1000 * percentile(everything, 0.50):.1f} ms, p99: {1000 * percentile(everything, 0.99):.1f} ms"
    )
    print(
        f"cheap requests (all but the hostile): n={len(cheap)}, p50: {1000 * percentile(cheap, 0.50):.1f} ms, "
        f"p99: {1000 * percentile(cheap, 0.99):.1f} ms"
    )
    for name, values in sorted(tally.latencies.items()):
        print(
            f"  {name:32s} n={len(values):6d}  p50={1000 * percentile(values, 0.5):7.1f} ms  "
            f"p99={1000 * percentile(values, 0.99):7.1f} ms  errors={tally.errors.get(name, 0)}"
        )
    print(f"errors: {errors}")
    for example in tally.examples:
        print(f"  e.g. {example}")
    print(f"server memory (RSS) before: {mib(before)}, after: {mib(after)}")
    return 1 if errors else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--url", help="a running server on loopback (default: start one)")
    parser.add_argument("--pid", type=int, help="its process id, for the memory figures")
    parser.add_argument("--clients", type=int, default=50)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--hostile", type=int, default=0, help="further clients sending the hostile mix")
    parser.add_argument("--mix", choices=["default", "hostile"], default="default", help="hostile: see above")
    parser.add_argument(
        "--share", type=float, default=0.5, help="--mix hostile: the share of hostile requests"
    )
    args = parser.parse_args(argv)
    if not (1 <= args.clients <= 500 and 0 < args.duration <= 600 and 0 <= args.hostile <= 50):
        parser.error("--clients must be 1..500, --hostile 0..50 and --duration 0..600 s")
    proc = None
    folder = tempfile.TemporaryDirectory(prefix="orbeq-load-")
    try:
        if args.url:
            loopback_only(args.url)
            url, pid = args.url.rstrip("/"), args.pid
        else:
            proc, url = start_server(Path(folder.name) / "jobs.sqlite3", Path(folder.name) / "server.log")
            pid = proc.pid
        before = rss_bytes(pid)
        if args.mix == "hostile":
            seen, facts = asyncio.run(
                run_hostile(url, pid, args.clients, args.duration, args.seed, args.share)
            )
            print(
                f"server memory (RSS) before: {before and before / 2**20:.1f} MiB, after: {(rss_bytes(pid) or 0) / 2**20:.1f} MiB"
            )
            return report_hostile(seen, facts, args.clients)
        tally, elapsed, _ = asyncio.run(run(url, args.clients, args.duration, args.seed, args.hostile))
        after = rss_bytes(pid)
        return report(tally, elapsed, args.clients, before, after)
    finally:
        if proc is not None:
            stop_server(proc)
        folder.cleanup()


if __name__ == "__main__":
    sys.exit(main())

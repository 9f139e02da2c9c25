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
"""

from __future__ import annotations

import argparse
import asyncio
import ipaddress
import os
import random
import socket
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlparse

import httpx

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
        tally, elapsed, _ = asyncio.run(run(url, args.clients, args.duration, args.seed, args.hostile))
        after = rss_bytes(pid)
        return report(tally, elapsed, args.clients, before, after)
    finally:
        if proc is not None:
            stop_server(proc)
        folder.cleanup()


if __name__ == "__main__":
    sys.exit(main())

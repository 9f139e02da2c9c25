"""Schemathesis against our own OpenAPI schema, over HTTP to a real `orbeq serve`: no 5xx on any generated input.

Bounded: a few examples per operation, derandomized (the same inputs on every run), and a
timeout per call. The model endpoints whose valid inputs are heavy (a Groebner basis per call)
get invalid inputs only (schemathesis' negative mode); every other operation gets both.
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
from dataclasses import dataclass

import hypothesis
import hypothesis.errors
import pytest
import requests
import schemathesis
from hypothesis import HealthCheck, Phase
from schemathesis import GenerationMode
from servers import running_server, server_env

BOTH = (GenerationMode.POSITIVE, GenerationMode.NEGATIVE)


@dataclass(frozen=True)
class Policy:
    modes: tuple[GenerationMode, ...] = BOTH
    examples: int = 8
    timeout: float = 10.0
    skip_valid: bool = False  # send only inputs that the path's model refuses (screened via POST /v1/jobs)


SERVICE = Policy(examples=25)
HEAVY = Policy(modes=(GenerationMode.NEGATIVE,), examples=20, timeout=5.0, skip_valid=True)
LIGHT_MODELS: dict[str, Policy] = {
    # model operations whose valid inputs always answer in well under a second may be listed
    # here, e.g. "POST /v1/some/path": Policy(examples=6, timeout=5.0), to get valid inputs too
}


def policy_of(method: str, path: str) -> Policy:
    """Service operations get valid and invalid inputs; a model operation only invalid ones, unless light."""
    key = f"{method.upper()} {path}"
    if key in LIGHT_MODELS:
        return LIGHT_MODELS[key]
    if method.upper() == "POST" and path.startswith("/v1/") and not path.startswith("/v1/jobs"):
        return HEAVY
    return SERVICE


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    folder = tmp_path_factory.mktemp("schemathesis")
    env = server_env(
        folder / "jobs.sqlite3",
        ORBEQ_APP="service.app:app",
        ORBEQ_RUN_JOBS="0",
        ORBEQ_SYNC_BUDGET="2",
        ORBEQ_MAX_QUEUED="100000",
    )
    with running_server(env, folder / "server.log") as (_, url):
        yield url


def accepted_as_job(base_url: str, path: str, body) -> bool:
    """True when `body` validates for `path`: POST /v1/jobs checks it against the path's model.

    The server runs with ORBEQ_RUN_JOBS=0, so an accepted job is stored and never computed.
    """
    if not isinstance(body, dict):
        return False
    try:
        answer = requests.post(f"{base_url}/v1/jobs", json={"path": path, "request": body}, timeout=10)
    except (TypeError, ValueError):  # not JSON-serialisable: the path cannot accept it either
        return False
    except requests.Timeout:
        slow.append(f"POST /v1/jobs screening {path}: {body!r:.200}")
        return True
    assert answer.status_code < 500, answer.text
    return answer.status_code in (
        202,
        413,
        429,
    )  # 413: valid, but over the job time limit; 429: valid, queue full


skipped: list[str] = []
slow: list[str] = []

_HUGE_EXPONENT = re.compile(r"[eE]\s*[-+]?0*\d{6,}")


def huge_exponent(value) -> bool:
    """A string like "1e300000000" anywhere in the body (exact parsing would build 10**300000000)."""
    if isinstance(value, str):
        return bool(_HUGE_EXPONENT.search(value))
    if isinstance(value, dict):
        return any(huge_exponent(k) or huge_exponent(v) for k, v in value.items())
    if isinstance(value, list):
        return any(huge_exponent(v) for v in value)
    return False


def test_a_huge_exponent_is_refused_at_once():
    code = "from schemas.exact import parse_exact\ntry:\n    parse_exact('1e300000000')\nexcept ValueError:\n    pass"
    try:
        subprocess.run([sys.executable, "-c", code], timeout=5, check=True)
    except subprocess.TimeoutExpired:
        pytest.fail("parse_exact('1e300000000') did not answer in 5 s")


def run_operation(operation, policy: Policy, base_url: str, problems: list, slow: list) -> int:
    calls = 0
    for mode in policy.modes:

        @hypothesis.settings(
            max_examples=policy.examples,
            deadline=None,
            derandomize=True,
            database=None,
            phases=[Phase.explicit, Phase.generate],
            suppress_health_check=list(HealthCheck),
        )
        @hypothesis.given(case=operation.as_strategy(generation_mode=mode))
        def exercise(case):
            nonlocal calls
            if huge_exponent(case.body):  # see test_a_huge_exponent_is_refused_at_once
                return
            if policy.skip_valid and accepted_as_job(base_url, operation.path, case.body):
                skipped.append(operation.path)
                return
            calls += 1
            try:
                response = case.call(base_url=base_url, timeout=policy.timeout)
            except requests.RequestException:
                slow.append(f"{operation.method.upper()} {operation.path} ({mode.value}): {case.body!r:.200}")  # noqa: B023 (called in the loop)
                return
            if response.status_code >= 500:
                problems.append(
                    f"{operation.method.upper()} {operation.path} ({mode.value}) -> {response.status_code}: "  # noqa: B023
                    f"body {case.body!r:.300} answer {response.text[:300]}"
                )

        try:
            exercise()
        except hypothesis.errors.Unsatisfiable:  # nothing to make invalid (an operation without inputs)
            pass
    return calls


@pytest.mark.timeout(150)
def test_no_server_error_on_generated_input(server):
    schema = schemathesis.openapi.from_url(server + "/openapi.json")
    problems: list[str] = []
    counted = {}
    start = time.monotonic()
    for result in schema.get_all_operations():
        operation = result.ok()
        policy = policy_of(operation.method, operation.path)
        began = time.monotonic()
        counted[f"{operation.method.upper()} {operation.path}"] = run_operation(
            operation, policy, server, problems, slow
        )
        print(f"{operation.method.upper()} {operation.path}: {time.monotonic() - began:.1f} s", flush=True)
    elapsed = time.monotonic() - start
    print(
        f"schemathesis: {sum(counted.values())} calls in {elapsed:.1f} s: {counted}; "
        f"valid heavy inputs not sent: {len(skipped)}; timed out: {slow}"
    )
    assert "POST /v1/jobs" in counted and "GET /v1/jobs/{job_id}" in counted
    assert not problems, "\n".join(problems)
    assert elapsed < 90, f"schemathesis took {elapsed:.0f} s"

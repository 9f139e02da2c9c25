"""A Python client of the orbeq service: any endpoint in one call, long work through jobs without asking.

A design tool needs five lines:

    from orbeq.client import Client, body
    orbeq = Client("http://127.0.0.1:8000")
    answer = orbeq.two_body_equilibria(body(100, 30, 40, 50, hinge=1), body(10, 2, 12, 13, hinge=-2))
    stable = [e for e in answer["equilibria"] if e["stability"]["verdict"] == "stable"]
    print(answer["count"], "equilibria,", len(stable), "stable; the first:", stable[0]["angles"])

(a 100 kg satellite, moments 30, 40, 50 kg m^2, and a 10 kg stabiliser hinged 1 m and 2 m from their centres on
their x axes; `body(mass, A, B, C, hinge)`; any number may be an int, a `Fraction` or a string such as "3/10").

`Client.post(path, body)` returns the parsed answer of any POST endpoint (a dict for JSON, `str` for SVG and CSV,
`bytes` for PNG). When the service answers 413 naming /v1/jobs (the request is over the synchronous budget), the
client submits it to POST /v1/jobs and waits for it (GET /v1/jobs/{id}); when it answers 202 with a `Location`
header, the client follows that job the same way. While waiting it draws a progress bar (tqdm) on standard error
if that is a terminal, unless `progress=False`. 429 and 503 answers are retried after their Retry-After.

The typed helpers (`two_body_equilibria`, `chain_equilibria`, `atlas`, the figures, ...) take every field of their
endpoint's request as an argument (`select`, `feasible_only`, `which`, `margins`, ...); an argument left None is
not sent, so the service's default applies. `body`, `chain_body`, `middle_body`, `box`, `cylinder` and `sweep`
build the nested parts, e.g. `body(100, 30, 40, 50, hinge=1, shape=box(2, 1, 1))`.

Exact rationals in and out: a `Fraction` anywhere in a body is sent as the string "p/q" (the service reads it
exactly); `fraction()` turns the exact strings of an answer ("3/10", "-2") back into `Fraction`s. Errors raise
`OrbeqError` (with `status` and the server's `message`), `JobFailed` or `JobCancelled`.
"""

from __future__ import annotations

import base64
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction
from typing import Any
from urllib.parse import urljoin

import httpx

JOBS_PATH = "/v1/jobs"
FINAL_STATES = ("done", "failed", "cancelled")


class OrbeqError(Exception):
    """The service refused or failed a request: its HTTP `status`, its `message` and the whole answer `body`."""

    def __init__(self, status: int | None, message: str, body: Any = None):
        super().__init__(f"{status}: {message}" if status is not None else message)
        self.status = status
        self.message = message
        self.body = body


class JobFailed(OrbeqError):
    """A job ended `failed`: `status` is the status code its path answered (None if it never answered)."""

    def __init__(self, job: dict):
        status = job.get("status_code")
        super().__init__(status, f"job {job.get('id')} failed: {_message(job.get('error'))}", job)
        self.job = job


class JobCancelled(OrbeqError):
    """A job ended `cancelled` (by `Client.cancel` or by anyone who knows its id)."""

    def __init__(self, job: dict):
        super().__init__(None, f"job {job.get('id')} was cancelled: {_message(job.get('error'))}", job)
        self.job = job


class JobTimeout(OrbeqError):
    """The job did not finish within the client's `timeout`; it keeps running on the server (`job` is its last state)."""

    def __init__(self, job: dict, seconds: float):
        super().__init__(
            None, f"job {job.get('id')} not finished after {seconds:g} s (state {job.get('state')})", job
        )
        self.job = job


def _message(payload: Any) -> str:
    """The human part of an error answer: `detail` (a string, or the messages of a 422 list), else the text."""
    if isinstance(payload, Mapping):
        if isinstance(payload.get("message"), str):
            return payload["message"]
        detail = payload.get("detail")
        if isinstance(detail, str):
            return detail
        if isinstance(detail, list):
            parts = []
            for item in detail:
                if isinstance(item, Mapping):
                    where = ".".join(str(p) for p in item.get("loc", ()) if p != "body")
                    parts.append(f"{where}: {item.get('msg')}" if where else str(item.get("msg")))
                else:
                    parts.append(str(item))
            return "; ".join(parts)
        if detail is not None:
            return str(detail)
    return str(payload)


def exact(value: Any) -> Any:
    """A body as the service reads it exactly: every `Fraction` (and `Decimal`) becomes its string, "p/q" or "d.dd"."""
    if isinstance(value, Fraction):
        return str(value)
    if isinstance(value, Decimal):
        return str(value)
    if isinstance(value, Mapping):
        return {str(k): exact(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [exact(v) for v in value]
    return value


def fraction(value: Any) -> Any:
    """The exact strings of an answer as `Fraction`s: "3/10" -> Fraction(3, 10); lists and dicts item by item.

    None stays None (an undefined m_i); a string that is not a rational (e.g. a square root) raises ValueError.
    """
    if value is None or isinstance(value, Fraction):
        return value
    if isinstance(value, str):
        return Fraction(value.strip())
    if isinstance(value, bool):
        raise ValueError("a boolean is not a rational")
    if isinstance(value, int):
        return Fraction(value)
    if isinstance(value, Mapping):
        return {k: fraction(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [fraction(v) for v in value]
    raise ValueError(f"not an exact rational: {value!r}")


def _payload(response: httpx.Response) -> Any:
    try:
        return response.json()
    except ValueError:
        return {"detail": response.text[:500]}


def _decoded(response: httpx.Response) -> Any:
    """A 2xx answer as Python: JSON parsed, SVG/CSV/other text as `str`, PNG and other bytes as `bytes`."""
    media = response.headers.get("content-type", "").split(";")[0].strip().lower()
    if media.endswith("json"):
        return response.json()
    if media.startswith("text/") or media.endswith("+xml") or media.endswith("/xml"):
        return response.text
    return response.content


def _job_result(result: Any) -> Any:
    """A job's `result` as `post` returns the synchronous answer: non-JSON answers come as {media_type, text|base64}."""
    if (
        isinstance(result, Mapping)
        and "media_type" in result
        and result.keys() <= {"media_type", "text", "base64"}
    ):
        if "base64" in result:
            return base64.b64decode(result["base64"])
        return result.get("text", "")
    return result


def _asks_for_a_job(payload: Any) -> bool:
    """A 413 that names /v1/jobs (over the budget, past the synchronous limit, memory): the work fits a job."""
    return isinstance(payload, Mapping) and payload.get("use") == JOBS_PATH


@dataclass
class Client:
    """The service at `base_url`. `progress`: True, False, or None (a bar only when stderr is a terminal).

    `timeout`: seconds to wait for a job at most; `poll`: seconds between job polls; `http_timeout`: seconds for
    one HTTP exchange (a synchronous answer is limited by the server, at most about a minute by default).
    """

    base_url: str = "http://127.0.0.1:8000"
    progress: bool | None = None
    timeout: float = 3600.0
    poll: float = 0.25
    http_timeout: float = 300.0
    retries: int = 5

    def __post_init__(self) -> None:
        self.base_url = self.base_url.rstrip("/")
        self._http = httpx.Client(
            base_url=self.base_url, timeout=httpx.Timeout(self.http_timeout, connect=10.0)
        )

    # --- any endpoint ---------------------------------------------------------------------------------------

    def post(self, path: str, body: Mapping[str, Any] | None = None, *, progress: bool | None = None) -> Any:
        """POST `body` to `path` and return the answer; 413 -> a job, 202 + Location -> that job, waited for."""
        request = exact(body or {})
        response = self._send("POST", path, json=request)
        if response.status_code == 202 and response.headers.get("location") and path != JOBS_PATH:
            return self.wait(response.headers["location"], progress=progress)
        if response.status_code == 413 and path != JOBS_PATH and _asks_for_a_job(_payload(response)):
            job = self.submit(path, request)
            return self.wait(job["id"], progress=progress)
        if response.is_success:
            return _decoded(response)
        raise self._error(response)

    def get(self, path: str) -> Any:
        """GET `path` (e.g. /healthz) and return the parsed answer."""
        response = self._send("GET", path)
        if response.is_success:
            return _decoded(response)
        raise self._error(response)

    # --- jobs -----------------------------------------------------------------------------------------------

    def submit(self, path: str, body: Mapping[str, Any]) -> dict:
        """Submit `body` for `path` as a job and return its state (`id`, `state`, `progress`); does not wait."""
        response = self._send("POST", JOBS_PATH, json={"path": path, "request": exact(body)})
        if response.status_code != 202:
            raise self._error(response)
        return response.json()

    def job(self, job: str) -> dict:
        """The state of a job: its id, or its URL (absolute, or a path such as /v1/jobs/{id})."""
        response = self._send("GET", self._job_url(job))
        if response.status_code != 200:
            raise self._error(response)
        return response.json()

    def cancel(self, job: str) -> dict:
        """Cancel a job (id or URL); returns its state. A job already finished raises OrbeqError 409."""
        url = self._job_url(job)
        response = self._send("POST", url.rstrip("/") + "/cancel")
        if response.status_code != 200:
            raise self._error(response)
        return response.json()

    def wait(self, job: str, *, progress: bool | None = None, timeout: float | None = None) -> Any:
        """Poll a job until it is final and return its result, with a progress bar; failed or cancelled raise."""
        limit = self.timeout if timeout is None else timeout
        deadline = time.monotonic() + limit
        state = self.job(job)
        bar = self._bar(state, progress)
        try:
            while state.get("state") not in FINAL_STATES:
                if time.monotonic() >= deadline:
                    raise JobTimeout(state, limit)
                time.sleep(self.poll)
                state = self.job(job)
                if bar is not None:
                    bar.n = float(state.get("progress") or 0)
                    bar.set_postfix_str(str(state.get("state", "")))
                    bar.refresh()
        finally:
            if bar is not None:
                bar.close()
        if state["state"] == "done":
            return _job_result(state.get("result"))
        if state["state"] == "cancelled":
            raise JobCancelled(state)
        raise JobFailed(state)

    # --- typed helpers, one per endpoint ----------------------------------------------------------------------
    # Every field of each endpoint's request model is an argument; an argument left None is not sent (the
    # service's default applies). `tests/service/test_client.py` checks the bodies against the request models.

    def rigid_body_equilibria(self, A: Any, B: Any, C: Any, *, select: str | None = None) -> dict:
        """POST /v1/rigid-body/equilibria: the 24 equilibria of one body with principal moments A, B, C (kg m^2).

        `select`: "all" (default), "stable" or "not-unstable" (only the list shrinks; `count` is the whole set's).
        """
        return self.post("/v1/rigid-body/equilibria", _given(inertia={"A": A, "B": B, "C": C}, select=select))

    def two_body_equilibria(
        self,
        body1: Mapping[str, Any] | None = None,
        body2: Mapping[str, Any] | None = None,
        *,
        dimensionless: Mapping[str, Any] | None = None,
        select: str | None = None,
        feasible_only: bool | None = None,
    ) -> dict:
        """POST /v1/two-body/equilibria: physical bodies (`body(mass, A, B, C, hinge, shape=...)`) or seed 001's
        m1, m2, n1, n2 (`dimensionless`). `select` as for every equilibria request; `feasible_only`: list only the
        equilibria where the bodies do not interpenetrate (physical input only)."""
        return self.post(
            "/v1/two-body/equilibria",
            {**_two_body(body1, body2, dimensionless), **_given(select=select, feasible_only=feasible_only)},
        )

    def three_body_planar_equilibria(
        self,
        body1: Mapping[str, Any],
        body2: Mapping[str, Any],
        body3: Mapping[str, Any],
        *,
        select: str | None = None,
    ) -> dict:
        """POST /v1/three-body-planar/equilibria: bodies 1, 2 hung on body 3 (`middle_body(..., hinges=[s1, s2])`)."""
        return self.post(
            "/v1/three-body-planar/equilibria",
            {"body1": dict(body1), "body2": dict(body2), "body3": dict(body3), **_given(select=select)},
        )

    def chain_equilibria(
        self,
        bodies: Sequence[Mapping[str, Any]],
        planar: bool = False,
        *,
        select: str | None = None,
        feasible_only: bool | None = None,
    ) -> dict:
        """POST /v1/chain/equilibria: a chain of 1..6 hinged bodies (`chain_body(mass, inertia=..., prev=..., next=...,
        shape=...)`). Over the synchronous budget (413) it runs as a job, and a solve handed off to a job (202) is
        followed, both waited for with the job's progress on a terminal, as `post` does for every path."""
        return self.post(
            "/v1/chain/equilibria",
            {"bodies": [dict(b) for b in bodies], "planar": planar}
            | _given(select=select, feasible_only=feasible_only),
        )

    def precession_stability(self, alpha: Any, eccentricity: Any, beta: Any = -1) -> dict:
        """POST /v1/cylindrical-precession/stability: seed 002 at alpha = C/A, eccentricity e, beta = r0/omega0."""
        return self.post(
            "/v1/cylindrical-precession/stability",
            {"alpha": alpha, "eccentricity": eccentricity, "beta": beta},
        )

    def precession_chart(
        self,
        *,
        e_min: Any = None,
        e_max: Any = None,
        alpha_min: Any = None,
        alpha_max: Any = None,
        beta: Any = None,
        e_points: int | None = None,
        alpha_points: int | None = None,
        steps: int | None = None,
        format: str | None = None,
        resonance_curves: bool | None = None,
    ) -> Any:
        """POST /v1/cylindrical-precession/chart: the stability chart over e_min..e_max x alpha_min..alpha_max;
        `format` "json" (a dict, default), "svg" (text) or "png" (bytes)."""
        return self.post(
            "/v1/cylindrical-precession/chart",
            _given(
                e_min=e_min,
                e_max=e_max,
                alpha_min=alpha_min,
                alpha_max=alpha_max,
                beta=beta,
                e_points=e_points,
                alpha_points=alpha_points,
                steps=steps,
                format=format,
                resonance_curves=resonance_curves,
            ),
        )

    def atlas(
        self,
        model: str,
        sweep: Sequence[Mapping[str, Any]],
        fixed: Mapping[str, Any] | None = None,
        *,
        base: Mapping[str, Any] | None = None,
        chain: Mapping[str, Any] | None = None,
        coupling_sign: int | None = None,
        refine: int | None = None,
        margins: bool | None = None,
        probe: bool | None = None,
    ) -> dict:
        """POST /v1/atlas: counts over a grid; `sweep` items {name, from, to, steps} (see `sweep()`).

        `base`: a physical two-body request whose fields are swept by path; `chain`: the chain description of a
        "chain" atlas; `margins`: certified margins per point; `refine`, `probe`: how boundaries are found."""
        return self.post(
            "/v1/atlas", _atlas(model, sweep, fixed, base, chain, coupling_sign, refine, margins, probe)
        )

    def atlas_csv(
        self,
        model: str,
        sweep: Sequence[Mapping[str, Any]],
        fixed: Mapping[str, Any] | None = None,
        *,
        base: Mapping[str, Any] | None = None,
        chain: Mapping[str, Any] | None = None,
        coupling_sign: int | None = None,
        refine: int | None = None,
        margins: bool | None = None,
        probe: bool | None = None,
    ) -> str:
        """POST /v1/atlas/csv: the atlas (the arguments of `atlas`) as CSV text."""
        return self.post(
            "/v1/atlas/csv", _atlas(model, sweep, fixed, base, chain, coupling_sign, refine, margins, probe)
        )

    def atlas_figure(
        self,
        model: str,
        sweep: Sequence[Mapping[str, Any]],
        fixed: Mapping[str, Any] | None = None,
        *,
        base: Mapping[str, Any] | None = None,
        chain: Mapping[str, Any] | None = None,
        coupling_sign: int | None = None,
        refine: int | None = None,
        margins: bool | None = None,
        probe: bool | None = None,
        format: str | None = None,
        show: str | None = None,
    ) -> Any:
        """POST /v1/atlas/figure: the heat map, SVG text (or PNG bytes with format="png"); `show`: what the colour
        shows ("count", a verdict, or a margin's name)."""
        return self.post(
            "/v1/atlas/figure",
            _atlas(model, sweep, fixed, base, chain, coupling_sign, refine, margins, probe)
            | _given(format=format, show=show),
        )

    def rigid_body_figure(
        self,
        A: Any,
        B: Any,
        C: Any,
        *,
        select: str | None = None,
        which: str | None = None,
        columns: int | None = None,
        merge: bool | None = None,
        max_panels: int | None = None,
        families: bool | None = None,
    ) -> str:
        """POST /v1/rigid-body/figure: the equilibria drawn (SVG text); `which`: "all" (default), "stable",
        "not-unstable"; `columns`, `merge`, `max_panels`, `families`: the layout."""
        return self.post(
            "/v1/rigid-body/figure",
            _given(inertia={"A": A, "B": B, "C": C}, select=select, which=which)
            | _drawing(columns, merge, max_panels, families),
        )

    def two_body_figure(
        self,
        body1: Mapping[str, Any] | None = None,
        body2: Mapping[str, Any] | None = None,
        *,
        dimensionless: Mapping[str, Any] | None = None,
        select: str | None = None,
        feasible_only: bool | None = None,
        which: str | None = None,
        columns: int | None = None,
        merge: bool | None = None,
        max_panels: int | None = None,
        families: bool | None = None,
    ) -> str:
        """POST /v1/two-body/figure: the two hinged bodies' equilibria drawn (SVG text); `which` defaults to
        "not-unstable"."""
        return self.post(
            "/v1/two-body/figure",
            _two_body(body1, body2, dimensionless)
            | _given(select=select, feasible_only=feasible_only, which=which)
            | _drawing(columns, merge, max_panels, families),
        )

    def three_body_planar_figure(
        self,
        body1: Mapping[str, Any],
        body2: Mapping[str, Any],
        body3: Mapping[str, Any],
        *,
        select: str | None = None,
        columns: int | None = None,
        merge: bool | None = None,
        families: bool | None = None,
    ) -> str:
        """POST /v1/three-body-planar/figure: the chain's planar equilibria drawn (SVG text)."""
        return self.post(
            "/v1/three-body-planar/figure",
            {"body1": dict(body1), "body2": dict(body2), "body3": dict(body3)}
            | _given(select=select, columns=columns, merge=merge, families=families),
        )

    def chain_figure(
        self,
        bodies: Sequence[Mapping[str, Any]],
        planar: bool = False,
        *,
        select: str | None = None,
        feasible_only: bool | None = None,
        which: str | None = None,
        columns: int | None = None,
        merge: bool | None = None,
        max_panels: int | None = None,
        families: bool | None = None,
    ) -> str:
        """POST /v1/chain/figure: the chain's equilibria drawn as hinged boxes (SVG text); 413 and 202 as for
        `chain_equilibria`."""
        return self.post(
            "/v1/chain/figure",
            {"bodies": [dict(b) for b in bodies], "planar": planar}
            | _given(select=select, feasible_only=feasible_only, which=which)
            | _drawing(columns, merge, max_panels, families),
        )

    # --- plumbing -------------------------------------------------------------------------------------------

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _job_url(self, job: str) -> str:
        if "/" not in job:
            return f"{JOBS_PATH}/{job}"
        return urljoin(self.base_url + "/", job)

    def _send(self, method: str, url: str, **kwargs: Any) -> httpx.Response:
        """One exchange; 429 and 503 (queue full, store locked) are tried again after Retry-After, `retries` times."""
        for attempt in range(self.retries + 1):
            try:
                response = self._http.request(method, url, **kwargs)
            except httpx.HTTPError as exc:
                raise OrbeqError(None, f"cannot reach {self.base_url}: {exc}") from exc
            if response.status_code not in (429, 503) or attempt == self.retries:
                return response
            time.sleep(_retry_after(response))
        raise AssertionError("unreachable")

    def _error(self, response: httpx.Response) -> OrbeqError:
        payload = _payload(response)
        return OrbeqError(response.status_code, _message(payload), payload)

    def _bar(self, state: dict, progress: bool | None):
        wanted = self.progress if progress is None else progress
        if wanted is None:
            wanted = hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
        if not wanted:
            return None
        from tqdm import tqdm

        return tqdm(
            total=100,
            initial=float(state.get("progress") or 0),
            desc=f"job {str(state.get('id', ''))[:8]}",
            unit="%",
            file=sys.stderr,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| {postfix} [{elapsed}]",
            postfix=str(state.get("state", "")),
        )


def _retry_after(response: httpx.Response) -> float:
    try:
        return min(max(float(response.headers.get("retry-after", "1")), 0.1), 30.0)
    except ValueError:
        return 1.0


def body(mass: Any, A: Any, B: Any, C: Any, hinge: Any, *, shape: Mapping[str, Any] | None = None) -> dict:
    """A hinged body of the two-body and three-body models: mass (kg), moments (kg m^2), hinge at (hinge, 0, 0) m.

    `shape` (two-body only): its outer shape for the feasibility test, `box(a, b, c)` or `cylinder(r, l, axis)`;
    without one the body's equivalent box is used."""
    return {"mass": mass, "inertia": {"A": A, "B": B, "C": C}, "hinge": hinge} | _given(
        shape=None if shape is None else dict(shape)
    )


def middle_body(mass: Any, A: Any, B: Any, C: Any, hinges: Sequence[Any]) -> dict:
    """Body 3 of /v1/three-body-planar: mass (kg), moments (kg m^2), hinges [s1, s2] on its x axis (m)."""
    s1, s2 = hinges
    return {"mass": mass, "inertia": {"A": A, "B": B, "C": C}, "hinges": [s1, s2]}


def chain_body(
    mass: Any,
    *,
    inertia: Sequence[Any] | Mapping[str, Any] | None = None,
    inertia_tensor: Sequence[Sequence[Any]] | None = None,
    prev: Sequence[Any] | None = None,
    next: Sequence[Any] | None = None,
    shape: Mapping[str, Any] | None = None,
) -> dict:
    """A body of /v1/chain: mass (kg); principal moments `inertia` (A, B, C) or a full `inertia_tensor` (3x3),
    kg m^2; hinge points `prev` (shared with the body before) and `next` (with the body after), m, from its centre
    in its own axes; `shape` its outer shape (`box`, `cylinder`) for the feasibility test."""
    if isinstance(inertia, Mapping):
        moments: dict | None = dict(inertia)
    elif inertia is not None:
        A, B, C = inertia
        moments = {"A": A, "B": B, "C": C}
    else:
        moments = None
    return {"mass": mass} | _given(
        inertia=moments,
        inertia_tensor=None if inertia_tensor is None else [list(row) for row in inertia_tensor],
        prev=None if prev is None else list(prev),
        next=None if next is None else list(next),
        shape=None if shape is None else dict(shape),
    )


def box(a: Any, b: Any, c: Any) -> dict:
    """An outer shape: a box with sides a, b, c (m) along the body's x, y, z axes, centred on its centre of mass."""
    return {"box": [a, b, c]}


def cylinder(radius: Any, length: Any, axis: str = "x") -> dict:
    """An outer shape: a cylinder of `radius` and `length` (m) along the body axis `axis` ("x", "y" or "z")."""
    return {"cylinder": {"radius": radius, "length": length, "axis": axis}}


def sweep(name: str, start: Any, stop: Any, steps: int) -> dict:
    """One swept parameter of an atlas: `steps` values from `start` to `stop`, both included."""
    return {"name": name, "from": start, "to": stop, "steps": steps}


def _given(**fields: Any) -> dict:
    """The fields that were given: None means "not sent", so the service's default applies."""
    return {k: v for k, v in fields.items() if v is not None}


def _drawing(columns: Any, merge: Any, max_panels: Any, families: Any) -> dict:
    return _given(columns=columns, merge=merge, max_panels=max_panels, families=families)


def _atlas(model, sweep, fixed, base, chain, coupling_sign, refine, margins, probe) -> dict:
    return {"model": model, "fixed": dict(fixed or {}), "sweep": [dict(s) for s in sweep]} | _given(
        base=None if base is None else dict(base),
        chain=None if chain is None else dict(chain),
        coupling_sign=coupling_sign,
        refine=refine,
        margins=margins,
        probe=probe,
    )


def _two_body(body1, body2, dimensionless) -> dict:
    if dimensionless is not None:
        if body1 is not None or body2 is not None:
            raise ValueError("give body1 and body2, or dimensionless, not both")
        return {"dimensionless": dict(dimensionless)}
    if body1 is None or body2 is None:
        raise ValueError("give body1 and body2, or dimensionless")
    return {"body1": dict(body1), "body2": dict(body2)}

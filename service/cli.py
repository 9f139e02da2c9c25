"""The `orbeq` command line.

    orbeq call PATH FILE            POST the JSON in FILE (- for stdin) to PATH of the application, in process
                                    (a model's equilibria: its pipeline alone, no budget, a progress bar)
    orbeq serve --host H --port P   start the HTTP server (settings from ORBEQ_* variables, see service.settings)
    orbeq job submit PATH FILE      submit a job to a running server, print its id (--wait: wait and print the result)
    orbeq job status ID             print the job's state, progress and result
    orbeq job wait ID               wait for the job with a progress bar, print the result
    orbeq job cancel ID             cancel the job (a running one stops at its next progress report)

`job` commands talk to the server at --url (default $ORBEQ_URL or http://127.0.0.1:8000).
Exit status: 0 on success (2xx, job done, job cancelled by `cancel`), 1 otherwise.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import sys
import time
from typing import Any, TextIO

DEFAULT_URL = "http://127.0.0.1:8000"


def _read_body(source: str) -> object:
    text = sys.stdin.read() if source == "-" else open(source, encoding="utf-8").read()
    return json.loads(text)


def _print_json(payload: Any, out: TextIO) -> None:
    json.dump(payload, out, indent=2)
    out.write("\n")


def _payload(response) -> Any:
    try:
        return response.json()
    except ValueError:
        return {"detail": response.text}


def call(path: str, source: str, out: TextIO | None = None) -> int:
    """POST the JSON in `source` to `path` of the same application the server runs; 0 on 2xx.

    A model's equilibria (service.pipelines) are answered by its pipeline alone, the one the route runs, without
    the web stack: no synchronous budget (the work is the caller's own), a progress bar on a terminal, nothing
    stored. A body the request model refuses, and every other path, go through the application itself (its
    422, its stored answers). Jobs submitted this way are stored (ORBEQ_DB) and left to a running server.
    """
    out = out or sys.stdout
    try:
        body = _read_body(source)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        _print_json({"detail": f"cannot read request body: {exc}"}, out)
        return 1
    text = _pipeline_answer(path, body)
    if text is not None:
        _print_json_text(text, out)
        return 0
    from fastapi.testclient import TestClient

    from service.app import create_app
    from service.settings import Settings

    app = create_app(Settings.from_env().with_(run_jobs=False))
    with TestClient(app, raise_server_exceptions=False) as client:
        response = client.post(path, json=body)
    _print_answer(response, out)
    return 0 if 200 <= response.status_code < 300 else 1


def _pipeline_answer(path: str, body: object) -> str | None:
    """The JSON answer of the path's pipeline (service.pipelines), or None: no pipeline, or a body it refuses."""
    import math

    from pydantic import ValidationError

    from service.pipelines import pipeline

    found = pipeline(path)
    if found is None:
        return None
    try:
        req = found.Request.model_validate(body)
    except ValidationError:
        return None
    from service.budget import Budget
    from service.progress import reporting_to

    with _progress_bar() as report, reporting_to(report):
        answer = found.answer(req, Budget(math.inf))
    return answer.model_dump_json()


def _progress_bar():
    """A context giving a progress callback: a bar on a terminal's stderr, else nothing drawn."""
    from contextlib import contextmanager, nullcontext

    if not sys.stderr.isatty():
        return nullcontext(lambda fraction: None)

    @contextmanager
    def bar():
        from tqdm import tqdm

        with tqdm(total=100, unit="%", file=sys.stderr, leave=False) as t:
            yield lambda fraction: t.update(max(0, round(100 * fraction) - t.n))

    return bar()


def _print_json_text(text: str, out: TextIO) -> None:
    """A JSON text as it is (indenting 480 equilibria in Python costs ~1 s), indented on a terminal."""
    if hasattr(out, "isatty") and out.isatty():
        try:
            _print_json(json.loads(text), out)
        except ValueError:
            _print_json({"detail": text}, out)
    else:
        out.write(text)
        out.write("\n")


def _print_answer(response, out: TextIO) -> None:
    """JSON answers as JSON; SVG, CSV and other text as it is; PNG and other bytes raw (redirect to a file)."""
    media = response.headers.get("content-type", "")
    if "json" in media:
        _print_json_text(response.text, out)
    elif not media:
        _print_json(_payload(response), out)
    elif media.startswith("text/") or "svg" in media or "xml" in media:
        out.write(response.text)
    else:
        out.flush()
        getattr(out, "buffer", sys.stdout.buffer).write(response.content)


def serve(host: str, port: int) -> int:
    """Run the HTTP server on the application named by ORBEQ_APP (default service.app:app)."""
    import uvicorn

    from service.jobs import load_app
    from service.settings import Settings

    uvicorn.run(load_app(Settings.from_env().app_ref), host=host, port=port, log_level="info")
    return 0


# --- jobs over HTTP -------------------------------------------------------------------------


def _client(url: str):
    import httpx

    return httpx.Client(base_url=url, timeout=httpx.Timeout(30.0, connect=5.0))


def job_submit(url: str, path: str, source: str, wait: bool, timeout: float, out: TextIO, err: TextIO) -> int:
    import httpx

    try:
        body = _read_body(source)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        _print_json({"detail": f"cannot read request body: {exc}"}, out)
        return 1
    try:
        with _client(url) as client:
            response = client.post("/v1/jobs", json={"path": path, "request": body})
    except httpx.HTTPError as exc:
        _print_json({"detail": f"cannot reach {url}: {exc}"}, out)
        return 1
    payload = _payload(response)
    if response.status_code != 202:
        _print_json(payload, out)
        return 1
    if wait:
        return job_wait(url, payload["id"], timeout, out, err)
    _print_json(payload, out)
    return 0


def job_status(url: str, job_id: str, out: TextIO) -> int:
    import httpx

    try:
        with _client(url) as client:
            response = client.get(f"/v1/jobs/{job_id}")
    except httpx.HTTPError as exc:
        _print_json({"detail": f"cannot reach {url}: {exc}"}, out)
        return 1
    payload = _payload(response)
    _print_json(payload, out)
    ok = isinstance(payload, dict) and payload.get("state") not in ("failed", "cancelled")
    return 0 if response.status_code == 200 and ok else 1


def job_cancel(url: str, job_id: str, out: TextIO) -> int:
    """Cancel the job; prints its state (0), or why not: unknown (404), already finished (409) (1)."""
    import httpx

    try:
        with _client(url) as client:
            response = client.post(f"/v1/jobs/{job_id}/cancel")
    except httpx.HTTPError as exc:
        _print_json({"detail": f"cannot reach {url}: {exc}"}, out)
        return 1
    _print_json(_payload(response), out)
    return 0 if response.status_code == 200 else 1


def job_wait(url: str, job_id: str, timeout: float, out: TextIO, err: TextIO, poll: float = 0.25) -> int:
    """Poll the job until it is done or failed, or `timeout` seconds pass; a tqdm bar on `err`."""
    import httpx
    from tqdm import tqdm

    deadline = time.monotonic() + timeout
    payload: Any = {"detail": "no answer"}
    with (
        _client(url) as client,
        tqdm(
            total=100,
            desc=f"job {job_id[:8]}",
            unit="%",
            file=err,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| {postfix}",
        ) as bar,
    ):
        while True:
            try:
                response = client.get(f"/v1/jobs/{job_id}")
                payload = _payload(response)
            except httpx.HTTPError as exc:  # the server may be restarting: keep waiting
                payload = {"detail": f"cannot reach {url}: {exc}"}
                response = None
            if response is not None and response.status_code == 404:
                _print_json(payload, out)
                return 1
            if response is not None and response.status_code == 200:
                bar.n = float(payload.get("progress", 0))
                bar.set_postfix_str(payload.get("state", ""))
                bar.refresh()
                if payload.get("state") in ("done", "failed", "cancelled"):
                    break
            if time.monotonic() >= deadline:
                bar.close()
                _print_json(
                    {"detail": f"job {job_id} not finished after {timeout:g} s", "last": payload}, out
                )
                return 1
            time.sleep(poll)
    if payload.get("state") == "done":
        _print_json(payload.get("result"), out)
        return 0
    _print_json(payload, out)
    return 1


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="orbeq", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p_call = sub.add_parser("call", help="POST a JSON file to a path of the application, print the answer")
    p_call.add_argument("path")
    p_call.add_argument("file", help="JSON request body, '-' for standard input")
    p_serve = sub.add_parser("serve", help="start the HTTP server")
    p_serve.add_argument("--host", default="127.0.0.1")
    p_serve.add_argument("--port", type=int, default=8000)
    p_job = sub.add_parser("job", help="submit and follow jobs on a running server")
    p_job.add_argument(
        "--url", default=os.environ.get("ORBEQ_URL", DEFAULT_URL), help="server (default %(default)s)"
    )
    job_sub = p_job.add_subparsers(dest="job_command", required=True)
    p_submit = job_sub.add_parser("submit", help="submit PATH with the JSON in FILE, print the job")
    p_submit.add_argument("path")
    p_submit.add_argument("file", help="JSON request body, '-' for standard input")
    p_submit.add_argument("--wait", action="store_true", help="wait with a progress bar and print the result")
    p_submit.add_argument("--timeout", type=float, default=3600.0, help="seconds to wait at most")
    p_status = job_sub.add_parser("status", help="print a job's state, progress and result")
    p_status.add_argument("id")
    p_wait = job_sub.add_parser("wait", help="wait for a job with a progress bar, print its result")
    p_wait.add_argument("id")
    p_wait.add_argument("--timeout", type=float, default=3600.0, help="seconds to wait at most")
    p_cancel = job_sub.add_parser("cancel", help="cancel a job: a queued one never runs, a running one stops")
    p_cancel.add_argument("id")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "call":
        # one request and the process ends: Python's cycle collector would only walk what the imports and the answer
        # allocate (about 0.1 s of imports and 5 % of a two-body answer), and there is no garbage cycle to reclaim
        gc.disable()
        return call(args.path, args.file)
    if args.command == "serve":
        return serve(args.host, args.port)
    if args.job_command == "submit":
        return job_submit(args.url, args.path, args.file, args.wait, args.timeout, sys.stdout, sys.stderr)
    if args.job_command == "status":
        return job_status(args.url, args.id, sys.stdout)
    if args.job_command == "cancel":
        return job_cancel(args.url, args.id, sys.stdout)
    return job_wait(args.url, args.id, args.timeout, sys.stdout, sys.stderr)


if __name__ == "__main__":
    sys.exit(main())

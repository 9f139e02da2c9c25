"""The `orbeq` command line.

    orbeq call PATH FILE            POST the JSON in FILE (- for stdin) to PATH of the application, in process
                                    (a model's equilibria: its pipeline alone, no budget, a progress bar)
    orbeq serve --host H --port P   start the HTTP server (settings from ORBEQ_* variables, see service.settings)
    orbeq job submit PATH FILE      submit a job to a running server, print its id (--wait: wait and print the result)
    orbeq job status ID             print the job's state, progress and result
    orbeq job wait ID               wait for the job with a progress bar, print the result
    orbeq job cancel ID             cancel the job (a running one stops at its next progress report)

`job` commands talk to the server at --url (default $ORBEQ_URL or http://127.0.0.1:8000).
Progress bars are drawn on standard error only when it is a terminal, and never with --quiet (-q, before or
after the command); the answer alone goes to standard output.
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
    if source == "-":
        return json.loads(sys.stdin.read())
    with open(source, encoding="utf-8") as f:
        return json.loads(f.read())


def _print_json(payload: Any, out: TextIO) -> None:
    json.dump(payload, out, indent=2)
    out.write("\n")


def _payload(response) -> Any:
    try:
        return response.json()
    except ValueError:
        return {"detail": response.text}


def call(path: str, source: str, out: TextIO | None = None, *, quiet: bool = False) -> int:
    """POST the JSON in `source` to `path` of the same application the server runs; 0 on 2xx.

    A model's equilibria (service.pipelines) are answered by its pipeline alone, the one the route runs, without
    the web stack: no synchronous budget (the work is the caller's own), a progress bar on a terminal, nothing
    stored. A body the request model refuses, and every other path, go through the application itself (its
    422, its stored answers), called through an ASGI transport with its lifespan run (`_post_to_the_app`).
    Jobs submitted this way are stored (ORBEQ_DB) and left to a running server. `quiet`: no progress bar.
    """
    out = out or sys.stdout
    try:
        body = _read_body(source)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        _print_json({"detail": f"cannot read request body: {exc}"}, out)
        return 1
    from groebner.certify import TooClose
    from service.jobs.limits import OverLimit

    try:
        text = _pipeline_answer(path, body, quiet=quiet)
    except (OverLimit, TooClose) as exc:
        from service.errors import refusal_body  # the web stack (FastAPI, 0.5 s to import) only for a refusal

        # the pipeline's refusal, worded as the service words it (its 413 or 422)
        _print_json(refusal_body(exc), out)
        return 1
    if text is not None:
        _print_json_text(text, out)
        return 0
    import asyncio

    from service.app import create_app
    from service.settings import Settings

    # one request: no job runner, and no calibration solve forked beside the caller's own (it would only race it)
    app = create_app(Settings.from_env().with_(run_jobs=False, calibrate=False))
    response = asyncio.run(_post_to_the_app(app, path, body))
    _print_answer(response, out)
    return 0 if 200 <= response.status_code < 300 else 1


async def _post_to_the_app(app, path: str, body: object):
    """POST `body` to `path` of `app` in process: its lifespan entered and left around one ASGI exchange.

    httpx's ASGI transport, as jobs call their paths (service.jobs.in_process), rather than Starlette's
    TestClient: that one is a test tool, and with the httpx it is installed beside it prints a
    StarletteDeprecationWarning on every call (issue 30). Exceptions of the app are answered 500, as a server would.
    """
    import httpx

    async with app.router.lifespan_context(app):
        transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
        async with httpx.AsyncClient(
            transport=transport, base_url="http://orbeq.cli", timeout=None
        ) as client:
            return await client.post(path, json=body)


def _pipeline_answer(path: str, body: object, *, quiet: bool = False) -> str | None:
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

    with _progress_bar(quiet) as report, reporting_to(report):
        answer = found.answer(req, Budget(math.inf))
    return answer.model_dump_json()


def _on_a_terminal(stream: TextIO) -> bool:
    """Whether `stream` is a terminal: progress is drawn there only, never into a file or a pipe."""
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def _progress_bar(quiet: bool = False):
    """A context giving a progress callback: a bar on a terminal's stderr, else (or `quiet`) nothing drawn."""
    from contextlib import contextmanager, nullcontext

    if quiet or not _on_a_terminal(sys.stderr):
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

    from service.http_server import server_options
    from service.jobs import load_app
    from service.settings import Settings

    s = Settings.from_env()
    uvicorn.run(load_app(s.app_ref), host=host, port=port, log_level="info", **server_options(s))
    return 0


# --- jobs over HTTP -------------------------------------------------------------------------


def _client(url: str):
    import httpx

    return httpx.Client(base_url=url, timeout=httpx.Timeout(30.0, connect=5.0))


def job_submit(
    url: str,
    path: str,
    source: str,
    wait: bool,
    timeout: float,
    out: TextIO,
    err: TextIO,
    *,
    quiet: bool = False,
) -> int:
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
        return job_wait(url, payload["id"], timeout, out, err, quiet=quiet)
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


def job_wait(
    url: str,
    job_id: str,
    timeout: float,
    out: TextIO,
    err: TextIO,
    poll: float = 0.25,
    *,
    quiet: bool = False,
) -> int:
    """Poll the job until it is done or failed, or `timeout` seconds pass; a tqdm bar on `err` if a terminal."""
    import httpx

    deadline = time.monotonic() + timeout
    payload: Any = {"detail": "no answer"}
    with _client(url) as client, _job_bar(job_id, err, quiet) as show:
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
                show(payload)
                if payload.get("state") in ("done", "failed", "cancelled"):
                    break
            if time.monotonic() >= deadline:
                show(None)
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


def _job_bar(job_id: str, err: TextIO, quiet: bool):
    """A context giving `show(state)`: a job's progress and state on `err` when it is a terminal, else nothing.

    `show(None)` closes the bar early (before a message is printed)."""
    from contextlib import contextmanager, nullcontext

    if quiet or not _on_a_terminal(err):
        return nullcontext(lambda state: None)

    @contextmanager
    def bar():
        from tqdm import tqdm

        with tqdm(
            total=100,
            desc=f"job {job_id[:8]}",
            unit="%",
            file=err,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| {postfix} [{elapsed}]",
        ) as t:

            def show(state: Any) -> None:
                if state is None:
                    t.close()
                    return
                t.n = float(state.get("progress", 0))
                t.set_postfix_str(str(state.get("state", "")))
                t.refresh()

            yield show

    return bar()


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="orbeq", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    quiet_help = "no progress bar (one is drawn only when standard error is a terminal anyway)"
    parser.add_argument("-q", "--quiet", action="store_true", help=quiet_help)
    # the same flag after the command; SUPPRESS keeps a subcommand from resetting one given before it
    quiet = argparse.ArgumentParser(add_help=False)
    quiet.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS, help=quiet_help)
    sub = parser.add_subparsers(dest="command", required=True)
    p_call = sub.add_parser(
        "call", parents=[quiet], help="POST a JSON file to a path of the application, print the answer"
    )
    p_call.add_argument("path")
    p_call.add_argument("file", help="JSON request body, '-' for standard input")
    p_serve = sub.add_parser("serve", help="start the HTTP server")
    p_serve.add_argument("--host", default="127.0.0.1")
    p_serve.add_argument("--port", type=int, default=8000)
    p_job = sub.add_parser("job", parents=[quiet], help="submit and follow jobs on a running server")
    p_job.add_argument(
        "--url", default=os.environ.get("ORBEQ_URL", DEFAULT_URL), help="server (default %(default)s)"
    )
    job_sub = p_job.add_subparsers(dest="job_command", required=True)
    p_submit = job_sub.add_parser(
        "submit", parents=[quiet], help="submit PATH with the JSON in FILE, print the job"
    )
    p_submit.add_argument("path")
    p_submit.add_argument("file", help="JSON request body, '-' for standard input")
    p_submit.add_argument(
        "--wait", action="store_true", help="wait (a progress bar on a terminal) and print the result"
    )
    p_submit.add_argument("--timeout", type=float, default=3600.0, help="seconds to wait at most")
    p_status = job_sub.add_parser("status", parents=[quiet], help="print a job's state, progress and result")
    p_status.add_argument("id")
    p_wait = job_sub.add_parser(
        "wait", parents=[quiet], help="wait for a job (a progress bar on a terminal), print its result"
    )
    p_wait.add_argument("id")
    p_wait.add_argument("--timeout", type=float, default=3600.0, help="seconds to wait at most")
    p_cancel = job_sub.add_parser(
        "cancel", parents=[quiet], help="cancel a job: a queued one never runs, a running one stops"
    )
    p_cancel.add_argument("id")
    return parser


def main(argv: list[str] | None = None) -> int:
    """The command line; a reader that closes the pipe early (`orbeq call ... | head`) ends it quietly, exit 141."""
    try:
        return _run(_parser().parse_args(argv))
    except BrokenPipeError:
        # the rest of the answer has nowhere to go: stdout to /dev/null, so the interpreter's own flush at exit does
        # not raise again, and the shell's code for SIGPIPE
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


def _run(args: argparse.Namespace) -> int:
    if args.command == "call":
        # one request and the process ends: Python's cycle collector would only walk what the imports and the answer
        # allocate (about 0.1 s of imports and 5 % of a two-body answer), and there is no garbage cycle to reclaim
        gc.disable()
        return call(args.path, args.file, quiet=args.quiet)
    if args.command == "serve":
        return serve(args.host, args.port)
    if args.job_command == "submit":
        return job_submit(
            args.url, args.path, args.file, args.wait, args.timeout, sys.stdout, sys.stderr, quiet=args.quiet
        )
    if args.job_command == "status":
        return job_status(args.url, args.id, sys.stdout)
    if args.job_command == "cancel":
        return job_cancel(args.url, args.id, sys.stdout)
    return job_wait(args.url, args.id, args.timeout, sys.stdout, sys.stderr, quiet=args.quiet)


if __name__ == "__main__":
    sys.exit(main())

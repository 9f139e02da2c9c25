"""The `orbeq` command line: `call` a path of the application in process, `serve` it over HTTP."""
from __future__ import annotations

import argparse
import json
import sys


def _read_body(source: str) -> object:
    text = sys.stdin.read() if source == "-" else open(source, encoding="utf-8").read()
    return json.loads(text)


def call(path: str, source: str, out=sys.stdout) -> int:
    """POST the JSON in `source` to `path` of the same application the server runs; 0 on 2xx."""
    from fastapi.testclient import TestClient

    from service.app import create_app

    try:
        body = _read_body(source)
    except (OSError, json.JSONDecodeError) as exc:
        json.dump({"detail": f"cannot read request body: {exc}"}, out)
        out.write("\n")
        return 1
    with TestClient(create_app(), raise_server_exceptions=False) as client:
        response = client.post(path, json=body)
    try:
        payload = response.json()
    except ValueError:
        payload = {"detail": response.text}
    json.dump(payload, out, indent=2)
    out.write("\n")
    return 0 if 200 <= response.status_code < 300 else 1


def serve(host: str, port: int) -> int:
    """Run the HTTP server."""
    import uvicorn

    uvicorn.run("service.app:app", host=host, port=port, log_level="info")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="orbeq", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p_call = sub.add_parser("call", help="POST a JSON file to a path of the application, print the answer")
    p_call.add_argument("path")
    p_call.add_argument("file", help="JSON request body, '-' for standard input")
    p_serve = sub.add_parser("serve", help="start the HTTP server")
    p_serve.add_argument("--host", default="127.0.0.1")
    p_serve.add_argument("--port", type=int, default=8000)
    args = parser.parse_args(argv)
    if args.command == "call":
        return call(args.path, args.file)
    if args.command == "serve":
        return serve(args.host, args.port)
    parser.error("unknown command")
    return 2


if __name__ == "__main__":
    sys.exit(main())

"""A path of the application called in process, through an ASGI transport: no network, same code."""

from __future__ import annotations

import asyncio
import base64
import json
from collections.abc import Awaitable, Callable
from dataclasses import dataclass
from typing import Any, TypeVar

import httpx
from fastapi import FastAPI

from service.store import JSON_MEDIA_TYPE, is_json_media

T = TypeVar("T")


def run_aside(main: Callable[[], Awaitable[T]]) -> T:
    """`asyncio.run(main())`, its result kept out of the main task. In the main thread (a forked child's is)
    asyncio.run, restoring SIGINT, asks `signal.getsignal`, which formats the handler, the main task and so its
    result with repr: a whole 2.7 MB answer twice, 0.05 s of CPU per request."""
    kept: list[T] = []

    async def run() -> None:
        kept.append(await main())

    asyncio.run(run())
    return kept[0]


@dataclass(frozen=True)
class Answer:
    """What a path answered: status, media type, bytes."""

    status_code: int
    media_type: str
    content: bytes

    @property
    def is_json(self) -> bool:
        return is_json_media(self.media_type)

    def body(self) -> Any:
        """The JSON body; a non-JSON answer as {"media_type", "text"} (text, SVG) or {"media_type", "base64"}."""
        if self.is_json:
            try:
                return json.loads(self.content)
            except ValueError:
                return {"detail": self.content.decode("utf-8", "replace")}
        kind = self.media_type.split(";")[0].strip().lower()
        if kind.startswith("text/") or kind.endswith("+xml"):
            return {"media_type": self.media_type, "text": self.content.decode("utf-8", "replace")}
        return {"media_type": self.media_type, "base64": base64.b64encode(self.content).decode("ascii")}


async def _post(app: FastAPI, path: str, request: Any) -> Answer:
    transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
    async with httpx.AsyncClient(transport=transport, base_url="http://orbeq.job", timeout=None) as client:
        response = await client.post(path, json=request)
    return Answer(
        response.status_code, response.headers.get("content-type", JSON_MEDIA_TYPE), response.content
    )


def answer_in_process(app: FastAPI, path: str, request: Any) -> Answer:
    """POST `request` to `path` of `app` without a network; runs in the calling thread's context."""
    return run_aside(lambda: _post(app, path, request))


def post_in_process(app: FastAPI, path: str, request: Any) -> tuple[int, Any]:
    """(status, JSON body) of POST `request` to `path` of `app`, in process."""
    answer = answer_in_process(app, path, request)
    return answer.status_code, answer.body()

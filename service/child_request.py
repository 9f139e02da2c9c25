"""A model request answered inside a forked child: the application called in process, its answer as bytes."""

from __future__ import annotations

from fastapi import FastAPI

from service.jobs.in_process import run_aside


def answer_in_child(app: FastAPI, path: str, body: bytes, content_type: str) -> tuple[int, list, bytes]:
    """Run in the child: POST `body` to `path` of `app` in process; (status, headers, bytes). Estimates in the child
    use the application's measured speed, as the gate's did (`Isolated` makes it the one `serving`)."""
    import httpx

    async def post() -> tuple[int, list, bytes]:
        transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
        async with httpx.AsyncClient(
            transport=transport, base_url="http://orbeq.child", timeout=None
        ) as client:
            response = await client.post(path, content=body, headers={"content-type": content_type})
        headers = [
            (k.encode("latin-1"), v.encode("latin-1"))
            for k, v in response.headers.multi_items()
            if k.lower() not in ("transfer-encoding",)
        ]
        return response.status_code, headers, response.content

    return run_aside(post)

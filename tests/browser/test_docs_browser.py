"""/docs works offline: headless Chromium renders Swagger UI from our own files and makes a call from it.

Chromium is driven over the DevTools protocol on a pipe (--remote-debugging-pipe), so no
websocket library is needed. Every request the page makes is recorded: all must go to our server.
"""

from __future__ import annotations

import base64
import json
import os
import select
import subprocess
import time
from pathlib import Path

import pytest
from chromium import CHROMIUM, HEADLESS, needs_chromium
from fastapi.testclient import TestClient
from nap_app import build_app
from processes import stop
from servers import running_server, server_env

from service.docs import STATIC_URL, swagger_ui_dir
from service.settings import Settings

FLAGS = HEADLESS + ["--disable-dev-shm-usage", "--remote-debugging-pipe"]
needs_swagger_files = pytest.mark.skipif(
    swagger_ui_dir() is None, reason="Swagger UI's files are not installed (pip install fastapi-offline)"
)


class DevTools:
    """The DevTools protocol over Chromium's pipe: JSON messages ended by NUL."""

    def __init__(self, user_data_dir: Path, log: Path):
        self._to_child_r, self._to_child_w = os.pipe()
        self._from_child_r, self._from_child_w = os.pipe()
        shell = f'exec "$0" "$@" 3<&{self._to_child_r} 4>&{self._from_child_w}'
        self.proc = subprocess.Popen(
            ["bash", "-c", shell, str(CHROMIUM), *FLAGS, f"--user-data-dir={user_data_dir}", "about:blank"],
            pass_fds=(self._to_child_r, self._from_child_w),
            stdout=subprocess.DEVNULL,
            stderr=open(log, "ab"),
            start_new_session=True,
        )
        os.close(self._to_child_r)
        os.close(self._from_child_w)
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict] = []

    def send(
        self, method: str, params: dict | None = None, session: str | None = None, timeout: float = 30.0
    ) -> dict:
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._to_child_w, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            for reply in self._read(deadline):
                if reply.get("id") == self._next_id:
                    if "error" in reply:
                        raise AssertionError(f"{method}: {reply['error']}")
                    return reply["result"]
                self.events.append(reply)

    def wait_event(self, method: str, timeout: float = 30.0) -> dict:
        deadline = time.monotonic() + timeout
        seen = len(self.events)
        while True:
            for event in self.events[seen:]:
                if event.get("method") == method:
                    return event
            seen = len(self.events)
            self.events.extend(self._read(deadline))

    def _read(self, deadline: float) -> list[dict]:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise AssertionError("Chromium did not answer in time")
            ready, _, _ = select.select([self._from_child_r], [], [], left)
            if ready:
                chunk = os.read(self._from_child_r, 1 << 20)
                if not chunk:
                    raise AssertionError(f"Chromium closed the DevTools pipe (exit {self.proc.poll()})")
                self._buffer += chunk
        *messages, self._buffer = self._buffer.split(b"\0")
        return [json.loads(m) for m in messages if m]

    def close(self) -> None:
        for fd in (self._to_child_w, self._from_child_r):
            try:
                os.close(fd)
            except OSError:
                pass
        stop(self.proc, grace=10)


USE_THE_PAGE = r"""
(async () => {
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const until = async (f, ms) => {
    const end = Date.now() + ms;
    while (Date.now() < end) { const v = f(); if (v) return v; await sleep(100); }
    return null;
  };
  const title = await until(() => document.querySelector('.swagger-ui .info .title'), 20000);
  if (!title) return {rendered: false, text: document.body.innerText.slice(0, 500)};
  const operations = document.querySelectorAll('.opblock').length;
  const block = [...document.querySelectorAll('.opblock')].find(
    b => b.querySelector('.opblock-summary-path') &&
         b.querySelector('.opblock-summary-path').textContent.trim() === '/healthz');
  if (!block) return {rendered: true, title: title.textContent, operations, called: false};
  const fail = step => ({rendered: true, title: title.textContent, operations, called: false, step,
                          html: block.innerHTML.slice(0, 800)});
  (block.querySelector('.opblock-summary-control') || block.querySelector('.opblock-summary')).click();
  const tryOut = await until(() => block.querySelector('.try-out__btn'), 20000);
  if (!tryOut) return fail('try it out');
  tryOut.click();
  const execute = await until(() => block.querySelector('.execute'), 20000);
  if (!execute) return fail('execute');
  execute.click();
  const status = await until(() => block.querySelector('.live-responses-table .response .response-col_status'), 30000);
  const body = block.querySelector('.live-responses-table .response-col_description pre');
  return {rendered: true, title: title.textContent, operations, called: !!status,
          status: status && status.textContent.trim(), body: body && body.textContent};
})()
"""


@needs_swagger_files
def test_docs_page_uses_only_local_assets():
    app = build_app(Settings(db_path=Path("/nonexistent/never-opened.sqlite3"), run_jobs=False))
    client = TestClient(app)
    page = client.get("/docs")
    assert page.status_code == 200
    assert f"{STATIC_URL}/swagger-ui-bundle.js" in page.text and f"{STATIC_URL}/swagger-ui.css" in page.text
    assert "cdn" not in page.text.lower() and "https://" not in page.text
    assert client.get(f"{STATIC_URL}/swagger-ui-bundle.js").status_code == 200
    assert client.get(f"{STATIC_URL}/swagger-ui.css").status_code == 200


@needs_chromium
@needs_swagger_files
@pytest.mark.timeout(120)
def test_docs_render_in_headless_chromium_and_make_a_call(tmp_path):
    with running_server(server_env(tmp_path / "jobs.sqlite3"), tmp_path / "server.log") as (_, url):
        browser = DevTools(tmp_path / "chromium-profile", tmp_path / "chromium.log")
        try:
            targets = browser.send("Target.getTargets")["targetInfos"]
            page = next(t for t in targets if t["type"] == "page")
            session = browser.send("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True})[
                "sessionId"
            ]
            browser.send("Network.enable", session=session)
            browser.send("Page.enable", session=session)
            browser.send("Page.navigate", {"url": url + "/docs"}, session=session)
            browser.wait_event("Page.loadEventFired")
            outcome = browser.send(
                "Runtime.evaluate",
                {"expression": USE_THE_PAGE, "awaitPromise": True, "returnByValue": True},
                session=session,
                timeout=120,  # the page's own waits (20 + 20 + 20 + 30 s) are generous for a loaded machine
            )
            outcome = outcome.get("result", {}).get("value") or {"raw": outcome}
            shot = browser.send("Page.captureScreenshot", {"format": "png"}, session=session)["data"]
            (tmp_path / "docs.png").write_bytes(base64.b64decode(shot))  # for a person to look at
        finally:
            browser.close()
    assert outcome.get("rendered"), outcome
    assert "orbeq" in outcome["title"]
    assert outcome["operations"] >= 3
    assert outcome["called"] and outcome["status"] == "200", outcome
    assert json.loads(outcome["body"])["status"] == "ok"
    requested = [
        e["params"]["request"]["url"]
        for e in browser.events
        if e.get("method") == "Network.requestWillBeSent"
    ]
    assert any(u.endswith("/healthz") for u in requested)
    foreign = [u for u in requested if not (u.startswith(url) or u.startswith("data:"))]
    assert not foreign, f"the page fetched from elsewhere: {foreign}"

"""The explorer page at / in headless Chromium against a real `orbeq serve`: a form is filled and submitted, and
the results table must hold exactly the API's answer (verdicts, margins, alignment cases), sort and filter; jobs
show their progress and can be cancelled. Every request the page makes must go to our server (air-gapped).

Chromium is driven over the DevTools protocol on a pipe (--remote-debugging-pipe): no websocket library needed.
"""

from __future__ import annotations

import base64
import json
import os
import re
import select
import subprocess
import time
from collections import Counter
from contextlib import contextmanager
from pathlib import Path

import httpx
import pytest
from chromium import CHROMIUM, HEADLESS, needs_chromium
from processes import stop
from servers import running_server

REPO = Path(__file__).resolve().parents[2]
FLAGS = HEADLESS + ["--disable-dev-shm-usage", "--remote-debugging-pipe", "--window-size=1400,1000"]


@contextmanager
def server(tmp: Path, **env_extra: str):
    """`python -m service.cli serve` on a free port with its own SQLite file; yields its URL; always stopped."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORBEQ_")}
    env.update(ORBEQ_DB=str(tmp / "orbeq.sqlite3"), PYTHONPATH=str(REPO), **env_extra)
    with running_server(env, tmp / "server.log", timeout=90, cwd=REPO) as (_, url):
        yield url


class Browser:
    """One headless Chromium page over the DevTools pipe (JSON messages ended by NUL)."""

    def __init__(self, tmp: Path):
        self._to_r, self._to_w = os.pipe()
        self._from_r, self._from_w = os.pipe()
        shell = f'exec "$0" "$@" 3<&{self._to_r} 4>&{self._from_w}'
        self.proc = subprocess.Popen(
            ["bash", "-c", shell, str(CHROMIUM), *FLAGS, f"--user-data-dir={tmp / 'profile'}", "about:blank"],
            pass_fds=(self._to_r, self._from_w),
            stdout=subprocess.DEVNULL,
            stderr=open(tmp / "chromium.log", "ab"),
            start_new_session=True,
        )
        os.close(self._to_r)
        os.close(self._from_w)
        self._buffer = b""
        self._id = 0
        self.events: list[dict] = []
        page = next(t for t in self.send("Target.getTargets")["targetInfos"] if t["type"] == "page")
        self.session = self.send("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True})[
            "sessionId"
        ]
        for domain in ("Network.enable", "Page.enable", "Runtime.enable"):
            self.send(domain, session=self.session)

    def send(
        self, method: str, params: dict | None = None, session: str | None = None, timeout: float = 60
    ) -> dict:
        self._id += 1
        message = {"id": self._id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._to_w, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            for reply in self._read(deadline):
                if reply.get("id") == self._id:
                    if "error" in reply:
                        raise AssertionError(f"{method}: {reply['error']}")
                    return reply["result"]
                self.events.append(reply)

    def _read(self, deadline: float) -> list[dict]:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise AssertionError("Chromium did not answer in time")
            ready, _, _ = select.select([self._from_r], [], [], left)
            if ready:
                chunk = os.read(self._from_r, 1 << 20)
                if not chunk:
                    raise AssertionError(f"Chromium closed the DevTools pipe (exit {self.proc.poll()})")
                self._buffer += chunk
        *messages, self._buffer = self._buffer.split(b"\0")
        return [json.loads(m) for m in messages if m]

    def open(self, url: str) -> None:
        self.send("Page.navigate", {"url": url}, session=self.session)
        self.run("until(() => document.body && document.body.dataset.ready === '1', 20000)")

    def run(self, body: str, timeout: float = 120):
        """Evaluate `body` (an expression, awaited) in the page with the helpers of PRELUDE; its JSON value."""
        expression = f"(async () => {{ {PRELUDE}\n return await ({body}); }})()"
        reply = self.send(
            "Runtime.evaluate",
            {"expression": expression, "awaitPromise": True, "returnByValue": True},
            session=self.session,
            timeout=timeout,
        )
        if "exceptionDetails" in reply:
            raise AssertionError(f"page script failed: {json.dumps(reply['exceptionDetails'])[:1500]}")
        return reply["result"].get("value")

    def screenshot(self, path: Path) -> None:
        shot = self.send("Page.captureScreenshot", {"format": "png"}, session=self.session)["data"]
        path.write_bytes(base64.b64decode(shot))

    def requested(self) -> list[str]:
        return [
            e["params"]["request"]["url"]
            for e in self.events
            if e.get("method") == "Network.requestWillBeSent"
        ]

    def close(self) -> None:
        for fd in (self._to_w, self._from_r):
            try:
                os.close(fd)
            except OSError:
                pass
        stop(self.proc, grace=10)


PRELUDE = r"""
const sleep = ms => new Promise(r => setTimeout(r, ms));
const until = async (f, ms) => {
  const end = Date.now() + ms;
  while (Date.now() < end) { const v = f(); if (v) return v; await sleep(100); }
  throw new Error('timed out waiting for ' + f.toString() + '; status: ' + (document.querySelector('#status') || {}).textContent);
};
const fill = (formId, values) => {
  const form = document.getElementById(formId);
  for (const [name, value] of Object.entries(values)) form.querySelector(`[name="${name}"]`).value = value;
  return form;
};
const table = () => [...document.querySelectorAll('#results tbody tr')].map(tr => {
  const row = {};
  for (const td of tr.cells) row[td.dataset.col] = td.textContent;
  return row;
});
const solved = async (formId, values) => {
  document.querySelector(`#tabs button[data-tab="${formId.replace('form-', '')}"]`).click();
  const before = document.querySelector('#summary').textContent + '|' + performance.now();
  document.querySelector('#status').textContent = '';
  fill(formId, values).requestSubmit();
  await until(() => /answered|error|\d{3}:/.test(document.querySelector('#status').textContent), 110000);
  return {status: document.querySelector('#status').textContent, summary: document.querySelector('#summary').textContent,
          rows: table(), before};
};
"""


def margin_of(stability: dict) -> float | None:
    """The margin the table shows: the midpoint of the certified interval of the verdict's margin."""
    m = stability.get("margin") or {}
    interval = m.get("smallest_hessian_eigenvalue") or m.get("growth_rate") or m.get("opposite_signature_gap")
    return None if not interval else (interval[0] + interval[1]) / 2


def assert_table_is_the_answer(rows: list[dict], answer: dict) -> None:
    """Row k of the table (unsorted) is equilibrium k of the answer: verdict, alignment case, margin to 6 digits."""
    assert len(rows) == len(answer["equilibria"]) == answer["count"]
    for row, e in zip(rows, answer["equilibria"]):
        assert row["verdict"] == e["stability"]["verdict"], (row, e["stability"])
        assert row["case"] == e["alignment"]["case"]
        expected = margin_of(e["stability"])
        if expected is None:
            assert row["margin"] == ""
        else:
            assert float(row["margin"]) == pytest.approx(expected, rel=1e-5, abs=1e-12)
        pitch = e["angles"]["body1"]["pitch"]
        assert float(row["pitch1"]) == pytest.approx(pitch * 180 / 3.141592653589793, rel=1e-5, abs=1e-9)


@pytest.fixture
def browser(tmp_path):
    b = Browser(tmp_path)
    try:
        yield b
    finally:
        b.close()


@needs_chromium
@pytest.mark.timeout(300)
def test_forms_fill_the_table_with_the_apis_answer_which_sorts_and_filters(tmp_path, browser):
    with server(tmp_path) as url:
        started = time.perf_counter()
        browser.open(url + "/")
        rigid = {"inertia.A": "30", "inertia.B": "40", "inertia.C": "101/2"}
        outcome = browser.run(f"solved('form-rigid-body', {json.dumps(rigid)})")
        assert outcome["status"].startswith("answered"), outcome["status"]
        answer = httpx.post(
            url + "/v1/rigid-body/equilibria",
            json={"inertia": {"A": "30", "B": "40", "C": "101/2"}},
            timeout=60,
        ).json()
        assert_table_is_the_answer(outcome["rows"], answer)

        verdicts = Counter(e["stability"]["verdict"] for e in answer["equilibria"])
        stable_rows = browser.run(
            "(async () => { const s = document.querySelector('#filter-verdict'); s.value = 'stable';"
            " s.dispatchEvent(new Event('change')); return table(); })()"
        )
        assert len(stable_rows) == verdicts["stable"] == 4
        assert {r["verdict"] for r in stable_rows} == {"stable"}

        by_margin = browser.run(
            "(async () => { const s = document.querySelector('#filter-verdict'); s.value = '';"
            " s.dispatchEvent(new Event('change'));"
            " document.querySelector('#filter-margin').value = '15';"
            " document.querySelector('#filter-margin').dispatchEvent(new Event('input'));"
            " document.querySelector('#results th[data-col=margin]').click(); return table(); })()"
        )
        expected = sorted(
            m for e in answer["equilibria"] if (m := margin_of(e["stability"])) is not None and m >= 15
        )
        assert [float(r["margin"]) for r in by_margin] == pytest.approx(expected, rel=1e-5)

        cases = Counter(e["alignment"]["case"] for e in answer["equilibria"])
        case, n = cases.most_common(1)[0]
        by_case = browser.run(
            "(async () => { document.querySelector('#filter-margin').value = '';"
            " const s = document.querySelector('#filter-case');"
            f" s.value = {json.dumps(case)}; s.dispatchEvent(new Event('change')); return table(); }})()"
        )
        assert len(by_case) == n and {r["case"] for r in by_case} == {case}

        drawn = browser.run(
            "(async () => { document.querySelector('#results tbody tr').click();"
            " const svg = await until(() => document.querySelector('#selected-figure svg'), 5000);"
            " return {edges: svg.querySelectorAll('line.edge').length, axes: svg.querySelectorAll('line.axis').length,"
            " selected: document.querySelector('#results tbody tr.selected').dataset.index}; })()"
        )
        assert drawn["edges"] == 12 and drawn["axes"] == 3, drawn

        figure = browser.run(
            "(async () => { document.querySelector('#server-figure').click();"
            " const img = await until(() => document.querySelector('#server-figure-out img'), 30000);"
            " await until(() => img.complete && img.naturalWidth > 0, 10000); return img.naturalWidth; })()"
        )
        assert figure > 0

        equal = {"inertia.A": "30", "inertia.B": "40", "inertia.C": "40"}  # B = C: families
        outcome = browser.run(
            f"(async () => {{ const o = await solved('form-rigid-body', {json.dumps(equal)});"
            " o.families = [...document.querySelectorAll('#families li')].map(li => li.textContent);"
            " o.familiesShown = !document.querySelector('#families-details').hidden;"
            " o.notes = [...document.querySelectorAll('#notes li')].map(li => li.textContent); return o; })()"
        )
        answer = httpx.post(
            url + "/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": 40}}, timeout=60
        ).json()
        assert answer["families"] and outcome["familiesShown"]
        assert len(outcome["families"]) == len(answer["families"])
        assert outcome["notes"] == answer["notes"]
        assert len(outcome["rows"]) == answer["count"]

        two_body = {
            "body1.mass": "100",
            "body1.inertia.A": "30",
            "body1.inertia.B": "40",
            "body1.inertia.C": "50",
            "body1.hinge": "1",
            "body2.mass": "10",
            "body2.inertia.A": "2",
            "body2.inertia.B": "12",
            "body2.inertia.C": "13",
            "body2.hinge": "-2",
        }
        outcome = browser.run(f"solved('form-two-body', {json.dumps(two_body)})")
        assert outcome["status"].startswith("answered"), outcome["status"]
        answer = httpx.post(
            url + "/v1/two-body/equilibria",
            json={
                "body1": {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 1},
                "body2": {"mass": 10, "inertia": {"A": 2, "B": 12, "C": 13}, "hinge": -2},
            },
            timeout=120,
        ).json()
        assert_table_is_the_answer(outcome["rows"], answer)
        drawn = browser.run(
            "(async () => { document.querySelector('#results tbody tr').click();"
            " const svg = await until(() => document.querySelector('#selected-figure svg'), 5000);"
            " return svg.querySelectorAll('line.edge').length; })()"
        )
        assert drawn == 24  # two boxes
        atlas = browser.run(
            "(async () => { document.querySelector('#tabs button[data-tab=atlas]').click();"
            " document.querySelector('#form-atlas').requestSubmit();"
            " const svg = await until(() => document.querySelector('#atlas-figure svg#atlas-plot'), 110000);"
            " const all = s => [...svg.querySelectorAll(s)];"
            " return {bifurcations: [...document.querySelectorAll('#bifurcations tbody tr')].map(tr => tr.cells[0].textContent),"
            " points: [...document.querySelectorAll('#atlas-points tbody tr')].map(tr => [...tr.cells].map(td => td.textContent)),"
            " markers: all('.point').map(m => [Number(m.dataset.value), Number(m.dataset.y), Number(m.getAttribute('cx'))]),"
            " families: all('.family').map(m => [Number(m.dataset.value), Number(m.dataset.families)]),"
            " boundaries: all('.boundary').map(m => [Number(m.dataset.lo), Number(m.dataset.hi)]),"
            " lines: all('.bifurcation').map(m => [m.dataset.name, Number(m.dataset.value)]),"
            " other: all('rect, polygon, polyline').length}; })()"
        )
        answer = httpx.post(
            url + "/v1/atlas",
            json={
                "model": "rigid-body",
                "fixed": {"A": "30", "C": "50"},
                "sweep": [{"name": "B", "from": "25", "to": "55", "steps": 7}],
                "refine": 2,
            },
            timeout=120,
        ).json()
        assert atlas["bifurcations"] == [b["name"] for b in answer["bifurcations"]]
        assert [(p[0], int(p[1]), int(p[4])) for p in atlas["points"]] == [
            (p["exact"]["B"], p["count"], p["by_verdict"].get("stable", 0)) for p in answer["points"]
        ]
        # the plot draws what was computed: one marker per grid point, at its value, its count; nothing else
        assert [(v, y) for v, y, _ in atlas["markers"]] == [(p["B"], p["count"]) for p in answer["points"]]
        (v0, _, x0), (v1, _, x1) = atlas["markers"][0], atlas["markers"][-1]
        for v, _, x in atlas["markers"]:  # on one linear axis: the markers sit at the grid values
            assert x == pytest.approx(x0 + (v - v0) * (x1 - x0) / (v1 - v0), abs=0.01)
        assert atlas["families"] == [[p["B"], p["families"]] for p in answer["points"] if p["families"]]
        assert atlas["families"] == [[30.0, 3], [50.0, 3]]  # families only where a point found them
        assert atlas["boundaries"] == [b["interval_approx"] for b in answer["boundaries"]]
        assert sorted(atlas["lines"]) == [["A = B", 30.0], ["B = C", 50.0]]
        assert atlas["other"] == 0  # no band, no filled area
        outcome = browser.run("solved('form-three-body', {})")  # the form's defaults: three rods
        rods = json.loads((REPO / "examples" / "three-body-planar-equilibria.json").read_text())
        answer = httpx.post(url + "/v1/three-body-planar/equilibria", json=rods, timeout=60).json()
        assert len(outcome["rows"]) == answer["count"] == len(answer["equilibria"])
        for row, e in zip(outcome["rows"], answer["equilibria"]):
            assert row["verdict"] == e["stability"]["verdict"] and row["case"] == f"group {e['group']}"
            assert [float(row[f"alpha{k}"]) for k in (1, 2, 3)] == pytest.approx(
                e["alpha_degrees"], rel=1e-5, abs=1e-9
            )

        dimensionless = {"dimensionless.m1": "3/10", "dimensionless.m2": "-7/10"}
        outcome = browser.run(f"solved('form-two-body-dimensionless', {json.dumps(dimensionless)})")
        answer = httpx.post(
            url + "/v1/two-body/equilibria",
            json={
                "dimensionless": {"m1": "3/10", "m2": "-7/10", "n1": "1/2", "n2": "17/10", "coupling_sign": 1}
            },
            timeout=120,
        ).json()
        assert_table_is_the_answer(outcome["rows"], answer)
        seconds = time.perf_counter() - started
        browser.screenshot(tmp_path / "explorer.png")  # for a person to look at
        print(f"explorer: every equilibria form and an atlas through the page in {seconds:.1f} s")
    foreign = [u for u in browser.requested() if not u.startswith((url, "data:", "blob:"))]
    assert not foreign, f"the page fetched from elsewhere: {foreign}"


@needs_chromium
@pytest.mark.timeout(300)
def test_over_the_budget_the_page_runs_a_job_with_progress_and_can_cancel_one(tmp_path, browser):
    with server(tmp_path, ORBEQ_SYNC_BUDGET="0.001") as url:
        browser.open(url + "/")
        small = {"e_max": "0.3", "e_points": "8", "alpha_points": "8", "steps": "64"}
        done = browser.run(
            "(async () => { document.querySelector('#tabs button[data-tab=precession]').click();"
            f" fill('form-precession-chart', {json.dumps(small)}).requestSubmit();"
            " const img = await until(() => document.querySelector('#precession-chart img'), 110000);"
            " const row = document.querySelector('#jobs tbody tr');"
            " return {state: row.dataset.state, progress: row.querySelector('progress').value, job: row.dataset.job,"
            " summary: document.querySelector('#chart-summary').textContent}; })()"
        )
        assert done["state"] == "done" and done["progress"] == 100, done
        job = httpx.get(f"{url}/v1/jobs/{done['job']}").json()
        assert job["state"] == "done" and job["path"] == "/v1/cylindrical-precession/chart"
        stable = sum(sum(row) for row in job["result"]["stable"])
        assert done["summary"].startswith(f"8 x 8 points, {stable} stable"), done

        large = {"e_max": "0.9", "e_points": "400", "alpha_points": "400", "steps": "1024"}
        cancelled = browser.run(
            f"(async () => {{ fill('form-precession-chart', {json.dumps(large)}).requestSubmit();"
            f" const row = await until(() => [...document.querySelectorAll('#jobs tbody tr')]"
            f".find(r => r.dataset.job !== {json.dumps(done['job'])}), 30000);"
            " row.querySelector('button.cancel').click();"
            " await until(() => row.dataset.state === 'cancelled', 30000);"
            " await until(() => /cancelled/.test(document.querySelector('#status').textContent), 10000);"
            " return {job: row.dataset.job, status: document.querySelector('#status').textContent}; })()"
        )
        assert httpx.get(f"{url}/v1/jobs/{cancelled['job']}").json()["state"] == "cancelled"
        assert "cancelled" in cancelled["status"]
    foreign = [u for u in browser.requested() if not u.startswith((url, "data:", "blob:"))]
    assert not foreign, f"the page fetched from elsewhere: {foreign}"


def test_the_page_refers_only_to_its_own_files():
    """Air-gapped: every src and href of the page is on this server (or a data: URL), and each one is served."""
    from fastapi.testclient import TestClient

    from service.app import create_app
    from service.settings import Settings

    app = create_app(
        Settings.from_env().with_(db_path=Path("/nonexistent/never-opened.sqlite3"), run_jobs=False)
    )
    client = TestClient(app)
    page = client.get("/")
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    refs = re.findall(r'(?:src|href)="([^"]*)"', page.text)
    assert refs and all(r.startswith(("/", "data:", "#")) for r in refs), refs
    for ref in refs:
        if ref.startswith("/") and not ref.startswith("/docs"):
            assert client.get(ref).status_code == 200, ref
    script = client.get("/explorer/explorer.js").text
    assert "fetch(" in script and not re.search(r"fetch\(\s*['\"`]https?:", script)
    assert client.get("/explorer/../app.py").status_code == 404
    assert client.get("/explorer/__init__.py").status_code == 404

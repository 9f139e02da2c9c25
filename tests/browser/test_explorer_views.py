"""The explorer's chain form, feasibility column, 3-D view, tabs and provenance, in headless Chromium against a
real `orbeq serve` (the helpers of test_explorer: Browser, server, PRELUDE's `solved`).

The chain presets must give the API's answer row for row; the 3-D view is read back as pixels: for a known
equilibrium the body axes must be drawn where its direction-cosine matrix puts them in the documented view
(az = el = 0: orbital X to the right, Z up, the viewer on -Y; az = 90 degrees: -Y to the right), and a drag or
a wheel must change the picture.
"""

from __future__ import annotations

import json
import math

import httpx
import numpy as np
import pytest
from chromium import needs_chromium
from test_explorer import Browser, server

SEED000 = {
    "bodies": [
        {"mass": "1", "inertia": {"A": "1/10", "B": "1/3", "C": "2/5"}, "next": ["1", "0", "0"]},
        {
            "mass": "3",
            "inertia": {"A": "1/4", "B": "1", "C": "6/5"},
            "prev": ["-1", "0", "0"],
            "next": ["3/2", "0", "0"],
        },
        {"mass": "2", "inertia": {"A": "1/5", "B": "1/2", "C": "3/5"}, "prev": ["-1", "0", "0"]},
    ],
    "planar": True,
}
"""Seed 000's chain as body 1, body 3, body 2 (tests/service/test_chain_api.py's three-body preset)."""

SEED001 = {
    "bodies": [
        {"mass": "100", "inertia": {"A": "30", "B": "40", "C": "50"}, "next": ["1", "0", "0"]},
        {"mass": "10", "inertia": {"A": "2", "B": "12", "C": "13"}, "prev": ["-2", "0", "0"]},
    ],
    "planar": False,
}
"""Seed 001's geometry: two bodies hinged on their x axes."""

CHAIN = "/v1/chain/equilibria"


@pytest.fixture
def browser(tmp_path):
    b = Browser(tmp_path)
    try:
        yield b
    finally:
        b.close()


def sent(browser: Browser) -> dict:
    """The request body the page sent last (the 'Request sent' panel: 'POST path' then the JSON)."""
    text = browser.run("document.querySelector('#request-json').textContent")
    return json.loads(text.split("\n", 1)[1])


def preset_solved(browser: Browser, name: str) -> dict:
    return browser.run(
        "(async () => { document.querySelector('#tabs button[data-tab=chain]').click();"
        f" document.querySelector('#chain-presets button[data-preset={name}]').click();"
        " return await solved('form-chain', {}); })()"
    )


def feasible_text(f: bool | None) -> str:
    return {True: "yes", False: "no", None: "undecided"}[f]


@needs_chromium
@pytest.mark.timeout(300)
def test_chain_presets_give_the_apis_answer_with_the_feasible_column(tmp_path, browser):
    with server(tmp_path) as url:
        browser.open(url + "/")
        outcome = preset_solved(browser, "seed000")
        assert outcome["status"].startswith("answered"), outcome["status"]
        assert sent(browser) == SEED000
        answer = httpx.post(url + CHAIN, json=SEED000, timeout=120).json()
        rows = outcome["rows"]
        assert len(rows) == answer["count"] == len(answer["equilibria"]) == 44
        assert outcome["summary"].startswith(f"{answer['count']} real (complete: proven)")
        for row, e in zip(rows, answer["equilibria"]):
            assert row["verdict"] == e["stability"]["verdict"] and row["case"] == e["alignment"]["case"]
            assert row["feasible"] == feasible_text(e["feasible"])
            assert [float(row[f"pitch{k}"]) for k in (1, 2, 3)] == pytest.approx(
                [math.degrees(a) for a in e["pitch"]], rel=1e-5, abs=1e-9
            )

        outcome = preset_solved(browser, "seed001")
        assert sent(browser) == SEED001
        answer = httpx.post(url + CHAIN, json=SEED001, timeout=120).json()
        assert len(outcome["rows"]) == answer["count"] == 576
        assert [r["feasible"] for r in outcome["rows"]] == [
            feasible_text(e["feasible"]) for e in answer["equilibria"]
        ]
        assert "feasible" in [c for c in outcome["rows"][0]]
        infeasible = browser.run(
            "(async () => { const s = document.querySelector('#filter-feasible'); s.value = 'no';"
            " s.dispatchEvent(new Event('change')); const rows = table();"
            " document.querySelector('#results tbody tr').click();"
            " return {rows, why: document.querySelector('#feasibility-why').textContent}; })()"
        )
        expected = sum(e["feasible"] is False for e in answer["equilibria"])
        assert expected == answer["count"] - answer["feasibility"]["feasible_count"] > 0
        assert len(infeasible["rows"]) == expected and {r["feasible"] for r in infeasible["rows"]} == {"no"}
        assert infeasible["why"].startswith("infeasible: "), infeasible["why"]
        assert "interpenetrate" in infeasible["why"]
        feasible = browser.run(
            "(async () => { const s = document.querySelector('#filter-feasible'); s.value = 'yes';"
            " s.dispatchEvent(new Event('change')); document.querySelector('#results tbody tr').click();"
            " return {n: table().length, why: document.querySelector('#feasibility-why').textContent}; })()"
        )
        assert feasible["n"] == answer["feasibility"]["feasible_count"]
        assert feasible["why"].startswith("feasible: no two bodies interpenetrate"), feasible["why"]

        # the boom: a given box and a cylinder, in the request and in the shapes the answer used
        outcome = preset_solved(browser, "boom")
        boom = sent(browser)
        assert boom["bodies"][1]["shape"] == {"cylinder": {"radius": "0.4", "length": "3.6", "axis": "x"}}
        answer = httpx.post(url + CHAIN, json=boom, timeout=120).json()
        assert [s["kind"] for s in answer["feasibility"]["shapes"]] == ["box", "cylinder"]
        assert [r["feasible"] for r in outcome["rows"]] == [
            feasible_text(e["feasible"]) for e in answer["equilibria"]
        ]

        # two rods hinged 1 m from their centres, 4.24 m long: each hinge lies inside both equivalent boxes
        outcome = preset_solved(browser, "rods")
        answer = httpx.post(url + CHAIN, json=sent(browser), timeout=120).json()
        assert answer["feasibility"]["feasible_count"] == 0 and len(outcome["rows"]) == answer["count"]
        why = browser.run(
            "(async () => { document.querySelector('#results tbody tr').click();"
            " return document.querySelector('#feasibility-why').textContent; })()"
        )
        assert why.startswith("infeasible: ") and "in every orientation" in why, why

        # any number of bodies the API takes: add and remove, prev/next where the chain needs them
        shape = browser.run(
            "(async () => { document.querySelector('#chain-presets button[data-preset=seed000]').click();"
            " document.querySelector('#chain-add').click(); const four = chainRequest();"
            " for (let k = 0; k < 3; k++) document.querySelector('#chain-add').click();"
            " const six = {n: chainRequest().bodies.length, add: document.querySelector('#chain-add').disabled};"
            " document.querySelector('.chain-body .chain-remove').click(); const five = chainRequest();"
            " const kind = document.querySelector('[name=\"bodies.0.inertia-kind\"]'); kind.value = 'tensor';"
            " kind.dispatchEvent(new Event('change'));"
            " const xy = document.querySelector('[name=\"bodies.0.inertia_tensor.0.1\"]'); xy.value = '1/20';"
            " xy.dispatchEvent(new Event('input'));"
            " return {four, six, five, tensor: chainRequest().bodies[0]}; })()"
        )
        four = shape["four"]["bodies"]
        assert len(four) == 4 and "next" in four[2] and "prev" in four[3] and "next" not in four[3]
        assert shape["six"] == {"n": 6, "add": True}
        five = shape["five"]["bodies"]
        assert len(five) == 5 and "prev" not in five[0] and "next" not in five[4]
        assert five[0]["mass"] == "3"  # body 1 removed: the old body 2 comes first
        tensor = shape["tensor"]
        assert "inertia" not in tensor
        assert tensor["inertia_tensor"] == [["1/4", "1/20", "0"], ["1/20", "1", "0"], ["0", "0", "6/5"]]


@needs_chromium
@pytest.mark.timeout(300)
def test_a_chain_over_the_budget_runs_as_a_job_and_the_page_says_so(tmp_path, browser):
    with server(tmp_path, ORBEQ_SYNC_BUDGET="0.001") as url:
        browser.open(url + "/")
        outcome = preset_solved(browser, "rods")
        assert outcome["status"].startswith("answered"), outcome["status"]
        assert "ran as job" in outcome["status"], outcome["status"]
        job = browser.run("({...document.querySelector('#jobs tbody tr').dataset})")
        assert job["state"] == "done"
        state = httpx.get(f"{url}/v1/jobs/{job['job']}").json()
        assert state["path"] == CHAIN and state["result"]["count"] == len(outcome["rows"]) > 0
        assert browser.run("document.querySelector('#origin').textContent").startswith("ran as job")


@needs_chromium
@pytest.mark.timeout(300)
def test_a_chain_handed_off_as_a_job_202_is_followed_to_its_answer(tmp_path, browser):
    with server(tmp_path, ORBEQ_SYNC_SECONDS="0.05") as url:
        browser.open(url + "/")
        outcome = preset_solved(browser, "seed001")
        assert outcome["status"].startswith("answered"), outcome["status"]
        assert "ran as job" in outcome["status"] and "(202" in outcome["status"], outcome["status"]
        job = browser.run("({...document.querySelector('#jobs tbody tr').dataset})")
        state = httpx.get(f"{url}/v1/jobs/{job['job']}").json()
        assert job["state"] == state["state"] == "done" and state["path"] == CHAIN
        assert len(outcome["rows"]) == state["result"]["count"] == 576


TWO_BODY_SEED001 = {
    "body1": {"mass": "100", "inertia": {"A": "30", "B": "40", "C": "50"}, "hinge": "1"},
    "body2": {"mass": "10", "inertia": {"A": "2", "B": "12", "C": "13"}, "hinge": "-2"},
}
"""SEED001 as a two-body request: the same equilibria, whose answer carries pitch, yaw and roll per body."""


def triples(cell: str) -> list[float]:
    """A 'body k: pitch/yaw/roll' cell, '12.3 / -4.5 / 0', as its three numbers (degrees)."""
    return [float(v) for v in cell.split(" / ")]


@needs_chromium
@pytest.mark.timeout(300)
def test_a_spatial_chain_shows_pitch_yaw_roll_per_body_sortable(tmp_path, browser):
    from mechanics.core.geometry.orientation import angles

    with server(tmp_path) as url:
        browser.open(url + "/")
        outcome = preset_solved(browser, "seed001")
        assert outcome["status"].startswith("answered"), outcome["status"]
        answer = httpx.post(url + CHAIN, json=SEED001, timeout=120).json()
        assert not answer["planar"] and all(e["pitch"] is None for e in answer["equilibria"])
        heads = browser.run(
            "[...document.querySelectorAll('#results thead th')].map(th => th.dataset.col + '=' + th.textContent)"
        )
        assert (
            "angles1=body 1: pitch/yaw/roll (deg)" in heads
            and "angles2=body 2: pitch/yaw/roll (deg)" in heads
        )
        assert not any(h.startswith("pitch") for h in heads)
        rows = outcome["rows"]
        assert len(rows) == answer["count"] == 576
        shown = []
        for row, e in zip(rows, answer["equilibria"]):  # row k is equilibrium k: its matrices' angles, (1.1)
            expected = []
            for R in e["direction_cosines"]:
                a = angles(np.array(R))
                expected += [math.degrees(a.pitch), math.degrees(a.yaw), math.degrees(a.roll)]
            shown.append(triples(row["angles1"]) + triples(row["angles2"]))
            assert shown[-1] == pytest.approx(expected, rel=1e-5, abs=1e-9), (row, e["direction_cosines"])
        # the same angles the two-body answer gives for the same satellite, equilibrium for equilibrium
        two = httpx.post(url + "/v1/two-body/equilibria", json=TWO_BODY_SEED001, timeout=120).json()
        given = np.array(
            [
                [
                    math.degrees(e["angles"][b][k])
                    for b in ("body1", "body2")
                    for k in ("pitch", "yaw", "roll")
                ]
                for e in two["equilibria"]
            ]
        )
        table = np.array(shown)
        nearest = np.abs(given[:, None, :] - table[None, :, :]).max(axis=2).min(axis=1)
        assert len(given) == len(table) and nearest.max() < 1e-3, nearest.max()

        # sortable like the other columns: body 2's triples in order (pitch, then yaw, then roll), then reversed
        up = browser.run(
            "(async () => { document.querySelector('#results thead th[data-col=angles2]').click(); return table(); })()"
        )
        down = browser.run(
            "(async () => { document.querySelector('#results thead th[data-col=angles2]').click(); return table(); })()"
        )
        keys = [tuple(triples(r["angles2"])) for r in up]
        assert len(keys) == 576 and keys == sorted(keys) and keys[0] != keys[-1]
        assert [tuple(triples(r["angles2"])) for r in down] == sorted(keys, reverse=True)


def canvas_pixels(browser: Browser) -> np.ndarray:
    data = browser.run(
        "(() => { const c = document.querySelector('#view3d');"
        " return [c.width, c.height, Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data)]; })()"
    )
    w, h, flat = data
    return np.asarray(flat, np.uint8).reshape(h, w, 4)[:, :, :3]


COLOURS = {0: "red", 1: "green", 2: "blue"}


def colour_of(px: np.ndarray) -> str:
    r, g, b = (int(v) for v in px)
    if r > 170 and g < 100 and b < 100:
        return "red"
    if g > 120 and r < 100 and b < 100:
        return "green"
    if b > 140 and r < 100 and g < 160:
        return "blue"
    return "other"


def assert_axes_drawn_as(pixels: np.ndarray, R: np.ndarray, screen: np.ndarray) -> int:
    """Each body axis k (column k of R) whose screen direction `screen @ R[:, k]` is long enough is drawn in its
    colour from the canvas centre (the body's centre, a single body) that way, and not the opposite way."""
    h, w, _ = pixels.shape
    cx, cy = w / 2, h / 2
    checked = 0
    for k in range(3):
        right, up = screen @ R[:, k]
        if math.hypot(right, up) < 0.7:
            continue
        checked += 1
        for t in (10, 16, 22):
            x, y = round(cx + t * right), round(cy - t * up)
            assert colour_of(pixels[y, x]) == COLOURS[k], (k, t, pixels[y, x].tolist())
            x, y = round(cx - t * right), round(cy + t * up)
            assert colour_of(pixels[y, x]) != COLOURS[k], (k, -t, pixels[y, x].tolist())
    return checked


@needs_chromium
@pytest.mark.timeout(300)
def test_the_3d_view_draws_the_matrix_and_turns(tmp_path, browser):
    with server(tmp_path) as url:
        browser.open(url + "/")
        outcome = browser.run("solved('form-rigid-body', {})")
        assert outcome["status"].startswith("answered"), outcome["status"]
        answer = httpx.post(
            url + "/v1/rigid-body/equilibria", json={"inertia": {"A": "30", "B": "40", "C": "50"}}, timeout=60
        ).json()
        matrices = [np.asarray(e["direction_cosines"]["body1"], float) for e in answer["equilibria"]]
        identity = next(i for i, R in enumerate(matrices) if np.allclose(R, np.eye(3)))
        others = [i for i, R in enumerate(matrices) if not np.allclose(R, np.eye(3))][:3]
        front = np.array([[1.0, 0, 0], [0, 0, 1.0]])  # az = el = 0: screen right = X, up = Z
        side = np.array([[0, -1.0, 0], [0, 0, 1.0]])  # az = 90 deg: screen right = -Y, up = Z
        for index in [identity, *others]:
            for az, screen in ((0, front), (math.pi / 2, side)):
                browser.run(
                    f"(async () => {{ document.querySelector('#results tbody tr[data-index=\"{index + 1}\"]').click();"
                    f" orbeqView.set({az}, 0, 1); return 1; }})()"
                )
                checked = assert_axes_drawn_as(canvas_pixels(browser), matrices[index], screen)
                assert checked >= 2, (index, az)
        # the orbital frame in the corner and the gallery of the stable ones
        assert browser.run("document.querySelectorAll('#gallery canvas').length") == sum(
            e["stability"]["verdict"] in ("stable", "linearly_stable") for e in answer["equilibria"]
        )

        picked = browser.run(
            "(async () => { const c = document.querySelectorAll('#gallery canvas')[1]; c.click();"
            " return [c.dataset.index, document.querySelector('#view3d').dataset.index,"
            " document.querySelector('#results tbody tr.selected').dataset.index]; })()"
        )
        assert picked[0] == picked[1] == picked[2]
        assert answer["equilibria"][int(picked[0]) - 1]["stability"]["verdict"] == "stable"

        # drag to turn, wheel to zoom: real mouse events on the canvas
        browser.run(
            f"(async () => {{ document.querySelector('#results tbody tr[data-index=\"{identity + 1}\"]').click();"
            " orbeqView.set(-0.5, 0.3, 1); document.querySelector('#view3d').scrollIntoView(); return 1; })()"
        )
        box = browser.run(
            "(() => { const r = document.querySelector('#view3d').getBoundingClientRect();"
            " return [r.left + r.width / 2, r.top + r.height / 2]; })()"
        )
        before = canvas_pixels(browser)

        def mouse(kind: str, x: float, y: float, **extra) -> None:
            params = {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1, **extra}
            browser.send("Input.dispatchMouseEvent", params, session=browser.session)

        x, y = box
        mouse("mousePressed", x, y, buttons=1)
        for step in range(1, 7):
            mouse("mouseMoved", x + 10 * step, y + 5 * step, buttons=1)
        mouse("mouseReleased", x + 60, y + 30)
        turned = browser.run("orbeqView.state()")
        assert turned["az"] == pytest.approx(-0.5 + 0.6, abs=1e-6) and turned["el"] == pytest.approx(
            0.6, abs=1e-6
        )
        after = canvas_pixels(browser)
        changed = np.any(before != after, axis=2).mean()
        assert changed > 0.01, changed

        drawn = lambda p: np.any(np.abs(p.astype(int) - 252) > 6, axis=2).sum()  # noqa: E731 - not background
        mouse("mouseWheel", x, y, deltaX=0, deltaY=-300)
        zoomed = browser.run("orbeqView.state()")
        assert zoomed["zoom"] > 1.3
        bigger = canvas_pixels(browser)
        assert np.any(bigger != after, axis=2).mean() > 0.01
        assert drawn(bigger) > 1.3 * drawn(after)


@needs_chromium
@pytest.mark.timeout(300)
def test_switching_tabs_hides_other_tabs_results_and_the_page_says_where_an_answer_came_from(
    tmp_path, browser
):
    with server(tmp_path) as url:
        browser.open(url + "/")
        first = browser.run("solved('form-rigid-body', {})")
        assert "computed now" in first["status"], first["status"]
        again = browser.run(
            "(async () => { const o = await solved('form-rigid-body', {});"
            " o.origin = document.querySelector('#origin').textContent; return o; })()"
        )
        assert "served from the store" in again["status"] and again["origin"].startswith(
            "served from the store"
        )
        seen = browser.run(
            "(async () => { const visible = () => ({results: !document.querySelector('#results-section').hidden,"
            " atlas: !document.querySelector('#atlas-section').hidden, status: document.querySelector('#status').textContent,"
            " request: document.querySelector('#request-json').textContent});"
            ' const tab = t => document.querySelector(`#tabs button[data-tab="${t}"]`).click();'
            " tab('two-body'); const other = visible(); tab('atlas'); const atlas = visible();"
            " tab('rigid-body'); const back = visible(); return {other, atlas, back}; })()"
        )
        assert seen["other"] == {"results": False, "atlas": False, "status": "", "request": ""}
        assert seen["atlas"] == {"results": False, "atlas": False, "status": "", "request": ""}
        assert seen["back"]["results"] and seen["back"]["status"] == again["status"]
        assert seen["back"]["request"].startswith("POST /v1/rigid-body/equilibria\n")
        two = browser.run("solved('form-two-body', {})")
        assert two["status"].startswith("answered")
        assert browser.run(
            "(async () => { document.querySelector('#tabs button[data-tab=\"rigid-body\"]').click();"
            " return document.querySelector('#results-section').hidden; })()"
        )

"""POST /v1/chain/figure without a browser: one panel per listed equilibrium, the hinges where the geometry puts them.

The hinge points are placed here independently of the drawing code, from the request and the JSON answer's
matrices (p_(i+1) = p_i + R_i next_i - R_(i+1) prev_(i+1), centres relative to the centre of mass), and compared
with the pixels of the SVG: every hinge ring and body centre of a panel must be one common scale times (X, -Z).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from fractions import Fraction

import numpy as np
import pytest
from fastapi.testclient import TestClient

from schemas.chain import WORKED_EXAMPLE
from service.app import create_app
from service.settings import Settings

SVG = "{http://www.w3.org/2000/svg}"

THREE_PLANAR = {
    "bodies": [
        {"mass": 1, "inertia": {"A": "1/10", "B": "1/3", "C": "2/5"}, "next": [1, 0, "1/4"]},
        {
            "mass": 3,
            "inertia": {"A": "1/4", "B": 1, "C": "6/5"},
            "prev": [-1, 0, "-1/3"],
            "next": ["3/2", 0, 0],
        },
        {"mass": 2, "inertia": {"A": "1/5", "B": "1/2", "C": "3/5"}, "prev": [-1, 0, "1/2"]},
    ],
    "planar": True,
}
"""Seed 000's chain with hinge points off the x axes (in the orbital plane): the general planar geometry."""


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("chain-figure") / "orbeq.sqlite3"
    settings = Settings.from_env().with_(db_path=db, store_results=False)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def panels(svg: str) -> list[ET.Element]:
    return [g for g in ET.fromstring(svg).iter(f"{SVG}g") if g.get("class") == "spatial-panel"]


def placed(request: dict, mats: list) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Centres (relative to the centre of mass) and hinges of the chain at these matrices, orbital X, Y, Z."""
    bodies = request["bodies"]
    R = [np.array(M, float) for M in mats]
    vec = lambda v: np.array([float(Fraction(str(x))) for x in v])  # noqa: E731
    p = [np.zeros(3)]
    for i in range(len(bodies) - 1):
        p.append(p[-1] + R[i] @ vec(bodies[i]["next"]) - R[i + 1] @ vec(bodies[i + 1]["prev"]))
    m = np.array([float(Fraction(str(b["mass"]))) for b in bodies])
    mean = sum(mi * pi for mi, pi in zip(m, p)) / m.sum()
    centres = [q - mean for q in p]
    hinges = [centres[i] + R[i] @ vec(bodies[i]["next"]) for i in range(len(bodies) - 1)]
    for i, h in enumerate(hinges):  # the hinge is shared: body i + 1 reaches it too
        assert np.allclose(h, centres[i + 1] + R[i + 1] @ vec(bodies[i + 1]["prev"]))
    return centres, hinges


def drawn_points(panel: ET.Element) -> tuple[dict[str, np.ndarray], list[np.ndarray]]:
    """Pixel positions of each body's centre dot (by its label) and of the hinge rings."""
    centres = {}
    for g in panel.iter(f"{SVG}g"):
        if g.get("class") == "body":
            dot = [c for c in g.iter(f"{SVG}circle") if c.get("r") == "2.2"]
            assert len(dot) == 1
            centres[g.get("data-body")] = np.array([float(dot[0].get("cx")), float(dot[0].get("cy"))])
    hinges = [
        np.array([float(c.get("cx")), float(c.get("cy"))])
        for c in panel.iter(f"{SVG}circle")
        if c.get("class") == "hinge"
    ]
    return centres, hinges


def check_geometry(request: dict, answer: dict, svg: str) -> int:
    """Every panel's hinges and centres at one common scale times (X, -Z) from body 1's centre; panels checked."""
    scale = None
    checked = 0
    for panel in panels(svg):
        (ref,) = panel.get("data-refs").split()
        kind, k = ref.split("/")
        assert kind == "equilibria"
        centres, hinges = placed(request, answer["equilibria"][int(k)]["direction_cosines"])
        px_centres, px_hinges = drawn_points(panel)
        assert len(px_hinges) == len(hinges) == len(request["bodies"]) - 1
        origin = px_centres["1"]
        want = [c - centres[0] for c in centres[1:]] + [h - centres[0] for h in hinges]
        got = [px_centres[str(i + 1)] - origin for i in range(1, len(centres))] + [
            h - origin for h in px_hinges
        ]
        for w, g in zip(want, got):
            target = np.array([w[0], -w[2]])
            if scale is None and np.linalg.norm(target) > 1e-6:
                scale = float(np.linalg.norm(g) / np.linalg.norm(target))
            assert scale is not None and np.allclose(g, scale * target, atol=0.02), (ref, w, g)
        checked += 1
    return checked


@pytest.mark.parametrize("request_body", [WORKED_EXAMPLE, THREE_PLANAR], ids=["two-rods", "three-off-axis"])
def test_one_panel_per_equilibrium_and_the_hinges_in_place(client, request_body):
    answer = client.post("/v1/chain/equilibria", json=request_body).json()
    r = client.post(
        "/v1/chain/figure", json={**request_body, "which": "all", "merge": False, "max_panels": 600}
    )
    assert r.status_code == 200 and r.headers["content-type"].startswith("image/svg+xml")
    assert answer["complete"] and answer["count"] > 0
    assert len(panels(r.text)) == answer["count"]
    assert check_geometry(request_body, answer, r.text) == answer["count"]


def test_which_and_max_panels(client):
    answer = client.post("/v1/chain/equilibria", json=WORKED_EXAMPLE).json()
    stable = sum(e["stability"]["verdict"] == "stable" for e in answer["equilibria"])
    r = client.post("/v1/chain/figure", json={**WORKED_EXAMPLE, "which": "stable", "merge": False})
    assert len(panels(r.text)) == stable == 4
    r = client.post(
        "/v1/chain/figure", json={**WORKED_EXAMPLE, "which": "all", "merge": False, "max_panels": 5}
    )
    assert len(panels(r.text)) == 5 and "showing 5 of 16" in r.text


def test_one_spatial_body_with_a_tensor(client):
    """One body (spatial, no hinge): 24 panels unmerged, none with a hinge; its box along the tensor's axes."""
    body = {"bodies": [{"mass": 2, "inertia_tensor": [[30, 1, 0], [1, 40, "1/2"], [0, "1/2", 50]]}]}
    r = client.post("/v1/chain/figure", json={**body, "which": "all", "merge": False})
    assert r.status_code == 200
    drawn = panels(r.text)
    assert len(drawn) == 24 and all(not drawn_points(p)[1] for p in drawn)
    assert "principal axes" in r.text


def test_out_of_budget_is_413_and_bad_options_422(client):
    spatial_three = {
        "bodies": [
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "next": [1, 0, 0]},
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "prev": [-1, 0, 0], "next": [1, 0, 0]},
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "prev": [-1, 0, 0]},
        ]
    }
    r = client.post("/v1/chain/figure", json=spatial_three)
    assert r.status_code == 413 and r.json()["use"] == "/v1/jobs"
    assert client.post("/v1/chain/figure", json={**WORKED_EXAMPLE, "which": "some"}).status_code == 422
    assert client.post("/v1/chain/figure", json={**WORKED_EXAMPLE, "max_panels": 0}).status_code == 422


def test_a_free_body_draws_its_family_members(client):
    """A chain whose body 2 has B = C about its hinge axis (seed 001's D3 = 0): no isolated equilibrium; each family
    member the answer gives is drawn, the families without a member are said to be left out."""
    body = {
        "bodies": [
            {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "next": [1, 0, 0]},
            {"mass": 60, "inertia": {"A": 20, "B": 40, "C": 40}, "prev": [-2, 0, 0]},
        ]
    }
    answer = client.post("/v1/chain/equilibria", json=body).json()
    with_member = sum(f["member"] is not None for f in answer["families"])
    assert answer["count"] == 0 and 0 < with_member < len(answer["families"])
    r = client.post("/v1/chain/figure", json={**body, "which": "all", "merge": False, "max_panels": 600})
    drawn = panels(r.text)
    assert len(drawn) == with_member
    assert all(p.get("data-refs").startswith("families/") for p in drawn)
    assert f"{len(answer['families']) - with_member} families are not drawn" in r.text
    assert "no equilibrium is isolated (proven)" in r.text

"""POST /v1/three-body-planar/equilibria and /figure through the application."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import pytest
from fastapi.testclient import TestClient

from service.app import create_app

ROD = {"A": 0, "B": "1/3", "C": "1/3"}
RODS = {
    "body1": {"mass": 1, "inertia": ROD, "hinge": 1},
    "body2": {"mass": 1, "inertia": ROD, "hinge": -1},
    "body3": {"mass": 1, "inertia": ROD, "hinges": [-1, 1]},
}


@pytest.fixture(scope="module")
def client():
    return TestClient(create_app())


def test_three_rods_answer(client):
    r = client.post("/v1/three-body-planar/equilibria", json=RODS)
    assert r.status_code == 200
    d = r.json()
    assert d["count"] == 56 == len(d["equilibria"]) and d["complete"] is True and d["families"] == []
    assert d["by_group"] == {"11": 8, "12": 8, "13": 4, "14": 4, "15": 8, "16": 8, "17": 8, "18": 8}
    assert d["decomposition"] == {"whole_system_degree": 64, "group_degree_sum": 64, "agree": True}
    assert d["coefficients"]["N"] == ["1", "1", "1/3"]
    for e in d["equilibria"]:
        assert e["group"] in {"11", "12", "13", "14", "15", "16", "17", "18"}
        assert all(-math.pi <= a <= math.pi for a in e["alpha"])
        # seed 000 finds none energy-stable with the rods' spins kept (S has zero rows); with them removed (not
        # degrees of freedom) exactly the four chains along the radius vector (alpha = +-pi/2) are, the rest unstable
        vertical = all(abs(abs(a) - math.pi / 2) < 1e-12 for a in e["alpha"])
        assert e["stability"]["verdict"] in ({"stable", "unstable"} if vertical else {"unstable"})
        for i, a in enumerate(e["alpha"]):
            R = e["direction_cosines"][f"body{i + 1}"]
            assert R[1] == [0.0, 1.0, 0.0]
            assert abs(R[0][0] - math.cos(a)) < 1e-12 and abs(R[2][0] + math.sin(a)) < 1e-12
            assert abs(R[0][2] - math.sin(a)) < 1e-12 and abs(R[2][2] - math.cos(a)) < 1e-12
    assert sum(e["stability"]["verdict"] == "stable" for e in d["equilibria"]) == 4
    g15 = [e for e in d["equilibria"] if e["group"] == "15" and e["sin_alpha"][0] == "1"]
    assert {tuple(e["sin_alpha"]) for e in g15} == {("1", "1/6", "-1/2")}
    assert {e["cos_alpha"][1] for e in g15} == {"sqrt(35)/6", "-sqrt(35)/6"}


def test_two_body_like_limit_with_a_light_middle_body_gives_families(client):
    """A middle body with P3 = 0 and N1 = N2 = 0 (hinges at its centre, A3 = C3): its pitch is free."""
    req = {
        "body1": {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 1},
        "body2": {"mass": 50, "inertia": {"A": 20, "B": 25, "C": 30}, "hinge": -2},
        "body3": {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 1}, "hinges": [0, 0]},
    }
    d = client.post("/v1/three-body-planar/equilibria", json=req).json()
    assert d["count"] == 0 and d["complete"] is True
    assert d["families"] and all(f["dimension"] == 1 for f in d["families"])
    for f in d["families"]:
        assert f["parametrisation"]["sin_alpha"][2] == "t"
        assert set(f) >= {"group", "equations", "sample", "sample_direction_cosines"}
        assert (
            f["stability"]["verdict"] == "undetermined" and "planar" in f["stability"]["evidence"]["reason"]
        )


def test_exact_strings_and_decimals_are_accepted(client):
    req = {**RODS, "body1": {"mass": "1.0", "inertia": {"A": "0.1", "B": "1/3", "C": "0.3"}, "hinge": "1"}}
    d = client.post("/v1/three-body-planar/equilibria", json=req)
    assert d.status_code == 200 and d.json()["complete"] is True


@pytest.mark.parametrize(
    "patch,loc",
    [
        ({"body1": {"mass": 0, "inertia": ROD, "hinge": 1}}, ["body", "body1", "mass"]),
        ({"body1": {"mass": -2, "inertia": ROD, "hinge": 1}}, ["body", "body1", "mass"]),
        (
            {"body2": {"mass": 1, "inertia": {"A": 3, "B": 1, "C": 1}, "hinge": 1}},
            ["body", "body2", "inertia"],
        ),
        (
            {"body2": {"mass": 1, "inertia": {"A": -1, "B": 1, "C": 1}, "hinge": 1}},
            ["body", "body2", "inertia"],
        ),
        ({"body3": {"mass": 1, "inertia": ROD, "hinges": [1]}}, ["body", "body3", "hinges"]),
        ({"body3": {"mass": 1, "inertia": ROD, "hinges": [1, 2], "x": 1}}, ["body", "body3", "x"]),
        ({"body1": {"mass": "nan", "inertia": ROD, "hinge": 1}}, ["body", "body1", "mass"]),
        ({"body1": {"mass": 1, "inertia": ROD, "hinge": "1/0"}}, ["body", "body1", "hinge"]),
        ({"extra": 1}, ["body", "extra"]),
    ],
)
def test_invalid_input_is_a_field_level_422(client, patch, loc):
    r = client.post("/v1/three-body-planar/equilibria", json={**RODS, **patch})
    assert r.status_code == 422
    assert any(e["loc"][: len(loc)] == loc for e in r.json()["detail"]), r.json()


def test_degenerate_inputs_never_fail(client):
    point = {"A": 0, "B": 0, "C": 0}
    for hinges in ([0, 0], [1, 1], [0, 2]):
        req = {
            "body1": {"mass": 1, "inertia": point, "hinge": 0},
            "body2": {"mass": 2, "inertia": {"A": 1, "B": 1, "C": 1}, "hinge": 0},
            "body3": {"mass": 3, "inertia": point, "hinges": hinges},
        }
        r = client.post("/v1/three-body-planar/equilibria", json=req)
        assert r.status_code == 200
        assert r.json()["complete"] is True
        f = client.post("/v1/three-body-planar/figure", json=req)
        assert f.status_code == 200 and f.text.startswith("<svg")


def test_figure_is_svg_with_one_panel_per_distinct_configuration(client):
    r = client.post("/v1/three-body-planar/figure", json=RODS)
    assert r.status_code == 200 and r.headers["content-type"].startswith("image/svg+xml")
    root = ET.fromstring(r.text)
    panels = root.findall(".//{http://www.w3.org/2000/svg}g[@class='panel']")
    # identical end rods: swapping bodies 1 and 2 draws the same picture, so 56 equilibria give 28 panels
    assert len(panels) == 28
    texts = "".join(t.text or "" for t in root.iter("{http://www.w3.org/2000/svg}text"))
    assert "X  velocity" in texts and "Z  radius vector" in texts and "group (15)" in texts
    r = client.post("/v1/three-body-planar/figure", json={**RODS, "merge": False, "columns": 8})
    assert len(ET.fromstring(r.text).findall(".//{http://www.w3.org/2000/svg}g[@class='panel']")) == 56

"""`feasible` on every physical equilibrium, `feasibility` on the answer, `feasible_only` in the request.

The independent check: the bodies rebuilt here from the request and the answer's matrices (centres from the hinge
points, written out again), and the deepest point common to two boxes found by a linear programme
(mechanics.core.geometry.feasibility.deepest_common_depth), not by the separating-axis test the service uses.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from fastapi.testclient import TestClient

from mechanics.core.geometry.feasibility import Box, Placed, deepest_common_depth
from schemas.chain import WORKED_EXAMPLE
from schemas.two_body import DIMENSIONLESS_EXAMPLE, PHYSICAL_EXAMPLE
from service.app import create_app

TWO = "/v1/two-body/equilibria"
CHAIN = "/v1/chain/equilibria"


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(), raise_server_exceptions=False) as c:
        yield c


@pytest.fixture(scope="module")
def example(client):
    r = client.post(TWO, json=PHYSICAL_EXAMPLE)
    assert r.status_code == 200
    return r.json()


def _sides(body) -> list[float]:
    m = float(body["mass"])
    A, B, C = (float(body["inertia"][k]) for k in "ABC")
    return [math.sqrt(6 * s / m) for s in (B + C - A, A + C - B, A + B - C)]


def _oracle_two_body(req, e) -> bool:
    """Feasible by the linear programme: no point deeper than 1e-6 x the largest half size inside both boxes."""
    R1, R2 = (np.asarray(e["direction_cosines"][b]) for b in ("body1", "body2"))
    a1, a2 = float(req["body1"]["hinge"]), float(req["body2"]["hinge"])
    halves = [tuple(s / 2 for s in _sides(req[b])) for b in ("body1", "body2")]
    hinge = a1 * R1[:, 0]  # body 1's centre at the origin
    c2 = hinge - a2 * R2[:, 0]
    depth = deepest_common_depth(Placed(Box(halves[0]), R1, np.zeros(3)), Placed(Box(halves[1]), R2, c2))
    tol = 1e-6 * max(max(h) for h in halves)
    assert abs(depth - tol) > 1e-9, "too close to the tolerance to tell"
    return depth <= tol


def test_every_physical_equilibrium_is_decided_and_agrees_with_the_linear_programme(example):
    f = example["feasibility"]
    assert [s["kind"] for s in f["shapes"]] == ["equivalent box"] * 2
    for s, b in zip(f["shapes"], ("body1", "body2")):
        assert np.allclose(s["box"], _sides(PHYSICAL_EXAMPLE[b]))
    verdicts = [e["feasible"] for e in example["equilibria"]]
    assert all(v in (True, False) for v in verdicts)
    assert f["feasible_count"] == sum(verdicts) and 0 < f["feasible_count"] < example["count"]
    for e in example["equilibria"][::7]:
        assert e["feasible"] == _oracle_two_body(PHYSICAL_EXAMPLE, e)


@pytest.mark.parametrize("select", ["all", "stable", "not-unstable"])
def test_feasible_only_lists_the_feasible_ones_passing_select(client, example, select):
    r = client.post(TWO, json={**PHYSICAL_EXAMPLE, "select": select, "feasible_only": True})
    assert r.status_code == 200
    d = r.json()
    verdict_ok = {
        "all": lambda v: True,
        "stable": lambda v: v == "stable",
        "not-unstable": lambda v: v != "unstable",
    }
    expected = [
        e for e in example["equilibria"] if e["feasible"] and verdict_ok[select](e["stability"]["verdict"])
    ]
    assert d["equilibria"] == expected and d["listed"] == len(expected)
    assert d["count"] == example["count"] and d["feasibility"]["feasible_only"]
    assert d["feasibility"]["feasible_count"] == example["feasibility"]["feasible_count"]
    assert "feasible_only" not in d["parameters"]["input"] and "select" not in d["parameters"]["input"]


def test_hinges_inside_both_boxes_make_every_orientation_infeasible(client):
    # 4 m x 2 m x 2 m boxes hinged 1 m from their centres: the hinge lies inside both
    cube = {"mass": 6, "inertia": {"A": 3, "B": 8, "C": 10}, "shape": {"box": [4, 2, 2]}}
    body = {
        "body1": {**cube, "hinge": 1},
        "body2": {**cube, "inertia": {"A": 4, "B": 9, "C": 11}, "hinge": -1},
    }
    d = client.post(TWO, json=body).json()
    assert d["count"] > 0 and d["feasibility"]["feasible_count"] == 0
    assert all("hinge" in s["note"] for s in d["feasibility"]["shapes"])
    assert client.post(TWO, json={**body, "feasible_only": True}).json()["equilibria"] == []
    assert all(
        s.get("note") is None for s in client.post(TWO, json=PHYSICAL_EXAMPLE).json()["feasibility"]["shapes"]
    )


def test_small_boxes_on_long_hinges_are_always_feasible(client):
    body = {
        "body1": {**PHYSICAL_EXAMPLE["body1"], "shape": {"box": ["1/10", "1/10", "1/10"]}},
        "body2": {
            **PHYSICAL_EXAMPLE["body2"],
            "shape": {"cylinder": {"radius": "0.05", "length": "0.1", "axis": "x"}},
        },
    }
    d = client.post(TWO, json=body).json()
    assert [s["kind"] for s in d["feasibility"]["shapes"]] == ["box", "cylinder"]
    assert d["feasibility"]["shapes"][1]["cylinder"] == {"radius": 0.05, "length": 0.1, "axis": "x"}
    assert d["feasibility"]["feasible_count"] == d["count"] and all(e["feasible"] for e in d["equilibria"])


def test_dimensionless_input_has_no_geometry(client):
    d = client.post(TWO, json={**DIMENSIONLESS_EXAMPLE, "select": "stable"}).json()
    assert d["feasibility"] is None and all(e["feasible"] is None for e in d["equilibria"])
    r = client.post(TWO, json={**DIMENSIONLESS_EXAMPLE, "feasible_only": True})
    assert r.status_code == 422 and "no geometry" in r.text


def test_a_plate_has_no_equivalent_box(client):
    rod = {"mass": 2, "inertia": {"A": 1, "B": 2, "C": 3}, "hinge": -2}  # a flat plate: A + B = C
    body = {"body1": PHYSICAL_EXAMPLE["body1"], "body2": rod}
    d = client.post(TWO, json=body).json()
    assert d["feasibility"]["shapes"][1]["kind"] is None and "plate" in d["feasibility"]["shapes"][1]["note"]
    assert d["feasibility"]["feasible_count"] is None and all(e["feasible"] is None for e in d["equilibria"])
    r = client.post(TWO, json={**body, "feasible_only": True})
    assert r.status_code == 422 and "body2 has no equivalent box" in r.text
    shaped = {**rod, "shape": {"cylinder": {"radius": "0.1", "length": 3, "axis": "x"}}}
    r = client.post(TWO, json={"body1": PHYSICAL_EXAMPLE["body1"], "body2": shaped, "feasible_only": True})
    assert r.status_code == 200 and all(e["feasible"] for e in r.json()["equilibria"])


@pytest.mark.parametrize(
    "shape",
    [
        {"box": [1, 2]},
        {"box": [1, 0, 1]},
        {"cylinder": {"radius": 1, "length": -1, "axis": "x"}},
        {},
        {"sphere": 1},
    ],
)
def test_bad_shapes_are_422(client, shape):
    body = {**PHYSICAL_EXAMPLE, "body1": {**PHYSICAL_EXAMPLE["body1"], "shape": shape}}
    assert client.post(TWO, json=body).status_code == 422


def _oracle_chain(req, e) -> bool:
    bodies = req["bodies"]
    placed, centre = [], np.zeros(3)
    for i, (b, R) in enumerate(zip(bodies, e["direction_cosines"])):
        R = np.asarray(R)
        if i:
            centre = centre + np.asarray(e["direction_cosines"][i - 1]) @ np.asarray(
                bodies[i - 1]["next"], float
            )
            centre = centre - R @ np.asarray(b["prev"], float)
        placed.append(Placed(Box(tuple(s / 2 for s in _sides(b))), R, centre))
    for i in range(len(placed)):
        for j in range(i + 1, len(placed)):
            tol = 1e-6 * max(max(placed[k].shape.half) for k in (i, j))
            if deepest_common_depth(placed[i], placed[j]) > tol:
                return False
    return True


def test_chain_feasibility_agrees_with_the_linear_programme(client):
    # the worked example's rods: the equivalent boxes (4.2 m long) hold the hinges 1 m from their centres
    d = client.post(CHAIN, json=WORKED_EXAMPLE).json()
    assert d["feasibility"]["feasible_count"] == 0
    long_arms = {
        "bodies": [
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "next": [3, 0, 0]},
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-3, 0, 0], "next": [0, 0, 2]},
            {"mass": 2, "inertia": {"A": 3, "B": 4, "C": 5}, "prev": [3, 0, 0]},
        ],
        "planar": True,
    }
    d = client.post(CHAIN, json=long_arms).json()
    assert d["feasibility"]["feasible_count"] is not None
    for e in d["equilibria"]:
        assert e["feasible"] == _oracle_chain(long_arms, e)
    only = client.post(CHAIN, json={**long_arms, "feasible_only": True}).json()
    assert only["equilibria"] == [e for e in d["equilibria"] if e["feasible"]]


def test_chain_tensor_body_uses_its_principal_axes(client):
    diagonal = {
        "bodies": [
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "next": [3, 0, 0]},
            {"mass": 1, "inertia_tensor": [[1, 0, 0], [0, 2, 0], [0, 0, 2]], "prev": [-3, 0, 0]},
        ],
        "planar": True,
    }
    d = client.post(CHAIN, json=diagonal).json()
    for e in d["equilibria"]:
        assert e["feasible"] == _oracle_chain(
            {
                "bodies": [
                    diagonal["bodies"][0],
                    {**diagonal["bodies"][1], "inertia": {"A": 1, "B": 2, "C": 2}},
                ]
            },
            e,
        )
    rod = {"mass": 1, "inertia_tensor": [[0, 0, 0], [0, 1, 0], [0, 0, 1]], "prev": [-3, 0, 0]}
    r = client.post(
        CHAIN, json={"bodies": [diagonal["bodies"][0], rod], "planar": True, "feasible_only": True}
    )
    assert r.status_code == 422 and "body 2 has no equivalent box" in r.text

"""POST /v1/atlas over fields of a chain description: each point is the /v1/chain/equilibria answer at that point;
a grid that does not fit the synchronous budget is 413 (and runs as a job); fields that are not the chain's are 422."""

from __future__ import annotations

import copy
from collections import Counter
from fractions import Fraction

import pytest
from fastapi.testclient import TestClient
from servers import ended_job

from mechanics.chain.atlas import chain_model
from schemas.chain import WORKED_EXAMPLE, ChainRequest
from service.app import create_app
from service.settings import Settings

ATLAS = {
    "model": "chain",
    "chain": WORKED_EXAMPLE,
    "sweep": [
        {"name": "bodies[1].mass", "from": "1/2", "to": 3, "steps": 3},
        {"name": "bodies[0].next[2]", "from": 0, "to": "1/2", "steps": 2},
    ],
    "refine": 0,
    "probe": False,
}
"""Two rods end to end in the orbital plane: the second rod's mass, and the first's hinge moved off its x axis."""


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("chain-atlas") / "orbeq.sqlite3"
    settings = Settings(db_path=db, sync_budget_seconds=60.0, poll_seconds=0.2, store_results=False)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def at(chain: dict, values: dict[str, str]) -> dict:
    """The chain description with the swept fields set (paths bodies[i].mass, bodies[i].next[k], ...)."""
    out = copy.deepcopy(chain)
    for path, v in values.items():
        body, field = path.split(".", 1)
        b = out["bodies"][int(body[len("bodies[") : -1])]
        if "[" in field:
            name, k = field[:-1].split("[")
            b[name][int(k)] = v
        else:
            b[field] = v
    return out


def test_every_point_is_the_equilibria_answer(client):
    r = client.post("/v1/atlas", json=ATLAS)
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["model"] == "chain" and d["shape"] == [3, 2] and len(d["points"]) == 6
    assert [s["units"] for s in d["sweep"]] == ["kg", "m"]
    assert d["fixed"]["bodies[0].mass"] == "1" and d["fixed"]["planar"] == "1"
    for p in d["points"]:
        answer = client.post("/v1/chain/equilibria", json=at(WORKED_EXAMPLE, p["exact"])).json()
        assert p["count"] == answer["count"] and p["complete"] == answer["complete"]
        assert p["complex_count"] == answer["complex_count"] and p["families"] == len(answer["families"])
        verdicts = Counter(e["stability"]["verdict"] for e in answer["equilibria"])
        assert {k: v for k, v in p["by_verdict"].items() if v} == dict(verdicts)


def test_a_point_that_is_no_body_is_excluded(client):
    body = {**ATLAS, "sweep": [{"name": "bodies[0].inertia.A", "from": 1, "to": 5, "steps": 2}]}
    d = client.post("/v1/atlas", json=body).json()
    assert d["points"][0]["count"] == 16 and d["points"][0]["excluded"] is None
    assert d["points"][1]["excluded"] and "triangle" in d["points"][1]["excluded"]


def test_the_leaves_describe_the_same_chain():
    """The fields an atlas fixes rebuild the request's chain exactly (the tensor symmetric, hinges by body)."""
    req = ChainRequest.model_validate(
        {
            "bodies": [
                {
                    "mass": 2,
                    "inertia_tensor": [[30, 1, 0], [1, 40, "1/2"], [0, "1/2", 50]],
                    "next": [1, "1/3", 0],
                },
                {"mass": 3, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-1, 0, "1/7"]},
            ]
        }
    )
    model = chain_model(req.leaves())
    assert not model.planar and model.bodies[0].inertia == tuple(tuple(row) for row in req.bodies[0].tensor())
    assert model.bodies[0].next == (1, Fraction(1, 3), 0) and model.bodies[1].prev == (-1, 0, Fraction(1, 7))
    assert model.bodies[0].prev is None and model.bodies[1].next is None


@pytest.mark.parametrize(
    "change, words",
    [
        ({"sweep": [{"name": "bodies[2].mass", "from": 1, "to": 2, "steps": 2}]}, "not a numeric field"),
        ({"sweep": [{"name": "bodies[0].prev[0]", "from": 1, "to": 2, "steps": 2}]}, "not a numeric field"),
        ({"sweep": [{"name": "planar", "from": 0, "to": 1, "steps": 2}]}, "not a numeric field"),
        ({"fixed": {"m1": 1}}, "give no fixed"),
        ({"chain": None}, "go together"),
        ({"model": "rigid-body"}, "go together"),
    ],
)
def test_bad_chain_atlases_are_422(client, change, words):
    r = client.post("/v1/atlas", json={**ATLAS, **change})
    assert r.status_code == 422 and words in r.text, r.text


def test_symmetric_tensor_field_named_once(client):
    chain = {"bodies": [{"mass": 2, "inertia_tensor": [[30, 1, 0], [1, 40, 0], [0, 0, 50]]}]}
    body = {
        **ATLAS,
        "chain": chain,
        "sweep": [{"name": "bodies[0].inertia_tensor[1][0]", "from": 0, "to": 1, "steps": 2}],
    }
    r = client.post("/v1/atlas", json=body)
    assert r.status_code == 422 and "inertia_tensor[0][1]" in r.text


def test_a_grid_over_the_budget_is_413_then_a_job(client):
    """2000 planar two-rod points pass the 60 s budget: 413 (the chain's cost model says about 0.5 s a point, times
    the machine's calibrated speed factor, so the grid is large enough to be over it on a fast machine too); spatial
    four bodies (no engine reaches them) are refused even as a job; a small grid as a job gives the synchronous
    answer."""
    masses = [
        {"name": "bodies[1].mass", "from": 1, "to": 50, "steps": 50},
        {"name": "bodies[0].mass", "from": 1, "to": 40, "steps": 40},
    ]
    big = {**ATLAS, "sweep": masses}
    r = client.post("/v1/atlas", json=big)
    assert r.status_code == 413 and r.json()["use"] == "/v1/jobs", r.text
    rod = {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}}
    spatial = {
        "bodies": [
            {**rod, "next": [1, 0, 0]},
            {**rod, "prev": [-1, 0, 0], "next": [1, 0, 0]},
            {**rod, "prev": [-1, 0, 0], "next": [1, 0, 0]},
            {**rod, "prev": [-1, 0, 0]},
        ]
    }
    far = {**ATLAS, "chain": spatial, "sweep": [{"name": "bodies[1].mass", "from": 1, "to": 2, "steps": 2}]}
    assert client.post("/v1/atlas", json=far).status_code == 413
    assert client.post("/v1/jobs", json={"path": "/v1/atlas", "request": far}).status_code == 413
    small = {**ATLAS, "sweep": [ATLAS["sweep"][0]]}
    job = client.post("/v1/jobs", json={"path": "/v1/atlas", "request": small})
    assert job.status_code == 202, job.text
    state = ended_job(client, job.json()["id"], 180)
    assert state["state"] == "done", state
    direct = client.post("/v1/atlas", json=small).json()
    assert [p["count"] for p in state["result"]["points"]] == [p["count"] for p in direct["points"]]


def test_equal_moments_are_probed_and_named(client):
    """One body, B swept across C = 40 on a grid that misses it: the probe solves at B = C (families) and names it."""
    body = {
        "model": "chain",
        "chain": {"bodies": [{"mass": 1, "inertia": {"A": 30, "B": 35, "C": 40}}]},
        "sweep": [{"name": "bodies[0].inertia.B", "from": 35, "to": 45, "steps": 2}],
        "refine": 0,
    }
    d = client.post("/v1/atlas", json=body).json()
    assert [p["count"] for p in d["points"]] == [24, 24]
    named = {b["name"]: b["values"] for b in d["bifurcations"]}
    assert named.get("bodies[0].inertia.B = bodies[0].inertia.C") == ["40"], d["bifurcations"]
    (point,) = [b for b in d["boundaries"] if b["kind"] == "point"]
    assert point["interval"] == ["40", "40"] and point["counts"] == [0, 0] and min(point["families"]) > 0

"""The split and the directions engines over HTTP (issue 27: hinges anywhere, and everything downstream on their
answers): a body hinged at its centre of mass on a bus with products of inertia, and a cube bus hinged off its centre
with a boom on its axis. Both were 413 or incomplete before session 25. The answer, `select`, the figure and a job."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import Counter
from fractions import Fraction as F

import numpy as np
import pytest
from fastapi.testclient import TestClient
from servers import ended_job

from service.app import create_app
from service.settings import Settings

BUS = {
    "mass": 2000,
    "inertia_tensor": [[1500, "3/2", -2], ["3/2", 1700, 1], [-2, 1, 2100]],
    "next": [1, "1/2", "-1/3"],
}
ARM = {"mass": 10, "inertia_tensor": [[20, 3, 1], [3, 31, -2], [1, -2, 44]], "prev": [0, 0, 0]}
"""Products of inertia, hinged at its centre of mass."""
CUBE_BUS = {"mass": 1000, "inertia": {"A": 400, "B": 400, "C": 400}, "next": ["1/2", "1/3", "1/2"]}
U = (1, 2, 2)
"""The tilted boom's axis (|U|^2 = 9): moment 1/4 about it, 20 across."""
BOOM = {"mass": 10, "inertia": {"A": "1/2", "B": 40, "C": 40}, "prev": [-2, 0, 0]}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("chain-split") / "orbeq.sqlite3"
    settings = Settings.from_env().with_(db_path=db, store_results=False)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def test_an_arm_hinged_at_its_centre_is_complete(client):
    """576 = 24 x 24, complete by the degree; 16 energy-stable (4 x 4), and `select: stable` lists just those."""
    chain = {"bodies": [BUS, ARM]}
    a = client.post("/v1/chain/equilibria", json=chain).json()
    assert a["count"] == a["complex_count"] == a["degree"] == 576 and a["complete"]
    assert "degree 576: no solution is missing" in a["certificate"]["statement"]
    assert any("hinged at its centre of mass" in n for n in a["notes"])
    verdicts = Counter(e["stability"]["verdict"] for e in a["equilibria"])
    assert verdicts["stable"] == 16
    s = client.post("/v1/chain/equilibria", json={**chain, "select": "stable"}).json()
    assert s["count"] == 576 and s["listed"] == len(s["equilibria"]) == 16
    for e in s["equilibria"]:
        R1, R2 = (np.array(M) for M in e["direction_cosines"])
        assert np.allclose(R1 @ R1.T, np.eye(3), atol=1e-9) and np.allclose(R2 @ R2.T, np.eye(3), atol=1e-9)


def test_a_cube_bus_with_a_boom_answers_every_family(client):
    """Every body turns freely about its own axis: 24 families, each with a member and a verdict, proven listed; the
    figure draws the families' members; a job gives the same answer."""
    chain = {"bodies": [CUBE_BUS, BOOM]}
    r = client.post("/v1/chain/equilibria", json=chain)
    assert r.status_code == 200, r.text[:300]
    a = r.json()
    assert a["count"] == 0 and len(a["families"]) == 24 and a["isolated_complete"] and not a["complete"]
    assert any(n.startswith("every family is listed (proven)") for n in a["notes"])
    for f in a["families"]:
        assert f["dimension"] == 2 and f["member_direction_cosines"] is not None
        assert f["stability"]["verdict"] in {"stable", "linearly_stable", "unstable", "undetermined"}
    assert Counter(f["stability"]["verdict"] for f in a["families"])["stable"] >= 1
    figure = client.post("/v1/chain/figure", json=chain)
    assert figure.status_code == 200 and ET.fromstring(figure.text).tag.endswith("svg")
    job = client.post("/v1/jobs", json={"path": "/v1/chain/equilibria", "request": chain})
    assert job.status_code == 202, job.text
    state = ended_job(client, job.json()["id"], 120)
    assert state["state"] == "done", state
    assert [f["member"] for f in state["result"]["families"]] == [f["member"] for f in a["families"]]


def test_a_cube_bus_between_two_booms_answers_synchronously(client):
    """Three bodies that all turn freely (413 before session 26): a boom, a cube bus hinged at two opposite points,
    a tilted boom. 120 families, proven listed, each with a member and a verdict, synchronously."""
    boom = {"mass": 10, "inertia": {"A": "1/2", "B": 40, "C": 40}, "next": [2, 0, 0]}
    bus = {**CUBE_BUS, "prev": ["1/2", "1/3", "1/2"], "next": ["-1/2", "-1/3", "-1/2"]}
    tilted = {
        "mass": 5,
        "inertia_tensor": [
            [str(20 * (a == b) + (F(1, 4) - 20) * U[a] * U[b] / 9) for b in range(3)] for a in range(3)
        ],
        "prev": [-1, -2, -2],
    }
    chain = {"bodies": [boom, bus, tilted]}
    r = client.post("/v1/chain/equilibria", json=chain)
    assert r.status_code == 200, r.text[:300]
    a = r.json()
    assert a["count"] == 0 and len(a["families"]) == 120 and a["isolated_complete"]
    assert any("8 branches" in n for n in a["notes"])
    stable = [f for f in a["families"] if f["stability"]["verdict"] == "stable"]
    assert stable and all(f["member_direction_cosines"] is not None for f in a["families"])

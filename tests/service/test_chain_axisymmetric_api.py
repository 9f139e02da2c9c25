"""A body with B = C hinged on its x axis (seed 001's D3 = 0) in a chain: the families of /v1/two-body/equilibria."""

from __future__ import annotations

import numpy as np
import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("chain-axisymmetric") / "orbeq.sqlite3"
    settings = Settings.from_env().with_(db_path=db, store_results=False, sync_seconds=120.0)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def test_two_body_preset_with_b_equal_c(client):
    """No isolated equilibrium (proven), the same families with the same members as the two-body endpoint."""
    b1 = {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}}
    b2 = {"mass": 60, "inertia": {"A": 20, "B": 40, "C": 40}}
    theirs = client.post(
        "/v1/two-body/equilibria", json={"body1": {**b1, "hinge": 1}, "body2": {**b2, "hinge": -2}}
    ).json()
    r = client.post(
        "/v1/chain/equilibria", json={"bodies": [{**b1, "next": [1, 0, 0]}, {**b2, "prev": [-2, 0, 0]}]}
    )
    assert r.status_code == 200, r.text
    ours = r.json()
    assert ours["count"] == theirs["count"] == 0 and ours["equilibria"] == []
    assert ours["isolated_complete"] and theirs["isolated_complete"]
    assert not ours["complete"] and not theirs["complete"]
    assert len(ours["families"]) == len(theirs["families"]) > 0
    key = lambda m: tuple(np.round(np.array(m, float), 7) + 0.0)  # noqa: E731
    mine = {key(f["member"]): f["stability"] for f in ours["families"] if f["member"] is not None}
    seed = {key(f["member"]): f["stability"] for f in theirs["families"] if f["member"] is not None}
    # the two-body endpoint also finds exact members of spin families the slice does not cut (mechanics.core.members)
    missing = sum(f["member"] is None for f in ours["families"])
    assert set(mine) <= set(seed) and len(seed) - len(mine) <= missing and len(mine) > 0
    # the same verdict at every member, from two linearisations written apart (mechanics.chain.stability and
    # mechanics.core.linearization), both Routh-reduced about body 2's axis
    assert all(mine[k]["verdict"] == seed[k]["verdict"] for k in mine)
    assert {s["verdict"] for s in mine.values()} == {"stable", "unstable"}
    assert all(
        any("cyclic, Routh-reduced" in r for r in s["evidence"]["removed_coordinates"]) for s in mine.values()
    )
    for f in ours["families"]:
        if f["member"] is not None:
            assert np.allclose(np.array(f["direction_cosines"]).ravel(), f["member"])
            text = f["equations"][
                0
            ]  # the two-body engine's words (the chain goes to it: seed 001's geometry)
            assert "body 2" in text and ("x axis" in text or "x-axes" in text)
    assert any("turns freely" in n for n in ours["notes"])

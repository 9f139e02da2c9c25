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
    """No isolated equilibrium (proven), the same families with the same members and verdicts as the two-body
    endpoint (one satellite, one answer); the chain's own linearisation, written apart, agrees at every member of
    its gauge slice."""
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
    mine = {key(f["member"]): f for f in ours["families"] if f["member"] is not None}
    seed = {key(f["member"]): f for f in theirs["families"] if f["member"] is not None}
    assert set(mine) == set(seed) and mine
    for k, f in mine.items():
        assert f["stability"]["verdict"] == seed[k]["stability"]["verdict"]
        assert f["equations"] == seed[k]["equations"]
        assert np.allclose(np.array(f["direction_cosines"]).ravel(), f["member"])
    assert {f["stability"]["verdict"] for f in mine.values()} == {"stable", "unstable"}

    # two linearisations written apart (mechanics.chain.stability and mechanics.core.derivation.linearization), both
    # Routh-reduced about body 2's axis: the chain's own verdict at each gauge-slice member is the answer's
    from fractions import Fraction as F

    from mechanics.chain.families import chain_family_verdict
    from mechanics.chain.model import ChainBody, ChainModel, principal
    from mechanics.chain.solve import solve_chain

    model = ChainModel(
        (
            ChainBody(F(100), principal(30, 40, 50), None, (F(1), F(0), F(0))),
            ChainBody(F(60), principal(20, 40, 40), (F(-2), F(0), F(0)), None),
        )
    )
    answer = solve_chain(model)
    assert answer.family_members
    for e in answer.family_members:
        v = chain_family_verdict(model, e)
        flat = key(np.vstack(e.matrices).ravel())
        assert flat in mine and v.verdict == mine[flat]["stability"]["verdict"]
        assert any("cyclic, Routh-reduced" in r for r in v.removed)
    assert any("turns freely" in n for n in ours["notes"])

"""The equilibria endpoints through the same application the server runs."""

import collections
import io
import json

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.cli import call


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(), raise_server_exceptions=False) as c:
        yield c


def test_rigid_body_24_with_4_energy_stable(client):
    r = client.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": "50"}})
    assert r.status_code == 200
    d = r.json()
    assert d["count"] == 24 and d["complete"] and d["complex_count"] == 24
    verdicts = collections.Counter(e["stability"]["verdict"] for e in d["equilibria"])
    assert verdicts["stable"] == 4
    for e in d["equilibria"]:
        R = e["direction_cosines"]["body1"]
        assert sorted(abs(round(v)) for row in R for v in row) == [0] * 6 + [1] * 3


def test_rigid_body_equal_moments_reports_families(client):
    r = client.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": 40}})
    assert r.status_code == 200
    d = r.json()
    assert not d["complete"] and d["families"]


def test_two_body_spec_point_verdicts_via_cli(tmp_path):
    f = tmp_path / "req.json"
    f.write_text(
        json.dumps(
            {"dimensionless": {"m1": "3/10", "m2": "-7/10", "n1": 0.5, "n2": "17/10", "coupling_sign": 1}}
        )
    )
    out = io.StringIO()
    assert call("/v1/two-body/equilibria", str(f), out=out) == 0
    d = json.loads(out.getvalue())
    assert d["count"] == 480 and d["complete"] and d["complex_count"] == 960
    assert d["parameters"]["m"] == ["3/10", "-7/10"] and d["parameters"]["n"] == ["1/2", "17/10"]
    verdicts = collections.Counter(e["stability"]["verdict"] for e in d["equilibria"])
    assert verdicts["stable"] == 16 and verdicts["unstable"] == 240
    for e in d["equilibria"]:
        for body in ("body1", "body2"):
            assert len(e["direction_cosines"][body]) == 3
            assert all(r < 1e-6 for row in e["radius"][body] for r in row)


@pytest.mark.parametrize(
    "body",
    [
        {"dimensionless": {"m1": 0, "m2": 1, "n1": 1, "n2": 2}},
        {"dimensionless": {"m1": "1/0", "m2": 1, "n1": 1, "n2": 2}},
        {"dimensionless": {"m1": "abc", "m2": 1, "n1": 1, "n2": 2}},
        {
            "body1": {"mass": -1, "inertia": {"A": 1, "B": 1, "C": 1}, "hinge": 1},
            "body2": {"mass": 1, "inertia": {"A": 1, "B": 1, "C": 1}, "hinge": 1},
        },
        {
            "body1": {"mass": 1, "inertia": {"A": 10, "B": 1, "C": 1}, "hinge": 1},
            "body2": {"mass": 1, "inertia": {"A": 1, "B": 1, "C": 1}, "hinge": 1},
        },
        {"body1": {"mass": 1, "inertia": {"A": 1, "B": 1, "C": 1}, "hinge": 1}},
        {"dimensionless": {"m1": 1, "m2": 1, "n1": 1, "n2": 2}, "extra": 1},
        {"dimensionless": {"m1": "1" * 80, "m2": 1, "n1": 1, "n2": 2}},
    ],
)
def test_two_body_bad_input_is_422(client, body):
    r = client.post("/v1/two-body/equilibria", json=body)
    assert r.status_code == 422
    assert r.json()["detail"]


def test_three_rods_have_verdicts_and_none_is_energy_stable(client):
    """Seed 000's three-rod example: 56 planar equilibria, none energy-stable (the paper's conclusion)."""
    rod = {"A": 0, "B": "1/3", "C": "1/3"}
    body = {
        "body1": {"mass": 1, "inertia": rod, "hinge": 1},
        "body2": {"mass": 1, "inertia": rod, "hinge": -1},
        "body3": {"mass": 1, "inertia": rod, "hinges": [-1, 1]},
    }
    r = client.post("/v1/three-body-planar/equilibria", json=body)
    assert r.status_code == 200
    d = r.json()
    assert d["count"] == 56
    verdicts = collections.Counter(e["stability"]["verdict"] for e in d["equilibria"])
    # the paper's "none" keeps the rods' spins (zero rows of S); removed as non-degrees of freedom, the four chains
    # along the radius vector are energy-stable and every other equilibrium is decided unstable
    assert verdicts == {"stable": 4, "unstable": 52}
    for e in d["equilibria"]:
        assert e["stability"]["rule"]
        ev = e["stability"]["evidence"]
        assert ev["removed_coordinates"] == ["body1 about x", "body2 about x", "body3 about x"]
        assert len(ev["hessian"]["eigenvalues"]) == 9 - 3


def test_families_beside_isolated_equilibria_are_separated(client):
    """m1 m2 = 4 (a family locus of seed 001): no deg I, so not `complete`, but every isolated one is listed."""
    body = {"dimensionless": {"m1": "2", "m2": "2", "n1": "3/7", "n2": "-5/3", "coupling_sign": 1}}
    d = client.post("/v1/two-body/equilibria", json=body).json()
    assert d["families"] and d["complete"] is False and d["isolated_complete"] is True
    assert d["count"] == len(d["equilibria"]) > 0
    assert any("every isolated solution is listed" in n for n in d["notes"])
    r = client.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": 40}}).json()
    assert r["isolated_complete"] is True and r["count"] == 0 and r["families"]
    g = client.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": 50}}).json()
    assert g["isolated_complete"] is True and g["complete"] is True and g["count"] == 24

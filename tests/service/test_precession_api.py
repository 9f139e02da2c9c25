"""The /v1/cylindrical-precession routes and `orbeq call` over them."""

from __future__ import annotations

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


def test_stability_exact_strings(client):
    r = client.post("/v1/cylindrical-precession/stability", json={"alpha": "6/5", "eccentricity": "0.1"})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["alpha"] == "6/5" and body["eccentricity"] == "1/10" and body["beta"] == "-1"
    fa = body["first_approximation"]
    assert fa["stable"] is True
    assert len(body["monodromy"]) == 4 and len(body["multipliers"]) == 4
    assert all(abs(m["modulus"] - 1) < 1e-8 for m in body["multipliers"])
    assert body["integration"]["symplectic_defect"] < 1e-10


def test_stability_names_region_x_and_says_which_formulas_hold(client):
    """A point of the strip X (tests/models/precession/test_precession_regions.py) is answered X, with lambda_1 < 3 and a note."""
    r = client.post("/v1/cylindrical-precession/stability", json={"alpha": "1.47", "eccentricity": "0.85"})
    assert r.status_code == 200, r.text
    lam = r.json()["lambdas"]
    assert lam["region"] == "X" and lam["lambda1"] < 3
    assert "VI's formulas" in lam["region_note"]
    r = client.post("/v1/cylindrical-precession/stability", json={"alpha": "1.55", "eccentricity": "0.8"})
    assert r.json()["lambdas"]["region"] == "VII" and r.json()["lambdas"]["region_note"] is None


def test_stability_unstable_below_interval(client):
    r = client.post("/v1/cylindrical-precession/stability", json={"alpha": 0.5, "eccentricity": 0})
    assert r.status_code == 200
    assert r.json()["first_approximation"]["stable"] is False


@pytest.mark.parametrize(
    "body, field",
    [
        ({"alpha": 0, "eccentricity": 0}, "alpha"),
        ({"alpha": "5/2", "eccentricity": 0}, "alpha"),
        ({"alpha": 1, "eccentricity": 1}, "eccentricity"),
        ({"alpha": 1, "eccentricity": "-1/10"}, "eccentricity"),
        ({"alpha": 1, "eccentricity": "0.995"}, "eccentricity"),
        ({"alpha": "x", "eccentricity": 0}, "alpha"),
        ({"alpha": 1, "eccentricity": 0, "gamma": 1}, "gamma"),
        ({"eccentricity": 0}, "alpha"),
    ],
)
def test_stability_validation_422(client, body, field):
    r = client.post("/v1/cylindrical-precession/stability", json=body)
    assert r.status_code == 422
    locs = [d["loc"] for d in r.json()["detail"]]
    assert any(field in loc for loc in locs), locs


def test_orbeq_call(tmp_path):
    f = tmp_path / "req.json"
    f.write_text(json.dumps({"alpha": "1.5", "eccentricity": "0.2"}))
    out = io.StringIO()
    assert call("/v1/cylindrical-precession/stability", str(f), out=out) == 0
    assert "first_approximation" in json.loads(out.getvalue())
    f.write_text(json.dumps({"alpha": "3", "eccentricity": "0.2"}))
    out = io.StringIO()
    assert call("/v1/cylindrical-precession/stability", str(f), out=out) == 1


def test_chart_json_and_png(monkeypatch):
    """The chart's content. Its solve is waited for however long a loaded machine takes (ORBEQ_SYNC_SECONDS): past
    the wait it would go on as a job (202), which another test covers."""
    monkeypatch.setenv("ORBEQ_SYNC_SECONDS", "600")
    with TestClient(create_app(), raise_server_exceptions=False) as client:
        _chart_json_and_png(client)


def _chart_json_and_png(client):
    body = {
        "e_max": "0.5",
        "alpha_min": "0.8",
        "alpha_max": 2,
        "e_points": 12,
        "alpha_points": 30,
        "steps": 128,
    }
    r = client.post("/v1/cylindrical-precession/chart", json=body)
    assert r.status_code == 200, r.text
    data = r.json()
    assert len(data["stable"]) == 30 and len(data["stable"][0]) == 12
    assert data["figure"].lstrip().startswith("<?xml")
    # alpha = 0.8 is unstable and alpha in the middle of region III stable at e = 0
    assert data["stable"][0][0] is False
    assert data["region"][0][0] is None
    names = {name for row in data["region"] for name in row if name}
    assert {"II", "III", "VII", "VIII"} <= names
    r = client.post("/v1/cylindrical-precession/chart", json={**body, "format": "png"})
    assert r.status_code == 200 and r.content[:4] == b"\x89PNG"


def test_chart_validation(client):
    r = client.post("/v1/cylindrical-precession/chart", json={"e_points": 401})
    assert r.status_code == 422
    r = client.post("/v1/cylindrical-precession/chart", json={"e_max": "0.99"})
    assert r.status_code == 422


def test_a_chart_over_the_synchronous_budget_points_to_jobs_and_runs_there(tmp_path):
    """A chart expected to take longer than the budget gets 413 naming /v1/jobs; as a job it runs and is stored."""
    import time as _time

    from service.app import create_app
    from service.settings import Settings

    body = {"e_max": "0.3", "e_points": 8, "alpha_points": 8, "steps": 64, "resonance_curves": False}
    settings = Settings(db_path=tmp_path / "jobs.sqlite3", sync_budget_seconds=1e-4, dask_threads=1)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        r = c.post("/v1/cylindrical-precession/chart", json=body)
        assert r.status_code == 413
        assert r.json()["use"] == "/v1/jobs"
        j = c.post("/v1/jobs", json={"path": "/v1/cylindrical-precession/chart", "request": body})
        assert j.status_code == 202
        job_id = j.json()["id"]
        deadline = _time.monotonic() + 120
        while _time.monotonic() < deadline:
            s = c.get(f"/v1/jobs/{job_id}").json()
            if s["state"] in ("done", "failed"):
                break
            _time.sleep(0.3)
        assert s["state"] == "done", s
        assert len(s["result"]["stable"]) == 8

"""Margin atlases: each point's margins are those of the equilibria answer at that point; a margin atlas never reads
a count-only stored point; the CSV and the figure carry the margins."""

from __future__ import annotations

import csv
import io
from fractions import Fraction

import pytest
from fastapi.testclient import TestClient

from mechanics.atlas.spec import MARGINS, PointCount
from service.app import create_app
from service.atlas_store import PointStore
from service.settings import Settings


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    return tmp_path_factory.mktemp("atlas_margins") / "orbeq.sqlite3"


@pytest.fixture(scope="module")
def client(db):
    settings = Settings(db_path=db, run_jobs=False, sync_budget_seconds=300)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def margins_of(answer: dict) -> dict:
    """The margins an atlas point must have, read off an equilibria answer's own `stability.margin`s."""
    by = {
        v: [e["stability"]["margin"] for e in answer["equilibria"] if e["stability"]["verdict"] == v]
        for v in ("stable", "unstable", "linearly_stable")
    }

    def extreme(xs, pick):
        return [pick(x[0] for x in xs), pick(x[1] for x in xs)] if xs else None

    rates = [m["growth_rate"] for m in by["unstable"]]
    gaps = [
        m["opposite_signature_gap"] for m in by["linearly_stable"] if m["opposite_signature_gap"] is not None
    ]
    return {
        "smallest_stable_hessian_eigenvalue": extreme(
            [m["smallest_hessian_eigenvalue"] for m in by["stable"]], min
        ),
        "largest_growth_rate": None if any(r is None for r in rates) else extreme(rates, max),
        "smallest_krein_gap": extreme(gaps, min),
    }


@pytest.mark.parametrize("B", ["35", "45", "52"])
def test_rigid_body_margin_equals_the_equilibria_answer(client, B):
    req = {
        "model": "rigid-body",
        "fixed": {"A": 30, "C": 50},
        "sweep": [{"name": "B", "from": B, "to": B, "steps": 1}],
        "refine": 0,
        "probe": False,
        "margins": True,
    }
    atlas = client.post("/v1/atlas", json=req)
    assert atlas.status_code == 200, atlas.text
    (point,) = atlas.json()["points"]
    answer = client.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": B, "C": 50}}).json()
    assert point["margins"] == margins_of(answer)
    assert point["margins"]["smallest_stable_hessian_eigenvalue"][0] > 0  # 4 stable of 24 at distinct moments


PHYSICAL = {
    "body1": {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 1},
    "body2": {"mass": 10, "inertia": {"A": 2, "B": 12, "C": 13}, "hinge": -2},
}


def test_physical_two_body_margin_equals_the_equilibria_answer(client):
    req = {
        "model": "two-body",
        "base": PHYSICAL,
        "sweep": [{"name": "body2.hinge", "from": -2, "to": -2, "steps": 1}],
        "refine": 0,
        "probe": False,
        "margins": True,
    }
    atlas = client.post("/v1/atlas", json=req)
    assert atlas.status_code == 200, atlas.text
    (point,) = atlas.json()["points"]
    answer = client.post("/v1/two-body/equilibria", json=PHYSICAL).json()
    assert point["margins"] == margins_of(answer)
    m = point["margins"]
    assert m["largest_growth_rate"][0] > 0 and m["smallest_stable_hessian_eigenvalue"][0] > 0


def test_dimensionless_points_have_no_growth_rate_and_count_only_atlases_no_margins(client):
    sweep = [{"name": "m1", "from": "3/10", "to": "3/10", "steps": 1}]
    req = {
        "model": "two-body",
        "fixed": {"m2": "-7/10", "n1": "1/2", "n2": "17/10"},
        "sweep": sweep,
        "refine": 0,
        "probe": False,
    }
    plain = client.post("/v1/atlas", json=req).json()["points"][0]
    assert "margins" not in plain
    (point,) = client.post("/v1/atlas", json={**req, "margins": True}).json()["points"]
    assert point["margins"]["largest_growth_rate"] is None  # no kinetic energy: no certified rate
    assert point["margins"]["smallest_stable_hessian_eigenvalue"][0] > 0


def test_a_margin_atlas_is_never_served_from_a_count_only_point(client, db):
    """A point stored without margins (as an older engine stored it) serves a count atlas, not a margin atlas: that
    one counts it again and stores it with its margins."""
    B = Fraction(41)
    params = {"A": Fraction(30), "C": Fraction(50), "B": B}
    store = PointStore(db, client.app.version)
    store.put(
        "rigid-body", params, PointCount(count=24, complete=True, complex_count=24, by_verdict={"stable": 4})
    )
    assert store.get_many("rigid-body", [params])[0] is not None
    assert store.get_many("rigid-body", [params], margins=True) == [None]
    req = {
        "model": "rigid-body",
        "fixed": {"A": 30, "C": 50},
        "sweep": [{"name": "B", "from": 41, "to": 41, "steps": 1}],
        "refine": 0,
        "probe": False,
    }
    counted = client.post("/v1/atlas", json=req).json()
    assert counted["cached"] == 1 and counted["computed"] == 0
    mapped = client.post("/v1/atlas", json={**req, "margins": True}).json()
    assert mapped["computed"] == 1 and mapped["points"][0]["margins"]["smallest_stable_hessian_eigenvalue"]
    again = client.post("/v1/atlas/csv", json={**req, "margins": True})
    assert again.status_code == 200 and store.get_many("rigid-body", [params], margins=True)[0] is not None


def test_csv_and_figure_carry_the_margins(client):
    req = {
        "model": "rigid-body",
        "fixed": {"A": 30, "C": 50},
        "sweep": [{"name": "B", "from": 25, "to": 55, "steps": 4}],
        "refine": 0,
        "probe": False,
        "margins": True,
    }
    points = client.post("/v1/atlas", json=req).json()["points"]
    rows = list(csv.DictReader(io.StringIO(client.post("/v1/atlas/csv", json=req).text)))
    assert len(rows) == len(points)
    for row, p in zip(rows, points):
        for name in MARGINS:
            m = p["margins"][name]
            assert (row[f"{name}_lo"], row[f"{name}_hi"]) == (
                ("", "") if m is None else (str(m[0]), str(m[1]))
            )
    plain = client.post("/v1/atlas/csv", json={**req, "margins": False}).text
    assert "smallest_stable_hessian_eigenvalue_lo" not in plain.splitlines()[0]
    fig = client.post("/v1/atlas/figure", json={**req, "show": "smallest_stable_hessian_eigenvalue"})
    assert fig.status_code == 200 and "margin: smallest stable hessian eigenvalue" in fig.text

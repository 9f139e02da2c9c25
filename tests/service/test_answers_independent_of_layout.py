"""The service's answers are the models' answers, whatever module serves them: each route's JSON is compared with
what the model packages compute on their own (solve, one verdict per orbit), so moving code cannot change an
answer unseen.  bench/record_answers.py records the same requests' bytes before and after a move."""

from __future__ import annotations

import math
from collections import Counter
from fractions import Fraction as F

import numpy as np
import pytest
from fastapi.testclient import TestClient

from mechanics import chain, precession, rigid_body, three_body, two_body
from mechanics.core.geometry.parameters import HingedBody, Inertia
from mechanics.models import count_point
from service.app import create_app
from service.settings import Settings

ROD = Inertia(F(0), F(1, 3), F(1, 3))
ROD_JSON = {"A": 0, "B": "1/3", "C": "1/3"}
TWO = {
    "body1": {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 0},
    "body2": {"mass": 50, "inertia": {"A": 10, "B": 25, "C": 30}, "hinge": -1},
}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("layout") / "orbeq.sqlite3"
    with TestClient(
        create_app(Settings.from_env().with_(db_path=db, store_results=False, run_jobs=False))
    ) as c:
        yield c


def verdicts_of(answer: dict) -> list[str]:
    return [e["stability"]["verdict"] for e in answer["equilibria"]]


def test_rigid_body_route_is_the_model(client):
    body = rigid_body.Parameters(F(30), F(40), F(50))
    ours = rigid_body.solve(body)
    d = client.post("/v1/rigid-body/equilibria", json={"inertia": {"A": 30, "B": 40, "C": "50"}}).json()
    assert d["count"] == len(ours.equilibria) and d["complete"] is ours.complete
    assert verdicts_of(d) == [v.verdict for v in rigid_body.verdicts(body, ours)]
    for e, mine in zip(d["equilibria"], ours.equilibria):
        assert np.array_equal(np.array(e["direction_cosines"]["body1"]), mine.R)


def test_two_body_routes_are_the_model(client):
    c = two_body.dimensionless_coefficients(F(3, 10), F(-7, 10), F(1, 2), F(17, 10))
    ours = two_body.solve(c)
    req = {"dimensionless": {"m1": "3/10", "m2": "-7/10", "n1": 0.5, "n2": "17/10", "coupling_sign": 1}}
    d = client.post("/v1/two-body/equilibria", json=req).json()
    assert d["count"] == len(ours.equilibria) == 480 and d["complex_count"] == ours.complex_count
    assert verdicts_of(d) == [v.verdict for v in two_body.verdicts(ours)]
    # physical input: the linearisation too (the bodies of the request)
    bodies = (
        HingedBody(F(100), Inertia(F(30), F(40), F(50)), F(0)),
        HingedBody(F(50), Inertia(F(10), F(25), F(30)), F(-1)),
    )
    mine = two_body.solve(two_body.two_body_coefficients(*bodies))
    d = client.post("/v1/two-body/equilibria", json=TWO).json()
    assert verdicts_of(d) == [v.verdict for v in two_body.verdicts(mine, bodies)]


def test_two_body_figure_from_the_store_is_the_computed_one(client, tmp_path):
    """The figure reads the stored JSON answer when there is one: it must draw exactly what a fresh solve draws."""
    figure = {**TWO, "which": "all", "max_panels": 10}
    fresh = client.post("/v1/two-body/figure", json=figure)
    settings = Settings.from_env().with_(db_path=tmp_path / "store.sqlite3", run_jobs=False)
    with TestClient(create_app(settings)) as stored:
        assert stored.post("/v1/two-body/equilibria", json=TWO).status_code == 200
        again = stored.post("/v1/two-body/figure", json=figure)
    assert fresh.status_code == again.status_code == 200 and fresh.content == again.content


def test_three_body_route_is_the_model(client):
    chain_ = three_body.Parameters(
        three_body.EndBody(F(1), ROD, F(1)),
        three_body.EndBody(F(1), ROD, F(-1)),
        three_body.MiddleBody(F(1), ROD, (F(-1), F(1))),
    )
    ours = three_body.solve(three_body.coefficients(chain_))
    req = {
        "body1": {"mass": 1, "inertia": ROD_JSON, "hinge": 1},
        "body2": {"mass": 1, "inertia": ROD_JSON, "hinge": -1},
        "body3": {"mass": 1, "inertia": ROD_JSON, "hinges": [-1, 1]},
    }
    d = client.post("/v1/three-body-planar/equilibria", json=req).json()
    assert d["count"] == ours.count == len(d["equilibria"])
    assert verdicts_of(d) == [v.verdict for v in three_body.verdicts(chain_, ours)]
    assert [e["sin_alpha"] for e in d["equilibria"]] == [[str(s) for s in e.sin] for e in ours.equilibria]


def test_chain_route_is_the_model(client):
    rod = chain.principal(F(1), F(2), F(2))
    model = chain.Parameters(
        (
            chain.ChainBody(F(1), rod, None, (F(1), F(0), F(0))),
            chain.ChainBody(F(1), rod, (F(-1), F(0), F(0)), None),
        ),
        True,
    )
    ours = chain.solve(model)
    req = {
        "bodies": [
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "next": [1, 0, 0]},
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-1, 0, 0]},
        ],
        "planar": True,
    }
    d = client.post("/v1/chain/equilibria", json=req).json()
    assert verdicts_of(d) == [v.verdict for v in chain.verdicts(ours)]


def test_precession_route_is_the_model(client):
    ours = precession.analyse(precession.Parameters(alpha=1.2, e=0.1))
    d = client.post(
        "/v1/cylindrical-precession/stability", json={"alpha": "6/5", "eccentricity": "0.1"}
    ).json()
    assert d["lambdas"]["region"] == ours.lambdas.region
    assert math.isclose(d["lambdas"]["lambda1"], ours.lambdas.lambda1, rel_tol=0, abs_tol=0)


@pytest.mark.parametrize(
    "req",
    [
        {
            "model": "two-body",
            "fixed": {"m2": "-7/10", "n1": "1/2", "n2": "17/10"},
            "sweep": [{"name": "m1", "from": "3/10", "to": "2/5", "steps": 2}],
            "refine": 0,
        },
        {
            "model": "rigid-body",
            "fixed": {"B": "2", "C": "3"},
            "sweep": [{"name": "A", "from": "1/2", "to": "7/2", "steps": 3}],
            "refine": 1,
        },
    ],
)
def test_atlas_points_are_the_models_counts(client, req):
    d = client.post("/v1/atlas", json=req).json()
    fixed = {**req["fixed"], **({"coupling_sign": "1"} if req["model"] == "two-body" else {})}
    for p in d["points"]:
        ours = count_point(req["model"], {**fixed, **p["exact"]})
        for key in (
            "count",
            "complex_count",
            "families",
            "by_verdict",
            "by_alignment",
            "excluded",
            "complete",
        ):
            assert p[key] == ours[key], (p["exact"], key)
    assert Counter(p["count"] for p in d["points"])  # the grid was answered

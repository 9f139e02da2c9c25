"""POST /v1/chain/equilibria through the application the server runs: presets against the seed models' endpoints."""

from __future__ import annotations

import collections
import math
from fractions import Fraction

import numpy as np
import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

from schemas.chain import WORKED_EXAMPLE
from service.app import create_app
from service.settings import Settings

PATH = "/v1/chain/equilibria"


@pytest.fixture(scope="module")
def client():
    # the two-body preset solves in about 14 s: waited for (ORBEQ_SYNC_SECONDS), not moved to a job (202)
    settings = Settings.from_env().with_(sync_seconds=120.0)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def test_worked_example(client):
    """README's hand-checked example: 16 planar equilibria, 4 energy-stable, one 3x3 matrix per body."""
    r = client.post(PATH, json=WORKED_EXAMPLE)
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["count"] == 16 and d["complete"] and d["degree"] == 16 and d["bodies"] == 2
    assert d["unknowns"] == ["s1", "c1", "s2", "c2"]
    verdicts = collections.Counter(e["stability"]["verdict"] for e in d["equilibria"])
    assert verdicts["stable"] == 4
    vertical = [e for e in d["equilibria"] if np.allclose(e["pitch"], [math.pi / 2] * 2)]
    assert len(vertical) == 1
    R = vertical[0]["direction_cosines"]
    assert len(R) == 2 and all(np.allclose(M, [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]) for M in R)
    assert vertical[0]["stability"]["verdict"] == "stable"
    assert ["s1", "c1", "s2", "c2"] in d["symmetries"]["orbital_rotations"]


def test_one_body_with_a_tensor(client):
    body = {"bodies": [{"mass": 2, "inertia_tensor": [[30, 1, 0], [1, 40, "1/2"], [0, "1/2", 50]]}]}
    d = client.post(PATH, json=body).json()
    assert d["count"] == 24 and d["complete"]
    assert collections.Counter(e["stability"]["verdict"] for e in d["equilibria"])["stable"] == 4


@pytest.mark.slow
def test_three_planar_preset_is_the_three_body_endpoint(client):
    """Seed 000's chain as body 1, body 3, body 2: the same equilibria as /v1/three-body-planar/equilibria."""
    rod = {"A": "1/10", "B": "1/3", "C": "2/5"}
    seed = {
        "body1": {"mass": 1, "inertia": rod, "hinge": 1},
        "body2": {"mass": 2, "inertia": {"A": "1/5", "B": "1/2", "C": "3/5"}, "hinge": -1},
        "body3": {"mass": 3, "inertia": {"A": "1/4", "B": "1", "C": "6/5"}, "hinges": [-1, "3/2"]},
    }
    theirs = client.post("/v1/three-body-planar/equilibria", json=seed).json()
    chain = {
        "bodies": [
            {"mass": 1, "inertia": rod, "next": [1, 0, 0]},
            {"mass": 3, "inertia": seed["body3"]["inertia"], "prev": [-1, 0, 0], "next": ["3/2", 0, 0]},
            {"mass": 2, "inertia": seed["body2"]["inertia"], "prev": [-1, 0, 0]},
        ],
        "planar": True,
    }
    ours = client.post(PATH, json=chain).json()
    assert ours["count"] == theirs["count"] and ours["complete"] and theirs["complete"]
    key = lambda a: (
        tuple(round(math.sin(x), 7) + 0.0 for x in a) + tuple(round(math.cos(x), 7) + 0.0 for x in a)
    )  # noqa: E731
    assert {key([e["pitch"][0], e["pitch"][2], e["pitch"][1]]) for e in ours["equilibria"]} == {
        key(e["alpha"]) for e in theirs["equilibria"]
    }


def test_spatial_three_bodies_ask_for_a_job(client):
    body = {
        "bodies": [
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "next": [1, 0, 0]},
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "prev": [-1, 0, 0], "next": [1, 0, 0]},
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "prev": [-1, 0, 0]},
        ]
    }
    r = client.post(PATH, json=body)
    assert r.status_code == 413
    d = r.json()
    assert (
        d["use"] == "/v1/jobs"
        and d["job"]["path"] == PATH
        and "18 unknowns" in d["detail"]
        and "in space" in d["detail"]
    )


def test_two_bodies_off_the_axes_are_answered_at_once(client):
    """Hinge points off the axes: the homotopy engine answers synchronously, every equilibrium certified, and the
    answer says how completeness stands (evidence: the family's generic count, not a proof)."""
    body = {
        "bodies": [
            {"mass": 1, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "next": [1, "1/2", 0]},
            {"mass": 2, "inertia": {"A": 1, "B": 2, "C": "5/2"}, "prev": [-1, 0, "1/3"]},
        ]
    }
    r = client.post(PATH, json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    c = d["certificate"]["completeness"]
    assert c["method"] == "generic-count" and c["bound"] == 960 and not c["proven"]
    assert not d["complete"] and d["complex_count"] == c["certified"] <= 960 and d["count"] > 0
    assert any("evidence, not a proof" in n for n in d["notes"])
    for e in d["equilibria"]:
        for R in e["direction_cosines"]:
            assert np.allclose(np.array(R) @ np.array(R).T, np.eye(3), atol=1e-9)


ROD = {"A": 1, "B": 2, "C": 2}


@pytest.mark.parametrize(
    "body",
    [
        {"bodies": []},
        {"bodies": [{"mass": 1, "inertia": ROD}] * 7},
        {"bodies": [{"mass": 1, "inertia": ROD, "prev": [1, 0, 0]}]},
        {"bodies": [{"mass": 1, "inertia": ROD, "next": [1, 0, 0]}]},
        {"bodies": [{"mass": 1, "inertia": ROD, "next": [1, 0, 0]}, {"mass": 1, "inertia": ROD}]},
        {
            "bodies": [
                {"mass": 1, "inertia": ROD, "next": [1, 0]},
                {"mass": 1, "inertia": ROD, "prev": [1, 0, 0]},
            ]
        },
        {"bodies": [{"mass": 0, "inertia": ROD}]},
        {"bodies": [{"mass": 1}]},
        {"bodies": [{"mass": 1, "inertia": ROD, "inertia_tensor": [[1, 0, 0], [0, 2, 0], [0, 0, 2]]}]},
        {"bodies": [{"mass": 1, "inertia_tensor": [[1, 1, 0], [0, 2, 0], [0, 0, 2]]}]},
        {"bodies": [{"mass": 1, "inertia_tensor": [[1, 0, 0], [0, 1, 0], [0, 0, 5]]}]},
        {"bodies": [{"mass": 1, "inertia_tensor": [[1, 0], [0, 1]]}]},
        {"bodies": [{"mass": 1, "inertia": {"A": 1, "B": 1, "C": 5}}]},
        {"bodies": [{"mass": 1, "inertia": ROD}], "planar": "yes"},
        {"bodies": [{"mass": 1, "inertia": ROD}], "extra": 1},
    ],
)
def test_bad_descriptions_are_422(client, body):
    r = client.post(PATH, json=body)
    assert r.status_code == 422, r.text
    assert r.json()["detail"]


@pytest.mark.slow
def test_two_body_preset_is_the_two_body_endpoint(client):
    """Seed 001's bodies as next: [a1, 0, 0], prev: [a2, 0, 0]: the answer of /v1/two-body/equilibria, set to set."""
    b1 = {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}}
    b2 = {"mass": 60, "inertia": {"A": 20, "B": 35, "C": 45}}
    theirs = client.post(
        "/v1/two-body/equilibria", json={"body1": {**b1, "hinge": 1}, "body2": {**b2, "hinge": -2}}
    ).json()
    ours = client.post(PATH, json={"bodies": [{**b1, "next": [1, 0, 0]}, {**b2, "prev": [-2, 0, 0]}]})
    assert ours.status_code == 200, ours.text
    ours = ours.json()
    for field in ("count", "complete", "complex_count", "degree"):
        assert ours[field] == theirs[field]
    key = lambda Ms: tuple(np.round(np.array(Ms, float).ravel(), 7) + 0.0)  # noqa: E731
    mine = {key(e["direction_cosines"]): e["stability"]["verdict"] for e in ours["equilibria"]}
    seed = {
        key([e["direction_cosines"]["body1"], e["direction_cosines"]["body2"]]): e["stability"]["verdict"]
        for e in theirs["equilibria"]
    }
    assert mine == seed


@st.composite
def planar_even_in_y(draw, n: int = 4) -> dict:
    """A planar chain of `n` in general position whose data are even in y (distinct moments, a product of inertia in
    x-z, hinge points off the axes in the x-z plane): judged in space."""
    nonzero = st.builds(
        lambda p, q, sign: str(sign * Fraction(p, q)),
        st.integers(1, 9),
        st.integers(1, 5),
        st.sampled_from([-1, 1]),
    )
    bodies = []
    for i in range(n):
        diagonal = [str(d) for d in draw(st.lists(st.integers(40, 60), min_size=3, max_size=3, unique=True))]
        xz = draw(nonzero)
        J = [[diagonal[0], "0", xz], ["0", diagonal[1], "0"], [xz, "0", diagonal[2]]]
        body: dict = {"mass": str(draw(st.integers(1, 20))), "inertia_tensor": J}
        for end in ("prev", "next") if 0 < i < n - 1 else (("next",) if i == 0 else ("prev",)):
            body[end] = [draw(nonzero), "0", draw(nonzero)]
        bodies.append(body)
    return {"bodies": bodies, "planar": True}


@hsettings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(planar_even_in_y())
def test_a_planar_chain_of_four_judged_in_space_is_answered_at_once(client, body):
    """Under the default budget (10 s): until session 17 the cost model said 20 s for it (measured before the verdicts
    were made faster) and it was refused, 413, though answered in 1-3 s."""
    from service.cost import request_estimate

    estimate = request_estimate(PATH, body)
    assert estimate is not None and estimate.seconds < Settings.from_env({}).sync_budget_seconds, estimate
    r = client.post(PATH, json=body)
    assert r.status_code == 200, (r.text[:500], body)
    answer = r.json()
    assert answer["complete"] and answer["equilibria"], answer.get("notes")
    assert all(e["stability"]["scope"]["motion"] == "spatial" for e in answer["equilibria"])


@pytest.mark.parametrize("n", [2, 3])
def test_spherical_bodies_hinged_at_their_centres_are_answered(client, n):
    """Every body turns freely in the plane: one family fills the configuration space, and Routh's reduction leaves
    no coordinate to judge. Before session 17 the family verdict divided by that empty block: 500."""
    sphere = [["40", "0", "0"], ["0", "40", "0"], ["0", "0", "40"]]
    bodies = [{"mass": str(k + 1), "inertia_tensor": sphere} for k in range(n)]
    for k in range(n - 1):
        bodies[k]["next"], bodies[k + 1]["prev"] = ["0", "0", "0"], ["0", "0", "0"]
    r = client.post(PATH, json={"bodies": bodies, "planar": True})
    assert r.status_code == 200, r.text[:500]
    answer = r.json()
    assert not answer["equilibria"] and answer["families"] and not answer["complete"]
    for family in answer["families"]:
        assert family["dimension"] == n and family["stability"]["verdict"] == "stable"
        assert family["stability"]["scope"]["coordinates"] == []
        assert "normal space, which is empty" in family["stability"]["rule"]


def test_a_sphere_turning_about_an_axis_off_its_frame_is_the_same_satellite_in_its_own_frame(client):
    """A sphere hinged at (-3, -4, 0) of its frame turns freely about that line: answered on its gauge slice by the
    homotopy engine (413 from session 17 to 19, a 500 before). Hinged at (-5, 0, 0), the same satellite in a frame
    with the free axis as x, it is seed 001's geometry (the exact engine): the same number of families through a
    certified member of the slice, as many stable, the same complex count, and families lying in the slice in both. Hinged at its centre, it turns about every axis:
    the box with the sphere's mass at its hinge is one rigid body (mechanics.chain.sphere), 24 families of the
    sphere's orientations, 4 stable (413 before this session, without a job to submit)."""
    sphere = {"mass": "1", "inertia_tensor": [["41", "0", "0"], ["0", "41", "0"], ["0", "0", "41"]]}
    box = {"mass": "10", "inertia": {"A": "30", "B": "40", "C": "50"}, "next": ["1", "0", "0"]}
    answers = {}
    for name, prev in (("off", ["-3", "-4", "0"]), ("on_x", ["-5", "0", "0"])):
        r = client.post(PATH, json={"bodies": [box, {**sphere, "prev": prev}], "planar": False})
        assert r.status_code == 200, r.text[:300]
        answers[name] = r.json()
    off, on_x = answers["off"], answers["on_x"]
    turns = lambda a, text: [f for f in a["families"] if f["equations"][0].startswith(text)]  # noqa: E731
    regular = turns(off, "turns of body 2 about its axis (3, 4, 0) through the member given")
    in_slice = [f for f in regular if "row 2 along" in f["equations"][0]]
    regular = [f for f in regular if f not in in_slice]
    exact = turns(on_x, "rotations of body 2 about their x-axes")
    assert len(regular) == len(exact) > 0 and not off["complete"] and not on_x["complete"]
    stable = lambda fs: sum(f["stability"]["verdict"] == "stable" for f in fs)  # noqa: E731
    assert stable(regular) == stable(exact) and off["complex_count"] == on_x["complex_count"]
    # the families whose row 2 is along the free axis lie in the slice: the exact engine lists them as components,
    # the homotopy engine's answer by mechanics.chain.axial, each with its member
    assert len(on_x["families"]) > len(exact) and in_slice
    assert all(f["member_direction_cosines"] for f in in_slice)
    centre = {"bodies": [box, {**sphere, "prev": ["0", "0", "0"]}], "planar": False}
    r = client.post(PATH, json=centre)
    assert r.status_code == 200, r.text[:300]
    a = r.json()
    assert len(a["families"]) == 24 and all(f["dimension"] == 3 for f in a["families"])
    assert sum(f["stability"]["verdict"] == "stable" for f in a["families"]) == 4
    assert "body 2 is a sphere hinged at its centre" in a["notes"][0]
    job = client.post("/v1/jobs", json={"path": PATH, "request": centre})
    assert job.status_code in (200, 202), job.text[:300]  # a job too (done at once when the answer is stored)

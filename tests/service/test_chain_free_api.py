"""A boom on a bus as a chain over HTTP: a bus with products of inertia and an off-axis hinge, a boom symmetric about
its x axis hinged on it (issue 27: hinges anywhere, and families where a body spins freely)."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings

BUS = {
    "mass": 2000,
    "inertia_tensor": [[1500, "3/2", -2], ["3/2", 1700, 1], [-2, 1, 2100]],
    "next": [1, "1/2", "-1/3"],
}
BOOM = {"mass": 5, "inertia": {"A": "1/100", "B": 30, "C": 30}, "prev": [-3, 0, 0]}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("chain-free") / "orbeq.sqlite3"
    settings = Settings.from_env().with_(db_path=db, store_results=False)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def test_a_boom_on_a_bus_answers_its_families(client):
    """Synchronous under the default budget (it was 413 before): no isolated equilibrium (proven: the boom turns
    freely), every real solution of the gauge slice a family with its verdict, the boom's slice entry 0 in every
    member, and a certificate that says how many of the slice's N are certified and that N is evidence."""
    r = client.post("/v1/chain/equilibria", json={"bodies": [BUS, BOOM]})
    assert r.status_code == 200, r.text
    a = r.json()
    assert a["count"] == 0 and a["equilibria"] == [] and a["isolated_complete"] and not a["complete"]
    assert a["complex_count"] == 352 and len(a["families"]) == 288
    c = a["certificate"]["completeness"]
    assert c == {**c, "method": "generic-count", "bound": 352, "certified": 352, "proven": False}
    assert "288 real on the gauge slice" in a["certificate"]["statement"]
    verdicts = Counter(f["stability"]["verdict"] for f in a["families"])
    assert (
        set(verdicts) <= {"stable", "linearly_stable", "unstable", "undecided"} and verdicts["unstable"] > 0
    )
    for f in a["families"]:
        boom = np.array(f["member_direction_cosines"]["body2"])
        assert boom[1, 2] == 0.0 and np.allclose(boom @ boom.T, np.eye(3), atol=1e-9)
        assert f["stability"]["scope"]["removed"] == ["body2 about x (cyclic, Routh-reduced)"]
    assert any("turns freely" in n for n in a["notes"])


def test_a_sphere_hinged_off_its_frame_axes_answers_its_families(client):
    """A sphere hinged at a point off its frame's axes turns freely about the line through that point (413 until
    session 19): every real solution of its gauge slice y . w1 = 0 a family, all N certified, the sphere's slice
    held in every member, the turn about that line removed from each verdict."""
    sphere = {"mass": 20, "inertia": {"A": 7, "B": 7, "C": 7}, "prev": [-2, 1, "1/2"]}
    r = client.post("/v1/chain/equilibria", json={"bodies": [BUS, sphere]})
    assert r.status_code == 200, r.text[:500]
    a = r.json()
    assert a["count"] == 0 and a["isolated_complete"] and not a["complete"] and a["families"]
    c = a["certificate"]["completeness"]
    assert c == {**c, "method": "generic-count", "bound": 352, "certified": 352, "proven": False}
    w1 = np.array([2, 4, 0])  # slice_normals((4, -2, -1))[0] = e_z x u
    for f in a["families"]:
        y = np.array(f["member_direction_cosines"]["body2"])[1]
        assert abs(y @ w1) < 1e-9
        assert f["stability"]["scope"]["removed"] == ["body2 about (4, -2, -1) (cyclic, Routh-reduced)"]
    assert any("symmetric about the line along (4, -2, -1)" in n for n in a["notes"])


def test_a_rod_hinged_on_its_axis_is_judged_with_its_spin_removed(client):
    """A rod (no moment about its axis, A = 0) hinged on that axis, on the bus: its spin has no kinetic energy, so
    the families' verdicts remove it rather than Routh-reduce it (Routh's reduction divides by that moment: a 500
    until session 20). The verdicts agree in number with a boom of A = 1/1000 on the same bus."""
    rod = {**BOOM, "inertia": {"A": 0, "B": 30, "C": 30}}
    thin = {**BOOM, "inertia": {"A": "1/1000", "B": 30, "C": 30}}
    answers = [client.post("/v1/chain/equilibria", json={"bodies": [BUS, b]}) for b in (rod, thin)]
    assert [r.status_code for r in answers] == [200, 200], answers[0].text[:300]
    rod_a, thin_a = (r.json() for r in answers)
    assert all(f["stability"]["scope"]["removed"] == ["body2 about x"] for f in rod_a["families"])
    count = lambda a: Counter(f["stability"]["verdict"] for f in a["families"])  # noqa: E731
    assert count(rod_a) == count(thin_a) and rod_a["families"]


def test_a_sphere_hinged_at_its_centre_on_the_bus_answers_the_rigid_bodys_families(client):
    """A 10 kg sphere hinged at its centre at the bus's hinge (413 before: it turns about every axis): synchronous,
    the bus with the sphere's mass at its hinge as one rigid body, 24 families of the sphere's orientations, 4
    stable, each member the sphere's axes along the orbital frame's."""
    ball = {"mass": 10, "inertia": {"A": 2, "B": 2, "C": 2}, "prev": [0, 0, 0]}
    r = client.post("/v1/chain/equilibria", json={"bodies": [BUS, ball]})
    assert r.status_code == 200, r.text
    a = r.json()
    assert a["equilibria"] == [] and a["isolated_complete"] and not a["complete"]
    assert len(a["families"]) == 24 and all(f["dimension"] == 3 for f in a["families"])
    assert Counter(f["stability"]["verdict"] for f in a["families"])["stable"] == 4
    assert all(np.allclose(f["direction_cosines"][1], np.eye(3)) for f in a["families"])
    assert "sphere hinged at its centre" in a["notes"][0]

"""/v1/rigid-body/equilibria carries `stability.evidence.normal_form` on its linearly stable equilibria only."""

from __future__ import annotations

from fastapi.testclient import TestClient

from service.app import create_app

GYROSCOPIC = {"A": "1814/1000", "B": "1", "C": "1018/1000"}  # DeBra-Delp k1 = -0.01, k3 = -0.8 (about)


def test_rigid_body_answer_has_the_normal_form_where_linearly_stable():
    with TestClient(create_app(), raise_server_exceptions=False) as client:
        r = client.post("/v1/rigid-body/equilibria", json={"inertia": GYROSCOPIC})
    assert r.status_code == 200
    eqs = r.json()["equilibria"]
    linear = [e["stability"] for e in eqs if e["stability"]["verdict"] == "linearly_stable"]
    assert len(linear) == 4
    for s in linear:
        nf = s["evidence"]["normal_form"]
        assert nf["computed"] and nf["order"] == 4 and nf["resonances"] == []
        assert nf["verdict"] == "formally_stable_to_order_4"
        assert "not Lyapunov stability" in nf["statement"]
        assert [m["krein"] for m in nf["modes"]] == [f["krein"] for f in s["margin"]["frequencies"]]
    others = [e["stability"] for e in eqs if e["stability"]["verdict"] != "linearly_stable"]
    assert others and all("normal_form" not in s["evidence"] for s in others)


def test_an_atlas_point_counts_the_same_verdicts_without_the_normal_form():
    """Atlases only count verdicts: their points skip the normal form, and the verdicts are those of the answer."""
    from fractions import Fraction

    from mechanics.atlas.spec import point_count
    from mechanics.core.geometry.parameters import Inertia
    from mechanics.rigid_body.atlas import count_rigid_body
    from mechanics.rigid_body.equilibria import solve_rigid_body
    from mechanics.rigid_body.verdicts import rigid_body_verdicts

    inertia = Inertia(*(Fraction(GYROSCOPIC[k]) for k in "ABC"))
    answer = solve_rigid_body(inertia)
    full = rigid_body_verdicts(inertia, answer)
    bare = rigid_body_verdicts(inertia, answer, beyond_linear=False)
    assert [v.verdict for v in bare] == [v.verdict for v in full] and "linearly_stable" in {
        v.verdict for v in full
    }
    assert all(v.normal_form is None for v in bare) and any(v.normal_form for v in full)
    point = count_rigid_body({k: Fraction(GYROSCOPIC[k]) for k in "ABC"})
    assert point.by_verdict == point_count(answer, [v.verdict for v in full], 0.0).by_verdict

"""Physical atlases: a field of a physical two-body request swept by its path.

Independent facts: every grid point equals the /v1/two-body/equilibria answer of the same physical request (count
and physical verdicts); at each named bifurcation value the condition holds for m_i, n_i computed from the bodies by
the library's own coefficients (exactly for rational values, to 1e-9 for algebraic ones); the dimensionless atlas at
the same m, n counts the same; dimensionless atlases keep answering as before.
"""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy
from fastapi.testclient import TestClient

from mechanics.core.geometry.parameters import HingedBody, Inertia, two_body_coefficients
from mechanics.two_body.atlas import PHYSICAL_TWO_BODY_ATLAS, TWO_BODY_CONDITIONS, m1, m2, n1, n2
from schemas.atlas import PHYSICAL_EXAMPLE
from service.app import create_app
from service.settings import Settings

BASE = PHYSICAL_EXAMPLE["base"]


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("physical-atlas") / "orbeq.sqlite3"
    settings = Settings(db_path=db, run_jobs=False, sync_budget_seconds=600)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def _with(base: dict, path: str, value) -> dict:
    """The base request with one field (by path) set to value."""
    out = {k: {**v, "inertia": dict(v["inertia"])} for k, v in base.items()}
    body, *rest = path.split(".")
    if rest[0] == "inertia":
        out[body]["inertia"][rest[1]] = value
    else:
        out[body][rest[0]] = value
    return out


def _mn(req: dict) -> dict:
    """m_i = K / D1_i, n_i = K / D2_i of a physical request, by the library's coefficients (seed 001, section 2)."""
    bodies = [
        HingedBody(
            Fraction(b["mass"]),
            Inertia(*(Fraction(str(b["inertia"][k])) for k in "ABC")),
            Fraction(str(b["hinge"])),
        )
        for b in (req["body1"], req["body2"])
    ]
    c = two_body_coefficients(*bodies)
    return {m1: c.K / c.D1[0], m2: c.K / c.D1[1], n1: c.K / c.D2[0], n2: c.K / c.D2[1]}


CONDITIONS = {c.name: c.polynomial for c in TWO_BODY_CONDITIONS}


@pytest.fixture(scope="module")
def hinge_atlas(client):
    body = {
        **PHYSICAL_EXAMPLE,
        "sweep": [{"name": "body2.hinge", "from": -3, "to": -1, "steps": 3}],
        "refine": 2,
    }
    r = client.post("/v1/atlas", json=body)
    assert r.status_code == 200, r.text
    return r.json()


def test_points_equal_single_physical_solves(client, hinge_atlas):
    d = hinge_atlas
    assert d["sweep"][0]["name"] == "body2.hinge" and d["sweep"][0]["units"] == "m"
    assert d["fixed"]["body2.mass"] == "10" and "body2.hinge" not in d["fixed"]
    for p in d["points"]:
        answer = client.post(
            "/v1/two-body/equilibria", json=_with(BASE, "body2.hinge", p["exact"]["body2.hinge"])
        )
        a = answer.json()
        assert p["count"] == a["count"] and p["complex_count"] == a["complex_count"]
        verdicts = {v: 0 for v in p["by_verdict"]}
        for e in a["equilibria"]:
            verdicts[e["stability"]["verdict"]] += 1
        assert p["by_verdict"] == verdicts
    assert len({p["count"] for p in d["points"]}) > 1


def test_bifurcation_values_are_where_the_conditions_hold(hinge_atlas):
    named = 0
    for b in hinge_atlas["bifurcations"]:
        if b["name"] not in CONDITIONS:
            continue
        for value, approx, axis in zip(b["values"], b["approx"], b["axes"]):
            assert axis == "body2.hinge"
            if "/" in value or value.lstrip("-").isdigit():
                mn = _mn(_with(BASE, axis, value))
                assert CONDITIONS[b["name"]].subs({k: sympy.Rational(str(v)) for k, v in mn.items()}) == 0
            else:  # an algebraic root: the condition, through the bodies' own m, n, changes sign across it
                signs = set()
                for side in (-1, 1):
                    x = Fraction(approx) + side * Fraction(1, 10**9)
                    mn = _mn(_with(BASE, axis, str(x)))
                    signs.add(
                        sympy.sign(
                            CONDITIONS[b["name"]].subs({k: sympy.Rational(str(v)) for k, v in mn.items()})
                        )
                    )
                assert signs == {-1, 1}
            named += 1
    assert named >= 2
    for bd in hinge_atlas["boundaries"]:
        lo, hi = sorted(float(Fraction(v)) for v in bd["interval"])
        assert all(lo <= c["approx"] <= hi for c in bd["crossings"])


def test_the_dimensionless_atlas_at_the_same_m_n_counts_the_same(client, hinge_atlas):
    p = hinge_atlas["points"][0]
    mn = _mn(_with(BASE, "body2.hinge", p["exact"]["body2.hinge"]))
    K_sign = 1 if Fraction(BASE["body1"]["hinge"]) * Fraction(p["exact"]["body2.hinge"]) > 0 else -1
    body = {
        "model": "two-body",
        "fixed": {"m2": str(mn[m2]), "n1": str(mn[n1]), "n2": str(mn[n2])},
        "sweep": [{"name": "m1", "from": str(mn[m1]), "to": str(mn[m1]), "steps": 1}],
        "coupling_sign": K_sign,
        "refine": 0,
    }
    r = client.post("/v1/atlas", json=body)
    assert r.status_code == 200, r.text
    q = r.json()["points"][0]
    assert (q["count"], q["complex_count"]) == (p["count"], p["complex_count"])
    assert r.json()["sweep"][0]["units"] == "dimensionless"


def test_the_docs_example_answers_and_a_mass_sweep_excludes_nonpositive_masses(client):
    r = client.post("/v1/atlas", json=PHYSICAL_EXAMPLE)
    assert r.status_code == 200 and [p["count"] for p in r.json()["points"]] == [480, 576]
    body = {**PHYSICAL_EXAMPLE, "sweep": [{"name": "body2.mass", "from": 0, "to": 10, "steps": 2}]}
    d = client.post("/v1/atlas", json=body).json()
    assert "mass must be positive" in d["points"][0]["excluded"] and d["points"][1]["count"] == 576
    assert d["sweep"][0]["units"] == "kg"


def test_physical_conditions_are_rational_in_the_fields():
    names = {c.name for c in PHYSICAL_TWO_BODY_ATLAS.conditions}
    assert {"m1 m2 = 1", "D1_1 = 0", "D2_2 = 0", "K = 0"} <= names
    moment = next(c for c in PHYSICAL_TWO_BODY_ATLAS.conditions if c.name == "D1_2 = 0")
    assert moment.polynomial.free_symbols == {
        sympy.Symbol(n)
        for n in ("body1.mass", "body2.mass", "body2.hinge", "body2.inertia.A", "body2.inertia.C")
    }


@pytest.mark.parametrize(
    "change,message",
    [
        ({"sweep": [{"name": "body3.mass", "from": 1, "to": 2, "steps": 2}]}, "not a field"),
        ({"fixed": {"m1": 1}}, "no fixed parameters"),
        ({"model": "rigid-body"}, "belongs to the two-body model"),
        ({"coupling_sign": -1}, "sign of K follows"),
        ({"base": {"body1": BASE["body1"]}}, "body2"),
    ],
)
def test_bad_physical_atlas_requests_are_422(client, change, message):
    r = client.post("/v1/atlas", json={**PHYSICAL_EXAMPLE, **change})
    assert r.status_code == 422 and message in r.text


def test_csv_and_figure_name_the_swept_field(client):
    r = client.post("/v1/atlas/csv", json=PHYSICAL_EXAMPLE)
    assert r.status_code == 200
    header, *rows = r.text.splitlines()
    assert header.startswith("body2.hinge,body2.hinge_exact,count") and [
        row.split(",")[2] for row in rows
    ] == [
        "480",
        "576",
    ]
    r = client.post("/v1/atlas/figure", json={**PHYSICAL_EXAMPLE, "format": "svg"})
    assert r.status_code == 200 and "body2.hinge" in r.text


def test_the_dask_unit_of_work_counts_a_physical_point():
    from mechanics.models import count_point

    params = {k: str(v) for k, v in _flat(BASE).items()}
    d = count_point("two-body", params)
    assert d["count"] == 576 and d["by_verdict"]["stable"] == 16


def _flat(base: dict) -> dict:
    out = {}
    for name, b in base.items():
        out[f"{name}.mass"] = b["mass"]
        out.update({f"{name}.inertia.{k}": v for k, v in b["inertia"].items()})
        out[f"{name}.hinge"] = b["hinge"]
    return out

"""The atlas: counts equal single solves, boundaries hold a change of count, the papers' conditions show up,
jobs spread it over Dask, finished points survive, and the outputs (JSON, CSV, PNG, SVG) are what they say."""

from __future__ import annotations

import csv
import io
import xml.etree.ElementTree as ET
from fractions import Fraction

import pytest
import sympy
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from nap_app import wait_for

from mechanics.atlas.bifurcation import crossings
from mechanics.atlas.spec import AtlasSpec, Sweep
from mechanics.models import MODELS
from service.app import create_app
from service.atlas_store import PointStore
from service.settings import Settings


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    return tmp_path_factory.mktemp("atlas") / "orbeq.sqlite3"


@pytest.fixture(scope="module")
def client(db):
    settings = Settings(db_path=db, run_jobs=False, sync_budget_seconds=300)
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def rigid(C, sweeps, refine=2):
    return {"model": "rigid-body", "fixed": {"C": str(C)}, "sweep": sweeps, "refine": refine}


def by_verdict(answer: dict) -> dict:
    out = {"stable": 0, "linearly_stable": 0, "unstable": 0, "undetermined": 0}
    for e in answer["equilibria"]:
        out[e["stability"]["verdict"]] += 1
    return out


def test_sweep_values_are_exact_and_include_both_ends():
    s = Sweep("m1", Fraction(-3), Fraction(3), 7)
    assert s.values() == [Fraction(k) for k in range(-3, 4)]
    spec = AtlasSpec("two-body", {"m2": Fraction(1, 2)}, (s, Sweep("n1", Fraction(1, 3), Fraction(2, 3), 2)))
    assert spec.size == 14 and spec.indices()[1] == (0, 1)
    assert spec.params((6, 1)) == {"m2": Fraction(1, 2), "m1": Fraction(3), "n1": Fraction(2, 3)}


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    C=st.fractions(min_value=1, max_value=3, max_denominator=7),
    lo=st.fractions(min_value=Fraction(1, 9), max_value=2, max_denominator=9),
    width=st.fractions(min_value=Fraction(1, 2), max_value=3, max_denominator=9),
)
def test_rigid_body_atlas_points_equal_single_solves_and_boundaries_hold_a_change(client, C, lo, width):
    req = rigid(C, [{"name": "A", "from": str(lo), "to": str(lo + width), "steps": 4}], refine=2)
    req["fixed"]["B"] = str(C / 2 + lo)
    answer = client.post("/v1/atlas", json=req)
    assert answer.status_code == 200, answer.text
    atlas = answer.json()
    for p in atlas["points"]:
        assert p["A"] == float(Fraction(p["exact"]["A"]))
        single = client.post(
            "/v1/rigid-body/equilibria",
            json={"inertia": {"A": p["exact"]["A"], "B": req["fixed"]["B"], "C": str(C)}},
        )
        if p["excluded"]:
            assert single.status_code == 422 or single.json()["families"], single.text
            continue
        assert single.status_code == 200
        s = single.json()
        assert (p["count"], p["complete"], p["families"]) == (s["count"], s["complete"], len(s["families"]))
        assert p["by_verdict"] == by_verdict(s)
    for b in atlas["boundaries"]:
        lo_b, hi_b = (Fraction(v) for v in b["interval"])
        if b["kind"] == "change":
            assert lo_b < hi_b
            ends = list(zip(b["counts"], b["complex_counts"], b["families"]))
            assert ends[0] != ends[1] or any(p["excluded"] for p in atlas["points"])
        else:
            assert lo_b == hi_b and b["crossings"]
        for c in b["crossings"]:
            cond = next(k for k in MODELS["rigid-body"].conditions if k.name == c["name"])
            value = sympy.sympify(c["value"])
            assert lo_b <= value <= hi_b
            at = {
                sympy.Symbol("A"): value,
                sympy.Symbol("B"): sympy.Rational(req["fixed"]["B"]),
                sympy.Symbol("C"): sympy.Rational(str(C)),
            }
            assert sympy.simplify(cond.polynomial.subs(at)) == 0


def test_two_body_atlas_points_equal_single_solves(client):
    """At SPEC's point (m1 = 3/10) and one beside it: count and verdicts as the equilibria endpoint gives them."""
    fixed = {"m2": "-7/10", "n1": "1/2", "n2": "17/10"}
    req = {
        "model": "two-body",
        "fixed": fixed,
        "sweep": [{"name": "m1", "from": "3/10", "to": "2/5", "steps": 2}],
        "refine": 0,
    }
    answer = client.post("/v1/atlas", json=req)
    assert answer.status_code == 200, answer.text
    points = answer.json()["points"]
    assert points[0]["count"] == 480 and points[0]["by_verdict"]["stable"] == 16
    assert points[0]["by_verdict"]["unstable"] == 240
    for p in points:
        single = client.post(
            "/v1/two-body/equilibria",
            json={"dimensionless": {**fixed, "m1": p["exact"]["m1"], "coupling_sign": 1}},
        ).json()
        assert p["count"] == single["count"] and p["complete"] == single["complete"]
        assert p["by_verdict"] == by_verdict(single)
        cases = {}
        for e in single["equilibria"]:
            cases[e["alignment"]["case"]] = cases.get(e["alignment"]["case"], 0) + 1
        assert p["by_alignment"] == dict(sorted(cases.items()))


def test_the_boundary_at_m1_m2_equal_1_is_found_and_named(client):
    """Seed 001: at m1 m2 = 1 families appear ((3.2) needs m1 m2 != 1; (3.8) has m1 m2 - 1 under the root).

    Here the real count is 464 on both sides, so only the probe at the condition's exact root sees it; from 17/10
    bisection also meets the change at m1 = 7/4, where p2 of (3.7) vanishes (a root of (3.8) reaches a23 = 0).
    """
    req = {
        "model": "two-body",
        "fixed": {"m2": "1/2", "n1": "1/3", "n2": "5/7"},
        "sweep": [{"name": "m1", "from": "17/10", "to": "23/10", "steps": 2}],
        "refine": 2,
    }
    atlas = client.post("/v1/atlas", json=req).json()
    named = {b["name"]: b for b in atlas["bifurcations"]}
    assert named["m1 m2 = 1"]["values"] == ["2"], atlas["bifurcations"]
    assert named["(2 m1 m2 - 4)^2 = (m1 + m2)^2"]["values"] == ["7/4"]
    point = next(b for b in atlas["boundaries"] if b["kind"] == "point")
    assert point["interval"] == ["2", "2"] and point["families"][0] > 0
    change = next(b for b in atlas["boundaries"] if b["kind"] == "change")
    lo, hi = (Fraction(v) for v in change["interval"])
    assert lo <= Fraction(7, 4) <= hi and hi - lo <= Fraction(6, 10) / 2**2
    assert change["counts"][0] != change["counts"][1]


def test_m1_m2_equal_4_is_found_by_solving_at_the_value(client):
    """(3.8): at m1 m2 = 4 solutions pass through infinity: the complex count drops there, not around it."""
    req = {
        "model": "two-body",
        "fixed": {"m2": "1/2", "n1": "1/3", "n2": "5/7"},
        "sweep": [{"name": "m1", "from": "77/10", "to": "84/10", "steps": 2}],
        "refine": 0,
    }
    atlas = client.post("/v1/atlas", json=req).json()
    point = next(b for b in atlas["boundaries"] if b["kind"] == "point")
    assert point["interval"] == ["8", "8"] and point["crossings"][0]["name"] == "m1 m2 = 4"
    assert point["complex_counts"][0] < min(p["complex_count"] for p in atlas["points"]) == 960
    assert {"name": "m1 m2 = 4", "values": ["8"]}.items() <= next(
        b for b in atlas["bifurcations"] if b["name"] == "m1 m2 = 4"
    ).items()


def test_an_axisymmetric_body_is_a_point_boundary_with_families_and_drawn_as_such(client):
    """D3_1 = C_1 - B_1 = 0 exactly at m1 + n1 = 0: every equilibrium of body 1 lies on a family there."""
    req = {
        "model": "two-body",
        "fixed": {"m1": "3/10", "m2": "-7/10", "n2": "17/10"},
        "sweep": [{"name": "n1", "from": "-1/2", "to": "-1/10", "steps": 2}],
        "refine": 0,
    }
    atlas = client.post("/v1/atlas", json=req).json()
    point = next(
        b for b in atlas["boundaries"] if b["kind"] == "point" and b["interval"] == ["-3/10", "-3/10"]
    )
    assert "m1 + n1 = 0" in [c["name"] for c in point["crossings"]]
    assert point["families"][0] > 0 and point["counts"][0] == 0
    assert all(p["families"] == 0 and p["complete"] for p in atlas["points"])
    svg = client.post("/v1/atlas/figure", json={**req, "format": "svg"})
    assert svg.status_code == 200 and "m1 + n1 = 0" in svg.text


def test_crossings_find_the_exact_roots_of_the_conditions():
    params = {"m1": Fraction(0), "m2": Fraction(1, 2), "n1": Fraction(1, 3), "n2": Fraction(5, 7)}
    found = {
        c.name: c for c in crossings(MODELS["two-body"].conditions, params, "m1", Fraction(1), Fraction(9))
    }
    assert found["m1 m2 = 1"].value == "2" and found["m1 m2 = 4"].value == "8"
    assert found["(2 m1 m2 - 4)^2 = (m1 + m2)^2"].value == "7/4"
    assert "m1^2 = 1" in found and found["m1^2 = 1"].value == "1"
    assert not any(c.name.startswith("n") for c in found.values())


def test_large_two_body_atlas_asks_for_a_job(client):
    req = {
        "model": "two-body",
        "fixed": {"n1": "1/3", "n2": "5/7"},
        "sweep": [
            {"name": "m1", "from": "-3", "to": "3", "steps": 100},
            {"name": "m2", "from": "-2", "to": "2", "steps": 100},
        ],  # 10,000 two-body solves: over 300 s even at 0.03 s a point
    }
    answer = client.post("/v1/atlas", json=req)
    assert answer.status_code == 413
    assert answer.json()["use"] == "/v1/jobs" and answer.json()["job"]["path"] == "/v1/atlas"


def test_a_synchronous_atlas_that_outgrows_the_budget_stops_with_413_and_keeps_its_points(db, monkeypatch):
    """The estimate (grid points) cannot foresee the refinement: the atlas stops at the budget, points kept."""
    import dataclasses

    fast = dataclasses.replace(MODELS["rigid-body"], seconds_per_point=1e-3)  # the estimate lets it start
    monkeypatch.setitem(MODELS, "rigid-body", fast)
    settings = Settings(db_path=db.with_name("outgrown.sqlite3"), run_jobs=False, sync_budget_seconds=0.2)
    req = rigid(
        2,
        [
            {"name": "A", "from": "1/3", "to": "5/3", "steps": 6},
            {"name": "B", "from": "1/3", "to": "5/3", "steps": 2},
        ],
        refine=12,
    )
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        answer = c.post("/v1/atlas", json=req)
        assert answer.status_code == 413 and "kept" in answer.json()["detail"], answer.text
        assert PointStore(settings.db_path, "any").count() >= 1  # every point counted before the stop


@pytest.mark.parametrize(
    "change, message",
    [
        ({"sweep": [{"name": "D", "from": 1, "to": 2, "steps": 3}]}, "not a parameter"),
        ({"fixed": {"C": 2, "A": 1}}, "both fixed and swept"),
        ({"fixed": {}}, "give a value"),
        (
            {
                "fixed": {"C": 2},
                "sweep": [
                    {"name": "A", "from": 1, "to": 2, "steps": 200},
                    {"name": "B", "from": 1, "to": 2, "steps": 200},
                ],
            },
            "at most",
        ),
        ({"sweep": [{"name": "A", "from": 1, "to": 1, "steps": 3}]}, "must differ"),
        ({"coupling_sign": -1}, "two-body"),
        ({"refine": 40}, "less than or equal"),
        ({"sweep": []}, "at least 1"),
    ],
)
def test_bad_atlas_requests_get_field_messages(client, change, message):
    req = {
        **rigid(2, [{"name": "A", "from": 1, "to": 2, "steps": 3}]),
        "fixed": {"C": 2, "B": "3/2"},
        **change,
    }
    answer = client.post("/v1/atlas", json=req)
    assert answer.status_code == 422, answer.text
    assert message in answer.json()["message"]


def test_csv_png_svg_come_from_the_stored_points(client, db):
    req = rigid(
        2,
        [
            {"name": "A", "from": "1/2", "to": "3/2", "steps": 4},
            {"name": "B", "from": "1/2", "to": "3/2", "steps": 3},
        ],
        refine=1,
    )
    first = client.post("/v1/atlas", json=req).json()
    assert len(first["points"]) == 12 and first["shape"] == [4, 3]
    assert {"A + B = C", "A = B"} <= {b["name"] for b in first["bifurcations"]}
    rows = list(csv.DictReader(io.StringIO(client.post("/v1/atlas/csv", json=req).text)))
    assert [(r["A_exact"], r["B_exact"], int(r["count"])) for r in rows] == [
        (p["exact"]["A"], p["exact"]["B"], p["count"]) for p in first["points"]
    ]
    png = client.post("/v1/atlas/figure", json={**req, "format": "png"})
    assert png.headers["content-type"] == "image/png" and png.content[:8] == b"\x89PNG\r\n\x1a\n"
    svg = client.post("/v1/atlas/figure", json={**req, "show": "stable"})
    assert svg.headers["content-type"].startswith("image/svg+xml")
    ET.fromstring(svg.content)
    again = client.post(
        "/v1/atlas", json={**req, "refine": 0, "probe": False}
    ).json()  # another request, same grid
    assert again["computed"] == 0 and again["cached"] == 12
    assert again["points"] == first["points"]
    assert PointStore(db, "0.1.0").count() >= 12


JOB_DB = {}


def job_app():
    """The application a job runs its path on (ORBEQ_APP): the same store as the test's server."""
    return create_app(Settings(db_path=JOB_DB["path"], run_jobs=False))


def test_an_atlas_job_counts_its_points_in_its_child_and_a_synchronous_atlas_reads_them(tmp_path):
    JOB_DB["path"] = tmp_path / "orbeq.sqlite3"
    settings = Settings(db_path=JOB_DB["path"], poll_seconds=0.2, app_ref=f"{__name__}:job_app")
    req = rigid(
        3,
        [
            {"name": "A", "from": "1", "to": "2", "steps": 5},
            {"name": "B", "from": "1", "to": "2", "steps": 4},
        ],
    )
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        job = c.post("/v1/jobs", json={"path": "/v1/atlas", "request": req}).json()
        final, seen = wait_for(c, job["id"], timeout=300)
        assert final["state"] == "done", final
        result = final["result"]
        assert result["computed"] >= 20 and len(result["points"]) == 20
        sync = c.post("/v1/atlas", json={**req, "probe": False, "refine": 1}).json()
    assert (
        sync["computed"] == 0 and sync["points"] == result["points"]
    )  # refine 1's midpoints are refine 2's first


def _route_sees_scheduler() -> str | None:
    """A job task's view: POST in process to a sync route that asks which scheduler its worker has."""
    from fastapi import FastAPI

    from service.atlas_runner import worker_scheduler
    from service.jobs import post_in_process

    app = FastAPI()
    app.post("/where")(lambda: {"scheduler": worker_scheduler()})
    return post_in_process(app, "/where", {})[1]["scheduler"]


def test_a_route_inside_a_dask_task_finds_the_worker_scheduler_and_outside_none():
    from distributed import Client, LocalCluster

    from service.atlas_runner import worker_scheduler

    assert worker_scheduler() is None
    with (
        LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        assert (
            client.submit(_route_sees_scheduler, pure=False).result(timeout=60) == cluster.scheduler_address
        )


_CYCLES_SCRIPT = """
import gc, json, sys
from mechanics.models import collector_paused, count_point
out = []
for model, params in json.loads(sys.argv[1]):
    count_point(model, params)  # first use: imports and caches, not garbage
    gc.collect()
    states = []
    for enabled in (True, False):
        (gc.enable if enabled else gc.disable)()
        with collector_paused():
            inside = not gc.isenabled()
            with collector_paused():  # nested, as a count inside a count
                count_point(model, params)
            inside = inside and not gc.isenabled()
        states.append((inside, gc.isenabled() == enabled))
        gc.enable()
    out.append([states, gc.collect(), len(gc.garbage)])
print(json.dumps(out))
"""


@settings(max_examples=2, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(
        st.tuples(
            st.sampled_from(["two-body", "rigid-body"]),
            st.integers(-24, 24).filter(lambda k: k != 0 and abs(k) != 10),
            st.integers(-24, 24).filter(lambda k: k != 0 and abs(k) != 10),
        ),
        min_size=2,
        max_size=3,
    )
)
@example(
    [("two-body", 7, -7), ("rigid-body", 1, 2)]
)  # m1 = -m2 = n1: the dimension's search made cycles (CI)
def test_a_count_makes_no_reference_cycles_and_leaves_the_collector_as_it_was(points):
    """The collector is paused while a point is counted (mechanics.models.collector_paused): it costs nothing only if
    a count at a generic point leaves no cyclic garbage behind (a point the model excludes, m1 = 0, raises inside
    and leaves its traceback's cycles: collected once the collector is back), and it is safe only if the collector's
    state comes back after the count. In a process of its own: this one's other threads (test clients, clusters)
    make garbage of their own meanwhile."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    requests = [
        (
            model,
            {"m1": f"{a}/10", "m2": "-7/10", "n1": f"{b}/10", "n2": "17/10", "coupling_sign": "1"}
            if model == "two-body"
            else {"A": "3", "B": f"{30 + abs(a)}/10", "C": f"{80 + abs(b)}/20"},
        )
        for model, a, b in points
    ]
    root = Path(__file__).resolve().parents[2]
    run = subprocess.run(
        [sys.executable, "-c", _CYCLES_SCRIPT, json.dumps(requests)],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    for states, collected, uncollectable in json.loads(run.stdout):
        assert states == [[True, True], [True, True]]
        assert collected == 0 and uncollectable == 0


small = st.fractions(min_value=-5, max_value=5, max_denominator=12)


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(["dimensionless", "physical"]),
    st.data(),
    small,
    st.fractions(min_value=0, max_value=3, max_denominator=8),
)
def test_segment_roots_are_sympys_roots_of_the_substituted_condition(kind, data, lo, width):
    """mechanics.atlas.bifurcation.segment_roots (FLINT restriction, certified exclusion, sympy only for the roots)
    against sympy's symbolic route (`_roots_in` of condition.subs): the same exact roots, as the same text."""
    from mechanics.atlas.bifurcation import _roots_in, segment_roots
    from mechanics.rigid_body.atlas import RIGID_BODY_ATLAS
    from mechanics.two_body.atlas import PHYSICAL_TWO_BODY_ATLAS, TWO_BODY_CONDITIONS

    conditions = TWO_BODY_CONDITIONS if kind == "dimensionless" else PHYSICAL_TWO_BODY_ATLAS.conditions
    conditions = conditions + RIGID_BODY_ATLAS.conditions
    condition = data.draw(st.sampled_from(conditions)).polynomial
    names = sorted(str(s) for s in condition.free_symbols)
    axis = data.draw(st.sampled_from(names))
    positive = st.fractions(min_value=Fraction(1, 10), max_value=40, max_denominator=10)
    params = {
        n: data.draw(positive if ("mass" in n or "inertia" in n) else small) for n in names if n != axis
    }
    if width == 0 and data.draw(
        st.booleans()
    ):  # an exact root at the end: lo itself a root, where one is rational
        roots = _roots_in(
            condition.subs({sympy.Symbol(k): v for k, v in params.items()}), sympy.Symbol(axis), -9, 9
        )
        rational = [r for r in roots if r.is_Rational]
        if rational:
            lo = Fraction(int(rational[0].p), int(rational[0].q))
    hi = lo + width
    subs = {sympy.Symbol(k): sympy.Rational(v.numerator, v.denominator) for k, v in params.items()}
    expected = _roots_in(condition.subs(subs), sympy.Symbol(axis), lo, hi)
    assert [str(r) for r in segment_roots(condition, params, axis, lo, hi)] == [str(r) for r in expected]


@given(st.lists(st.integers(0, 10_000), unique=True, max_size=300))
def test_runs_of_keep_the_points_in_order_and_every_worker_busy(todo):
    from service.atlas_runner import POINTS_PER_TASK, runs_of

    runs = runs_of(todo)
    assert [i for run in runs for i in run] == todo
    assert all(1 <= len(run) <= POINTS_PER_TASK for run in runs)
    assert len(runs) >= min(16, len(todo))


def test_points_counted_in_runs_on_dask_are_the_points_counted_inline():
    """PointCounter on a cluster (runs of neighbours, one task each) gives every point's count in its place, with
    progress after each point, as counting them in this thread does."""
    from distributed import Client, LocalCluster

    from service.atlas_runner import PointCounter

    batch = [{"A": Fraction(3), "B": Fraction(30 + k, 10), "C": Fraction(80 + 3 * k, 20)} for k in range(40)]
    inline = PointCounter("rigid-body")(batch, lambda done, total: None)
    seen: list[tuple[int, int]] = []
    with (
        LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        counter = PointCounter("rigid-body", client=client)
        spread = counter(batch, lambda done, total: seen.append((done, total)))
    assert [p.to_dict() | {"seconds": 0} for p in spread] == [p.to_dict() | {"seconds": 0} for p in inline]
    assert counter.computed == len(batch) and [d for d, _ in seen] == list(range(len(batch) + 1))

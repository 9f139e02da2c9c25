"""Pictures of the spatial models: the projection, the panels against the JSON answers, the options, a browser."""

from __future__ import annotations

import math
import re
import time
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from chromium import needs_chromium, screenshot
from fastapi.testclient import TestClient
from hypothesis import example, given, settings
from hypothesis import strategies as st

from mechanics.drawing.spatial import (
    BoxBody,
    axis_marks,
    box_edges,
    box_half_sizes,
    chosen,
    convex_hull,
    corners,
    drawing,
    hinged_centres,
    polygon_area,
    project,
    rigid_body_panel,
    sample_matrices,
)
from schemas.figures import TwoBodyFigureRequest
from service.app import create_app
from service.routes.two_body_figure import figure_of, geometry_of
from service.settings import Settings

SVG = "{http://www.w3.org/2000/svg}"
RIGID = {"inertia": {"A": 30, "B": 40, "C": 50}}
TWO = {  # body 1 hinged at its centre of mass (a1 = 0, so K = M a1 a2 = 0): a physical input that solves in seconds
    "body1": {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 0},
    "body2": {"mass": 50, "inertia": {"A": 10, "B": 25, "C": 30}, "hinge": -1},
}
TWO_ALONE = (  # each body of TWO on its own: K = 0 leaves body i a rigid body of moments A_i, B_i + M a_i^2, C_i + M a_i^2
    {"inertia": {"A": 30, "B": 40, "C": 50}},
    {"inertia": {"A": 10, "B": "175/3", "C": "190/3"}},  # M = 100 * 50 / 150 = 100/3, a2^2 = 1
)


# ---------------------------------------------------------------- the projection (pure functions)


def rotation(q) -> np.ndarray:
    """The rotation matrix of a (non-normalised) quaternion."""
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


quaternions = st.tuples(*[st.floats(-1, 1) for _ in range(4)]).filter(lambda q: np.linalg.norm(q) > 0.1)
halves = st.tuples(*[st.floats(0.1, 3) for _ in range(3)])


def test_box_half_sizes_give_back_the_moments():
    """A uniform box of half sizes h has A = m (h_y^2 + h_z^2) / 3, cyclically."""
    m, A, B, C = 7.0, 30.0, 40.0, 50.0
    hx, hy, hz = box_half_sizes(m, A, B, C)
    assert math.isclose(m * (hy**2 + hz**2) / 3, A)
    assert math.isclose(m * (hx**2 + hz**2) / 3, B)
    assert math.isclose(m * (hx**2 + hy**2) / 3, C)


def test_identity_orientation_projects_to_the_x_z_rectangle():
    body = BoxBody((0.0, 0.0, 0.0), tuple(map(tuple, np.eye(3))), (2.0, 1.0, 0.5), "1")
    hull = convex_hull([project(p) for p in corners(body)])
    assert sorted(hull) == sorted((sx * 2.0, sz * 0.5) for sx in (1, -1) for sz in (1, -1))
    marks = {m.name: m for m in axis_marks(BoxBody(body.centre, body.R, body.half, "1", 0, (3.0, 3.0, 3.0)))}
    assert marks["y"].end_on and not marks["x"].end_on and not marks["z"].end_on
    assert all(solid for _, solid in marks["x"].ends)  # in the orbital plane: both halves solid
    assert sorted(p for p, _ in marks["x"].ends) == [(-3.0, 0.0), (3.0, 0.0)]


@settings(max_examples=60, deadline=None)
@given(quaternions, halves)
@example((1.0, 0.5625, 1.0, 0.5625), (1.0, 1.0, 1.0))  # an axis exactly in the plane, coordinates 1 +- 2e-16
@example((1.0, 0.5, 0.0, 1e-12), (1.0, 1.0, 1.0))  # nearly so: coordinates 1 +- 1e-12
def test_hull_area_is_the_projected_area_of_the_box(q, h):
    """Projected area of a box on a plane of normal n: 4 sum_k (product of the other two h) |n . e_k| (n = Y)."""
    R = rotation(q)
    body = BoxBody((0.0, 0.0, 0.0), tuple(map(tuple, R)), h, "1")
    hull = convex_hull([project(p) for p in corners(body)])
    area = 4 * (h[1] * h[2] * abs(R[1, 0]) + h[0] * h[2] * abs(R[1, 1]) + h[0] * h[1] * abs(R[1, 2]))
    assert math.isclose(polygon_area(hull), area, rel_tol=1e-9, abs_tol=1e-9)
    # a box seen with three faces showing is a hexagon and shows 9 of its 12 edges; the 3 hidden ones meet at the
    # corner furthest from the viewer (largest Y)
    if min(abs(R[1, k]) for k in range(3)) > 1e-6:
        assert len(hull) == 6
        hidden = [(p, q) for p, q, v in box_edges(body) if not v]
        far = project(max(corners(body), key=lambda c: c[1]))
        assert len(hidden) == 3 and all(min(math.dist(p, far), math.dist(q, far)) < 1e-9 for p, q in hidden)


def test_box_with_one_axis_in_the_plane_projects_to_four_corners():
    a = 0.3
    R = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])  # turned about Z
    hull = convex_hull(
        [project(p) for p in corners(BoxBody((0, 0, 0), tuple(map(tuple, R)), (1, 2, 3), "1"))]
    )
    assert len(hull) == 4


@settings(max_examples=40, deadline=None)
@given(quaternions)
def test_a_half_axis_toward_the_viewer_is_solid(q):
    R = rotation(q)
    body = BoxBody((0.0, 0.0, 0.0), tuple(map(tuple, R)), (1.0, 1.0, 1.0), "1", 0, (2.0, 2.0, 2.0))
    for m in axis_marks(body):
        k = "xyz".index(m.name)
        (plus, plus_solid), (minus, minus_solid) = m.ends
        assert np.allclose(plus, (2 * R[0, k], 2 * R[2, k]))
        if abs(R[1, k]) > 1e-6:
            assert plus_solid == (R[1, k] < 0) and minus_solid == (R[1, k] > 0)


@settings(max_examples=40, deadline=None)
@given(quaternions, quaternions, st.floats(-3, 3), st.floats(-3, 3), st.floats(0.1, 100), st.floats(0.1, 100))
def test_hinge_points_coincide_and_the_centre_of_mass_is_at_the_origin(q1, q2, a1, a2, M1, M2):
    R1, R2 = rotation(q1), rotation(q2)
    c1, c2, h = hinged_centres(R1, R2, a1, a2, M1, M2)
    assert np.allclose(np.asarray(c1) + a1 * R1[:, 0], h) and np.allclose(np.asarray(c2) + a2 * R2[:, 0], h)
    assert np.allclose(M1 * np.asarray(c1) + M2 * np.asarray(c2), 0)


def test_family_member_from_rows_two_and_three():
    R = rotation((0.3, -0.2, 0.9, 0.1))
    (full,) = sample_matrices(list(R[1]) + list(R[2]), 1)
    assert np.allclose(full, R)
    a, b = sample_matrices(list(R.ravel()) + list(R.T.ravel()), 2)
    assert np.allclose(a, R) and np.allclose(b, R.T)


def test_chosen_keeps_the_verdicts_asked_for_most_stable_first():
    v = ["unstable", "stable", "undetermined", "linearly_stable", "stable"]
    assert chosen(v, "stable") == [1, 4]
    assert chosen(v, "not-unstable") == [1, 4, 3, 2]
    assert sorted(chosen(v, "all")) == list(range(5)) and chosen(v, "all")[-1] == 0


def test_a_turn_by_pi_about_a_body_axis_draws_the_same():
    R = rotation((0.4, 0.1, -0.7, 0.2))
    half = (1.0, 2.0, 3.0)
    turned = R @ np.diag([1, -1, -1])
    a, b = rigid_body_panel(R, half, "t"), rigid_body_panel(turned, half, "t")
    from mechanics.drawing.spatial import signature

    assert signature(a) == signature(b)
    assert signature(a) != signature(
        rigid_body_panel(R @ np.diag([-1, -1, 1]) @ rotation((1, 0.2, 0, 0)), half, "t")
    )
    da = drawing(a.bodies[0])
    assert sorted(da.hull) == sorted(drawing(b.bodies[0]).hull)


# ---------------------------------------------------------------- the SVG against the JSON answers


def panels_of(svg: str) -> list[ET.Element]:
    root = ET.fromstring(svg)
    assert root.tag == SVG + "svg"
    return [g for g in root.iter(SVG + "g") if g.get("class") == "spatial-panel"]


def refs_of(panel: ET.Element) -> list[int]:
    return [int(r.split("/")[1]) for r in panel.get("data-refs").split() if r.startswith("equilibria/")]


def texts_of(panel: ET.Element) -> list[str]:
    return ["".join(t.itertext()) for t in panel.iter(SVG + "text")]


def page_title(svg: str) -> str:
    return ET.fromstring(svg).find(SVG + "title").text


def verdict_of_title(text: str) -> str:
    return text.split(" \u00b7 ")[0].replace("linearly stable", "linearly_stable")


def degrees(a: dict) -> list[str]:
    return [
        f"{abs(math.degrees(a[k])) if abs(math.degrees(a[k])) < 0.05 else math.degrees(a[k]):.1f}\u00b0"
        for k in ("pitch", "yaw", "roll")
    ]


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    """The application on a store of its own that keeps no answers: every request is computed."""
    settings = Settings(
        db_path=tmp_path_factory.mktemp("figures") / "orbeq.sqlite3", store_results=False, run_jobs=False
    )
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


@pytest.fixture(scope="module")
def rigid(client):
    answer = client.post("/v1/rigid-body/equilibria", json=RIGID)
    figure = client.post("/v1/rigid-body/figure", json={**RIGID, "columns": 3})
    assert answer.status_code == 200 and figure.status_code == 200
    return answer.json(), figure


def test_rigid_body_figure_is_the_json_answer(rigid):
    answer, figure = rigid
    assert figure.headers["content-type"].startswith("image/svg+xml")
    panels = panels_of(figure.text)
    refs = [refs_of(p) for p in panels]
    assert sorted(k for r in refs for k in r) == list(range(answer["count"])) == list(range(24))
    # the 24 are the 6 assignments of the principal axes to the orbital axes, each with 4 turns by pi:
    # one picture per assignment, and the 4 equilibria of a picture have the same |R|
    assert len(panels) == 6 and all(len(r) == 4 for r in refs)
    for p, r in zip(panels, refs):
        absR = {
            tuple(np.round(np.abs(answer["equilibria"][k]["direction_cosines"]["body1"]), 9).ravel())
            for k in r
        }
        assert len(absR) == 1
        title, *rest = texts_of(p)
        assert title.endswith("(x4)")
        assert {answer["equilibria"][k]["stability"]["verdict"] for k in r} == {verdict_of_title(title)}
        first = answer["equilibria"][r[0]]["angles"]["body1"]
        assert all(d in " ".join(rest) for d in degrees(first))
    stable = [k for k, e in enumerate(answer["equilibria"]) if e["stability"]["verdict"] == "stable"]
    assert refs[0] == stable  # the most stable first
    assert "24 equilibria, 4 stable" in page_title(figure.text)


def test_rigid_body_options(client, rigid):
    answer, _ = rigid
    stable = [k for k, e in enumerate(answer["equilibria"]) if e["stability"]["verdict"] == "stable"]
    one = panels_of(client.post("/v1/rigid-body/figure", json={**RIGID, "which": "stable"}).text)
    assert [refs_of(p) for p in one] == [stable]
    each = panels_of(client.post("/v1/rigid-body/figure", json={**RIGID, "merge": False}).text)
    assert len(each) == 24 and all(len(refs_of(p)) == 1 for p in each)
    r = client.post("/v1/rigid-body/figure", json={**RIGID, "max_panels": 2})
    assert len(panels_of(r.text)) == 2 and "showing 2 of 6 pictures" in page_title(r.text)


def test_rigid_body_with_equal_moments_draws_one_member_of_each_family(client):
    """B = C: no isolated equilibrium; each of the three families is drawn by the member its answer gives, titled
    with the family's verdict."""
    body = {"inertia": {"A": 30, "B": 40, "C": 40}}
    answer = client.post("/v1/rigid-body/equilibria", json=body).json()
    r = client.post("/v1/rigid-body/figure", json=body)
    assert r.status_code == 200 and len(panels_of(r.text)) == len(answer["families"]) == 3
    for f in answer["families"]:
        assert f"family (1-parameter), {f['stability']['verdict']}" in r.text
    assert "not drawn" not in r.text


@pytest.fixture(scope="module")
def two(client):
    answer = client.post("/v1/two-body/equilibria", json=TWO)
    figure = client.post("/v1/two-body/figure", json={**TWO, "which": "stable"})
    assert answer.status_code == 200 and figure.status_code == 200
    return answer.json(), figure


def verdict_indices(answer, keep) -> list[int]:
    return [k for k, e in enumerate(answer["equilibria"]) if keep(e["stability"]["verdict"])]


def abs_matrix(R) -> tuple:
    return tuple(np.round(np.abs(np.asarray(R)), 9).ravel())


def test_two_body_figure_is_the_json_answer(client, two):
    answer, figure = two
    panels = panels_of(figure.text)
    stable = verdict_indices(answer, lambda v: v == "stable")
    assert sorted(k for p in panels for k in refs_of(p)) == stable
    # uncoupled (K = 0): 24 x 24 equilibria (SPEC.md), the stable ones are pairs of stable rigid bodies, 4 x 4
    assert answer["count"] == 576 and len(stable) == 16
    for body, alone in zip(("body1", "body2"), TWO_ALONE):
        rigid = client.post("/v1/rigid-body/equilibria", json=alone).json()
        expected = {
            abs_matrix(e["direction_cosines"]["body1"])
            for e in rigid["equilibria"]
            if e["stability"]["verdict"] == "stable"
        }
        assert {abs_matrix(answer["equilibria"][k]["direction_cosines"][body]) for k in stable} == expected
    # body 1 turns about its centre, the hinge: its 4 stable turns draw the same; body 2's turn about its x-axis
    # (through the hinge) too; its other turns swing it to the other side of the hinge: 2 pictures of 8
    assert len(panels) == 2
    for p in panels:
        title, *rest = texts_of(p)
        assert verdict_of_title(title) == "stable" and title.endswith("(x8)")
        e = answer["equilibria"][refs_of(p)[0]]
        assert all(d in " ".join(rest) for d in degrees(e["angles"]["body1"]) + degrees(e["angles"]["body2"]))
    assert f"{answer['count']} equilibria, 16 stable" in page_title(figure.text)


def hinge_and_arm_ends(panel: ET.Element):
    (hinge,) = [c for c in panel.iter(SVG + "circle") if c.get("class") == "hinge"]
    arms = [l for l in panel.iter(SVG + "line") if l.get("class") == "arm"]
    return (float(hinge.get("cx")), float(hinge.get("cy"))), [
        (float(l.get("x2")), float(l.get("y2"))) for l in arms
    ]


def test_two_body_hinge_points_coincide_in_the_drawing(two):
    _, figure = two
    for p in panels_of(figure.text):
        hinge, ends = hinge_and_arm_ends(p)
        assert len(ends) == 2 and all(math.dist(hinge, e) < 0.02 for e in ends)


def test_two_body_default_and_limits(client, two):
    answer, stable_figure = two
    default = client.post("/v1/two-body/figure", json=TWO)  # the answer is cached: no second solve
    assert default.status_code == 200
    drawn = sorted(k for p in panels_of(default.text) for k in refs_of(p))
    assert drawn == verdict_indices(answer, lambda v: v != "unstable")
    r = client.post("/v1/two-body/figure", json={**TWO, "which": "all", "max_panels": 10, "columns": 5})
    panels = panels_of(r.text)
    total = re.search(r"showing 10 of (\d+) pictures", page_title(r.text))
    assert len(panels) == 10 and total and int(total.group(1)) > 10
    # the 10 shown are the most stable: the stable pictures come first
    n = len(panels_of(stable_figure.text))
    assert [verdict_of_title(texts_of(p)[0]) == "stable" for p in panels] == [True] * n + [False] * (10 - n)


def test_dimensionless_input_draws_unit_cubes_with_hinges_at_one(two):
    """Dimensionless input has no geometry: unit cubes, hinges at a1 = 1, a2 = sign K. Drawn here on the
    orientations of TWO's answer (a drawing test: any orientations will do), the hinges must still meet."""
    answer, _ = two
    req = TwoBodyFigureRequest.model_validate(
        {
            "dimensionless": {"m1": "3/10", "m2": "-7/10", "n1": "1/2", "n2": "17/10", "coupling_sign": -1},
            "which": "stable",
        }
    )
    g = geometry_of(req)
    assert g.halves == ((0.5, 0.5, 0.5),) * 2 and g.hinges == (1.0, -1.0) and g.masses == (1.0, 1.0)
    from schemas.two_body import TwoBodyResponse

    svg = figure_of(TwoBodyResponse.model_validate(answer), g, req)
    assert "unit cubes" in svg
    panels = panels_of(svg)
    assert sorted(k for p in panels for k in refs_of(p)) == verdict_indices(answer, lambda v: v == "stable")
    for p in panels:
        hinge, ends = hinge_and_arm_ends(p)
        assert all(math.dist(hinge, e) < 0.02 for e in ends)


def test_two_body_figure_over_the_budget_is_413_like_the_json_answer(tmp_path):
    """58-digit rationals: a solve estimated longer than the synchronous budget, for both paths.

    The estimate (about 32 s of the cost model, times this machine's calibrated factor) is compared with a 2 s budget,
    so that it is over the budget on a fast machine too: answered from the estimate, never by running to the limit."""
    settings = Settings(
        db_path=tmp_path / "orbeq.sqlite3", store_results=False, run_jobs=False, sync_budget_seconds=2.0
    )
    big = "123456789012345678901234567890123456789012345678901234567"
    body = {
        "dimensionless": {
            "m1": f"{big}7/{big}1",
            "m2": f"{big}3/{big}9",
            "n1": f"{big}1/{big}3",
            "n2": f"{big}9/{big}7",
            "coupling_sign": 1,
        }
    }
    with TestClient(create_app(settings), raise_server_exceptions=False) as client:
        for path in ("/v1/two-body/equilibria", "/v1/two-body/figure"):
            start = time.monotonic()
            r = client.post(path, json=body)
            assert r.status_code == 413 and r.json()["use"] == "/v1/jobs", path
            assert "estimated" in r.json()["detail"] or time.monotonic() - start < 10, r.text


@pytest.mark.parametrize(
    "path, body, field",
    [
        ("/v1/rigid-body/figure", {**RIGID, "which": "maybe"}, "which"),
        ("/v1/rigid-body/figure", {**RIGID, "columns": 0}, "columns"),
        ("/v1/rigid-body/figure", {**RIGID, "max_panels": 0}, "max_panels"),
        ("/v1/rigid-body/figure", {**RIGID, "colour": "red"}, "colour"),
        ("/v1/rigid-body/figure", {"inertia": {"A": 100, "B": 1, "C": 1}}, "inertia"),
        ("/v1/two-body/figure", {**TWO, "which": "unstable"}, "which"),
        ("/v1/two-body/figure", {**TWO, "merge": "sometimes"}, "merge"),
        ("/v1/two-body/figure", {**TWO, "max_panels": 100000}, "max_panels"),
        ("/v1/two-body/figure", {"body1": TWO["body1"], "which": "all"}, "body"),
        ("/v1/two-body/figure", {"dimensionless": {"m1": 0, "m2": 1, "n1": 1, "n2": 2}}, "dimensionless"),
    ],
)
def test_bad_options_are_422_with_the_field(client, path, body, field):
    r = client.post(path, json=body)
    assert r.status_code == 422
    d = r.json()
    assert any(field in [str(x) for x in e["loc"]] for e in d["detail"]), d


# ---------------------------------------------------------------- in a real browser


def colour_mask(rgb: np.ndarray, hex_colour: str, tol: float = 0.12) -> np.ndarray:
    target = np.array([int(hex_colour[i : i + 2], 16) / 255 for i in (1, 3, 5)])
    return (np.abs(rgb - target) < tol).all(axis=-1)


@needs_chromium
def test_spatial_figures_render_in_chromium(tmp_path, rigid, two):
    blue, red = "#1f77b4", "#d62728"
    axes = ("#ff7f0e", "#2ca02c", "#9467bd")
    for name, svg, bodies in (("rigid", rigid[1].text, (blue,)), ("two", two[1].text, (blue, red))):
        root = ET.fromstring(svg)
        w, h = int(root.get("width")), int(root.get("height"))
        folder = tmp_path / name
        folder.mkdir()
        rgb = screenshot(svg, w, h, str(folder))[..., :3]
        assert rgb.shape[:2] == (h, w)
        assert rgb.std() > 0.05
        assert len(np.unique((rgb * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 50
        for c in bodies + axes:  # the bodies' outlines and the three axis colours are drawn
            assert colour_mask(rgb, c).sum() > 150, (name, c)
        # the boxes' translucent fill: lighter than the outline, same hue as body 1
        fill = (rgb[..., 2] > 0.75) & (rgb[..., 0] < 0.8) & (rgb[..., 0] > 0.55)
        assert fill.sum() > 2000
        assert ((rgb < 0.25).all(axis=-1)).sum() > 1000  # dark text and arrows

"""One satellite, one answer (issue 28): every endpoint that can describe the same system gives the same equilibria
(matrices to 1e-12), the same verdict and margin for each, the same families with the same verdicts, and every
verdict names the motion it judges (`stability.scope`).

Pairs compared, over random satellites (hypothesis), axisymmetric and near-equal moments among them:
- one rigid body and the chain of that one body;
- two bodies in seed 001's geometry and the chain of them; the same bodies in dimensionless form;
- seed 000's three bodies and the planar chain of them (middle body second in the chain).
"""

from __future__ import annotations

import math
from collections import Counter
from fractions import Fraction as F

import numpy as np
import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from service.app import create_app
from service.settings import Settings

HEAVY = settings(
    max_examples=4,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
"""Two-body and three-body pairs: two solves of 0.3-3 s each per example."""
PAIRS = settings(
    max_examples=6,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
MATRIX_TOLERANCE = 1e-12


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    db = tmp_path_factory.mktemp("one-answer") / "orbeq.sqlite3"
    with TestClient(
        create_app(Settings.from_env().with_(db_path=db, store_results=False, run_jobs=False))
    ) as c:
        yield c


def post(client, path: str, body: dict) -> dict:
    r = client.post(path, json=body)
    assert r.status_code == 200, r.text
    return r.json()


def text(q: F) -> str:
    return f"{q.numerator}/{q.denominator}"


moment = st.fractions(min_value=1, max_value=30, max_denominator=4)


@st.composite
def moments(draw, equal: bool | None = None) -> tuple[F, F, F]:
    """Principal moments A, B, C obeying the triangle inequalities; two of them equal, or nearly, when drawn so."""
    a, b = draw(moment), draw(moment)
    kind = (
        draw(st.sampled_from(["distinct", "equal", "near"]))
        if equal is None
        else ("equal" if equal else "distinct")
    )
    if kind == "equal":
        c = b
    elif kind == "near":
        c = b * (1 + F(1, 500))
    else:
        t = draw(st.fractions(min_value=F(1, 10), max_value=F(9, 10), max_denominator=10))
        c = abs(a - b) + t * (a + b - abs(a - b))
    assume(a <= b + c and b <= a + c and c <= a + b and a > 0)
    return a, b, c


def inertia_json(m: tuple[F, F, F]) -> dict:
    return dict(zip("ABC", map(text, m)))


def enclosures(x) -> list[list[float]]:
    """The certified enclosures [lo, hi] of a margin, in order (labels of modes, which name coordinates, left out)."""
    if isinstance(x, dict):
        return [v for k in sorted(x) if k not in ("mode", "meaning") for v in enclosures(x[k])]
    if isinstance(x, list) and len(x) == 2 and all(isinstance(v, float) for v in x):
        return [x]
    if isinstance(x, list):
        return [v for item in x for v in enclosures(item)]
    return []


def overlap(u: list[float], v: list[float]) -> bool:
    """Two enclosures of the same number meet (up to the last bits of their ends' decimal forms)."""
    slack = 1e-12 * max(1.0, abs(u[0]), abs(v[0]))
    return u[0] <= v[1] + slack and v[0] <= u[1] + slack


def same_stability(a: dict, b: dict) -> None:
    """The same verdict in the same scope of motion, and margins whose certified enclosures meet (both engines' boxes
    are certified at radius 1e-13 where Krawczyk's test allows: no route's wider boxes leave undecided what the
    other decides)."""
    assert a["scope"]["motion"] == b["scope"]["motion"] and a["scope"]["hinges"] == b["scope"]["hinges"]
    assert len(a["scope"]["coordinates"]) + len(a["scope"]["removed"]) == len(
        b["scope"]["coordinates"]
    ) + len(b["scope"]["removed"])
    assert a["verdict"] == b["verdict"], (a, b)
    x, y = enclosures(a["margin"]), enclosures(b["margin"])
    if x and y:
        assert len(x) == len(y)
        assert all(overlap(u, v) for u, v in zip(x, y)), (a["margin"], b["margin"])


def matched(
    ours: list[tuple[np.ndarray, dict]], theirs: list[tuple[np.ndarray, dict]]
) -> list[tuple[dict, dict]]:
    """Pairs of stabilities whose equilibria have the same matrices to MATRIX_TOLERANCE: one to one, or fail."""
    assert len(ours) == len(theirs)
    pairs, used = [], set()
    for M, s in ours:
        near = [k for k, (N, _) in enumerate(theirs) if np.max(np.abs(M - N)) <= MATRIX_TOLERANCE]
        assert len(near) == 1, f"{len(near)} matches for {M.ravel()}"
        assert near[0] not in used
        used.add(near[0])
        pairs.append((s, theirs[near[0]][1]))
    return pairs


def same_counts(a: dict, b: dict) -> None:
    for field in ("count", "complete", "isolated_complete", "complex_count", "degree"):
        assert a[field] == b[field], field


def same_families(a: dict, b: dict) -> None:
    key = lambda f: (f["dimension"], f["stability"]["verdict"])  # noqa: E731
    assert Counter(map(key, a["families"])) == Counter(map(key, b["families"]))


def every_verdict_has_a_scope(answer: dict) -> None:
    for e in answer["equilibria"]:
        assert e["stability"]["scope"]["statement"]
    for f in answer["families"]:
        assert f["stability"]["scope"]["statement"]


@PAIRS
@given(moments(), st.fractions(min_value=F(1, 5), max_value=50, max_denominator=5))
def test_one_rigid_body_is_a_chain_of_one(client, m, mass):
    """/v1/rigid-body and /v1/chain with one body: the same 24 (or the same families), verdicts and margins."""
    rigid = post(client, "/v1/rigid-body/equilibria", {"inertia": inertia_json(m)})
    chain = post(
        client, "/v1/chain/equilibria", {"bodies": [{"mass": text(mass), "inertia": inertia_json(m)}]}
    )
    same_counts(rigid, chain)
    same_families(rigid, chain)
    theirs = [(np.array(e["direction_cosines"]["body1"]), e["stability"]) for e in rigid["equilibria"]]
    ours = [(np.array(e["direction_cosines"][0]), e["stability"]) for e in chain["equilibria"]]
    for a, b in matched(ours, theirs):
        same_stability(a, b)
        assert a["scope"]["hinges"] == "none" and a["scope"]["motion"] == "spatial"
    every_verdict_has_a_scope(chain)


hinge = st.fractions(min_value=F(1, 4), max_value=3, max_denominator=4)
mass = st.fractions(min_value=1, max_value=100, max_denominator=2)


@HEAVY
@given(mass, moments(equal=False), hinge, mass, moments(), hinge, st.booleans())
def test_two_bodies_are_a_chain_and_a_dimensionless_point(client, M1, m1, a1, M2, m2, a2, ends):
    """/v1/two-body (physical and dimensionless) and /v1/chain with seed 001's geometry: one answer."""
    a2 = -a2 if ends else a2  # end to end (a1 a2 < 0) or both hinges on one side
    b1 = {"mass": text(M1), "inertia": inertia_json(m1)}
    b2 = {"mass": text(M2), "inertia": inertia_json(m2)}
    two = post(
        client,
        "/v1/two-body/equilibria",
        {"body1": {**b1, "hinge": text(a1)}, "body2": {**b2, "hinge": text(a2)}},
    )
    chain = post(
        client,
        "/v1/chain/equilibria",
        {"bodies": [{**b1, "next": [text(a1), 0, 0]}, {**b2, "prev": [text(a2), 0, 0]}]},
    )
    same_counts(two, chain)
    same_families(two, chain)
    flat = lambda d: np.vstack([np.array(d["body1"]), np.array(d["body2"])])  # noqa: E731
    theirs = [(flat(e["direction_cosines"]), e["stability"]) for e in two["equilibria"]]
    ours = [
        (np.vstack([np.array(R) for R in e["direction_cosines"]]), e["stability"])
        for e in chain["equilibria"]
    ]
    for a, b in matched(ours, theirs):
        same_stability(a, b)
    every_verdict_has_a_scope(chain)

    p = two["parameters"]
    if None in p["m"] or None in p["n"]:
        return  # a D of zero: no dimensionless description of this satellite
    K = F(p["K"])
    point = {
        "m1": p["m"][0],
        "m2": p["m"][1],
        "n1": p["n"][0],
        "n2": p["n"][1],
        "coupling_sign": 1 if K > 0 else -1,
    }
    bare = post(client, "/v1/two-body/equilibria", {"dimensionless": point})
    assert bare["count"] == two["count"] and bare["complete"] == two["complete"]
    pairs = matched([(flat(e["direction_cosines"]), e["stability"]) for e in bare["equilibria"]], theirs)
    for a, b in pairs:  # V alone: the energy test and the odd count decide, the linearisation is out of reach
        assert a["verdict"] in (b["verdict"], "undetermined")
        if a["verdict"] == "stable" or b["verdict"] == "stable":
            assert a["verdict"] == b["verdict"]


@HEAVY
@given(
    st.lists(mass, min_size=3, max_size=3),
    st.lists(moments(), min_size=3, max_size=3),
    hinge,
    hinge,
    hinge,
    hinge,
)
def test_seed_000_is_a_planar_chain_judged_in_space(client, masses, ms, a1, a2, s1, s2):
    """/v1/three-body-planar and the planar chain body 1, body 3, body 2: the same equilibria, each judged in space
    with the same verdict and margin, and the chain's in-plane verdict beside it, labelled."""
    seed = {
        "body1": {"mass": text(masses[0]), "inertia": inertia_json(ms[0]), "hinge": text(a1)},
        "body2": {"mass": text(masses[1]), "inertia": inertia_json(ms[1]), "hinge": text(-a2)},
        "body3": {"mass": text(masses[2]), "inertia": inertia_json(ms[2]), "hinges": [text(-s1), text(s2)]},
    }
    theirs = post(client, "/v1/three-body-planar/equilibria", seed)
    assume(not theirs["families"])  # a degenerate group: the three-body endpoint does not judge its families
    chain = {
        "bodies": [
            {"mass": text(masses[0]), "inertia": inertia_json(ms[0]), "next": [text(a1), 0, 0]},
            {
                "mass": text(masses[2]),
                "inertia": inertia_json(ms[2]),
                "prev": [text(-s1), 0, 0],
                "next": [text(s2), 0, 0],
            },
            {"mass": text(masses[1]), "inertia": inertia_json(ms[1]), "prev": [text(-a2), 0, 0]},
        ],
        "planar": True,
    }
    ours = post(client, "/v1/chain/equilibria", chain)
    assert ours["count"] == theirs["count"] and ours["complete"] == theirs["complete"]
    angles = lambda a: np.array([[math.sin(x), math.cos(x)] for x in a])  # noqa: E731
    mine = [
        (angles([e["pitch"][0], e["pitch"][2], e["pitch"][1]]), e["stability"]) for e in ours["equilibria"]
    ]
    seeds = [(angles(e["alpha"]), e["stability"]) for e in theirs["equilibria"]]
    for a, b in matched_pitch(mine, seeds):
        same_stability(a, b)
        assert a["scope"]["motion"] == "spatial"
        assert len(a["scope"]["coordinates"]) + len(a["scope"]["removed"]) == 9
    for e in ours["equilibria"]:
        plane = e["in_plane_stability"]
        assert plane["scope"]["motion"] == "in-plane" and len(plane["scope"]["coordinates"]) == 3
        if plane["verdict"] == "unstable":  # the plane is invariant: an in-plane growing mode grows in space
            assert e["stability"]["verdict"] == "unstable"
        if e["stability"]["verdict"] == "stable":  # stable in space is stable in the plane
            assert plane["verdict"] == "stable"


def matched_pitch(ours, theirs):
    """As `matched`, on (sin, cos) of the pitch angles (computed from the angles: to 1e-9)."""
    assert len(ours) == len(theirs)
    out = []
    for M, s in ours:
        near = [k for k, (N, _) in enumerate(theirs) if np.max(np.abs(M - N)) <= 1e-9]
        assert len(near) == 1
        out.append((s, theirs[near[0]][1]))
    return out


def test_a_planar_verdict_says_it_is_in_plane_only(client):
    """Data not even in y (a product of inertia J_xy): planar equilibria need not be spatial ones, so the verdict
    is the in-plane one and says so; no spatial verdict is claimed."""
    J = [["1", "1/5", "0"], ["1/5", "2", "0"], ["0", "0", "5/2"]]
    body = {"mass": 1, "inertia_tensor": J}
    answer = post(
        client,
        "/v1/chain/equilibria",
        {
            "bodies": [
                {**body, "next": [1, 0, 0]},
                {"mass": 2, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-1, 0, 0]},
            ],
            "planar": True,
        },
    )
    assert answer["equilibria"]
    for e in answer["equilibria"]:
        assert e["stability"]["scope"]["motion"] == "in-plane"
        assert "nothing of perturbations out of the plane" in e["stability"]["scope"]["statement"]
        assert e["in_plane_stability"] is None


@settings(HEAVY, max_examples=2)
@given(mass, moments(equal=False), hinge, mass, moment, st.fractions(min_value=F(1, 10), max_value=F(19, 10)))
@example(M1=F(10), m1=(F(1), F(3), F(5, 2)), a=F(1), M2=F(2), A2=F(2), ratio=F(3, 2))  # both stable somewhere
def test_a_planar_chain_with_a_disk_at_its_hinge_is_two_rigid_bodies_in_space(
    client, M1, m1, a, M2, A2, ratio
):
    """A body hinged at its centre of mass is decoupled: L = L1(R1) + L2(R2), body 1 a rigid body carrying the
    reduced mass M = M1 M2 / (M1 + M2) at the hinge (inertia J1 + M (|a|^2 I - a a^T)), body 2 a free rigid body.
    Body 2 a disk about its y axis (A = C): the planar chain's families, judged in space, are unstable when either
    rigid body is unstable at that configuration and stable when both are (Routh-reduced about body 2's spin)."""
    B2 = A2 * ratio
    disk = {"A": text(A2), "B": text(B2), "C": text(A2)}
    chain = {
        "bodies": [
            {"mass": text(M1), "inertia": inertia_json(m1), "next": [text(a), 0, 0]},
            {"mass": text(M2), "inertia": disk, "prev": [0, 0, 0]},
        ],
        "planar": True,
    }
    ours = post(client, "/v1/chain/equilibria", chain)
    assert ours["count"] == 0 and ours["families"]
    M = M1 * M2 / (M1 + M2)
    carried = (m1[0], m1[1] + M * a * a, m1[2] + M * a * a)
    one = post(client, "/v1/rigid-body/equilibria", {"inertia": inertia_json(carried)})
    two = post(client, "/v1/rigid-body/equilibria", {"inertia": disk})
    (spin,) = [f for f in two["families"] if abs(abs(f["member"][4]) - 1) < 1e-9]  # its y axis on the normal
    body1 = [(np.array(e["direction_cosines"]["body1"]), e["stability"]) for e in one["equilibria"]]
    checked = 0
    for f in ours["families"]:
        s = f["stability"]
        assert s["scope"]["motion"] == "spatial" and len(s["scope"]["coordinates"]) == 5
        R1 = np.array(f["member"][:9], float).reshape(3, 3)
        (v1,) = [v for R, v in body1 if np.max(np.abs(R - R1)) <= 1e-9]
        verdicts = {v1["verdict"], spin["stability"]["verdict"]}
        if "unstable" in verdicts:
            assert s["verdict"] == "unstable"
            checked += 1
        elif verdicts == {"stable"}:
            assert s["verdict"] == "stable"
            checked += 1
    assert checked

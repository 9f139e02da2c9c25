"""Record the answers of a dozen requests from the suite, one per endpoint and model, as hashes of their bodies.

Used to show that moving code changes no answer: run it before and after, then `--compare` the two files.

    python bench/record_answers.py --out before.json
    python bench/record_answers.py --out after.json --compare before.json

Every request goes through the same ASGI application the server runs (in process, stored answers off, a
throw-away job store), so the hash is of the exact bytes a client would receive, except what changes from run
to run by design: a JSON answer's wall-clock `seconds` are dropped before hashing, and matplotlib is told to
write reproducible SVG (a fixed date from SOURCE_DATE_EPOCH and a fixed `svg.hashsalt` for its element ids).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

ROD = {"A": 0, "B": "1/3", "C": "1/3"}
TWO_PHYSICAL = {  # body 1 hinged at its centre of mass (K = 0), as in tests/drawing/test_figures_spatial.py
    "body1": {"mass": 100, "inertia": {"A": 30, "B": 40, "C": 50}, "hinge": 0},
    "body2": {"mass": 50, "inertia": {"A": 10, "B": 25, "C": 30}, "hinge": -1},
}
ATLAS_RIGID = {
    "model": "rigid-body",
    "fixed": {"B": "2", "C": "3"},
    "sweep": [{"name": "A", "from": "1/2", "to": "7/2", "steps": 3}],
    "refine": 1,
}

REQUESTS: list[tuple[str, str, dict]] = [
    ("rigid-body", "/v1/rigid-body/equilibria", {"inertia": {"A": 30, "B": 40, "C": "50"}}),
    ("rigid-body families", "/v1/rigid-body/equilibria", {"inertia": {"A": 30, "B": 40, "C": 40}}),
    ("rigid-body figure", "/v1/rigid-body/figure", {"inertia": {"A": 30, "B": 40, "C": 50}, "columns": 3}),
    (
        "two-body dimensionless",
        "/v1/two-body/equilibria",
        {"dimensionless": {"m1": "3/10", "m2": "-7/10", "n1": 0.5, "n2": "17/10", "coupling_sign": 1}},
    ),
    (
        "two-body family m1 m2 = 1",
        "/v1/two-body/equilibria",
        {"dimensionless": {"m1": "1/2", "m2": 2, "n1": "1/3", "n2": "5/7"}},
    ),
    ("two-body physical", "/v1/two-body/equilibria", TWO_PHYSICAL),
    ("two-body figure", "/v1/two-body/figure", {**TWO_PHYSICAL, "which": "all", "max_panels": 10}),
    (
        "three-body planar",
        "/v1/three-body-planar/equilibria",
        {
            "body1": {"mass": 1, "inertia": ROD, "hinge": 1},
            "body2": {"mass": 1, "inertia": ROD, "hinge": -1},
            "body3": {"mass": 1, "inertia": ROD, "hinges": [-1, 1]},
        },
    ),
    (
        "three-body figure",
        "/v1/three-body-planar/figure",
        {
            "body1": {"mass": 1, "inertia": ROD, "hinge": 1},
            "body2": {"mass": 1, "inertia": ROD, "hinge": -1},
            "body3": {"mass": 1, "inertia": ROD, "hinges": [-1, 1]},
        },
    ),
    (
        "chain worked example",
        "/v1/chain/equilibria",
        {
            "bodies": [
                {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "next": [1, 0, 0]},
                {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-1, 0, 0]},
            ],
            "planar": True,
        },
    ),
    ("precession", "/v1/cylindrical-precession/stability", {"alpha": "6/5", "eccentricity": "0.1"}),
    (
        "precession chart",
        "/v1/cylindrical-precession/chart",
        {
            "e_max": "0.5",
            "alpha_min": "0.8",
            "alpha_max": 2,
            "e_points": 12,
            "alpha_points": 30,
            "steps": 128,
            "format": "svg",
        },
    ),
    (
        "atlas two-body",
        "/v1/atlas",
        {
            "model": "two-body",
            "fixed": {"m2": "-7/10", "n1": "1/2", "n2": "17/10"},
            "sweep": [{"name": "m1", "from": "3/10", "to": "2/5", "steps": 1}],
            "refine": 0,
        },
    ),
    ("atlas rigid-body", "/v1/atlas", ATLAS_RIGID),
    ("atlas csv", "/v1/atlas/csv", ATLAS_RIGID),
    ("atlas figure", "/v1/atlas/figure", {**ATLAS_RIGID, "format": "svg"}),
]


TIMINGS = {"seconds"}
"""Keys of a JSON answer that hold wall-clock times: the only part of an answer that differs between runs."""


def without_timings(value):
    """The JSON value with every key of TIMINGS removed, at any depth."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def body_bytes(response) -> bytes:
    """The bytes that must not change: the body, a JSON body without its timings."""
    if "json" in response.headers.get("content-type", ""):
        return json.dumps(without_timings(response.json()), sort_keys=True).encode("utf-8")
    return response.content


def reproducible_matplotlib() -> None:
    """matplotlib's SVG without its run-dependent date and random ids, also in the forked children."""
    os.environ["SOURCE_DATE_EPOCH"] = "0"
    rc = Path(tempfile.mkdtemp())
    (rc / "matplotlibrc").write_text("svg.hashsalt: orbeq-record-answers\n")
    os.environ["MATPLOTLIBRC"] = str(rc)


def record() -> dict[str, dict]:
    """{name: {path, status, sha256, bytes, seconds}} for every request of REQUESTS."""
    os.environ["ORBEQ_STORE_RESULTS"] = "0"
    reproducible_matplotlib()
    os.environ.setdefault("ORBEQ_DB", str(Path(tempfile.mkdtemp()) / "record.sqlite"))
    from fastapi.testclient import TestClient

    from service.app import create_app
    from service.settings import Settings

    app = create_app(Settings.from_env().with_(run_jobs=False))
    answers: dict[str, dict] = {}
    with TestClient(app, raise_server_exceptions=False) as client:
        for name, path, body in REQUESTS:
            start = time.perf_counter()
            r = client.post(path, json=body)
            answers[name] = {
                "path": path,
                "status": r.status_code,
                "sha256": hashlib.sha256(body_bytes(r)).hexdigest(),
                "bytes": len(r.content),
                "seconds": round(time.perf_counter() - start, 2),
            }
            print(
                f"{name:28s} {r.status_code} {len(r.content):8d} B {answers[name]['seconds']:6.2f} s",
                flush=True,
            )
    return answers


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--compare", type=Path, help="a file written before; exit 1 if any body differs")
    args = parser.parse_args()
    answers = record()
    args.out.write_text(json.dumps(answers, indent=1) + "\n")
    if args.compare is None:
        return 0
    before = json.loads(args.compare.read_text())
    differ = [n for n in before if before[n]["sha256"] != answers.get(n, {}).get("sha256")]
    for name in before:
        same = "same" if name not in differ else "DIFFERENT"
        print(f"{name:28s} {before[name]['sha256'][:16]} {answers[name]['sha256'][:16]} {same}")
    print(f"{len(before) - len(differ)} of {len(before)} answers byte for byte the same")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())

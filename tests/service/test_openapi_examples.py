"""Every request body of /docs has a worked example that the service answers, the same one examples/ ships.

The examples are read from /openapi.json (what Swagger UI's "Try it out" fills in), POSTed to their path and must
be answered 200 (202 for /v1/jobs); the files in examples/ must be exactly the first example of their endpoint, and
every field of every request model must say what it is (units, frames) in a description.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings

GENERIC_EXACT = "An exact rational: a JSON number"
EXAMPLES_DIR = Path(__file__).resolve().parents[2] / "examples"


def example_file(path: str) -> Path:
    """examples/<path without /v1/, slashes as dashes>.json: /v1/two-body/equilibria -> two-body-equilibria.json."""
    return EXAMPLES_DIR / (path.removeprefix("/v1/").replace("/", "-") + ".json")


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    db = tmp_path_factory.mktemp("examples") / "orbeq.sqlite3"
    return create_app(Settings.from_env().with_(db_path=db, run_jobs=False, store_results=False))


@pytest.fixture(scope="module")
def client(app):
    with TestClient(app, raise_server_exceptions=False) as c:
        yield c


@pytest.fixture(scope="module")
def spec(client):
    answer = client.get("/openapi.json")
    assert answer.status_code == 200
    return answer.json()


def request_schemas(spec: dict) -> dict[str, dict]:
    """POST path -> the component schema of its JSON request body."""
    out = {}
    for path, operations in spec["paths"].items():
        post = operations.get("post")
        if post is None or "requestBody" not in post:
            continue
        ref = post["requestBody"]["content"]["application/json"]["schema"]["$ref"]
        out[path] = spec["components"]["schemas"][ref.rsplit("/", 1)[-1]]
    return out


def referenced(spec: dict, schema: dict) -> list[dict]:
    """`schema` and every component schema it reaches through $ref, each once."""
    seen: dict[str, dict] = {}
    todo = [schema]
    out = []
    while todo:
        node = todo.pop()
        if isinstance(node, dict):
            ref = node.get("$ref")
            if ref is not None:
                name = ref.rsplit("/", 1)[-1]
                if name not in seen:
                    seen[name] = spec["components"]["schemas"][name]
                    out.append(seen[name])
                    todo.append(seen[name])
                continue
            todo.extend(node.values())
        elif isinstance(node, list):
            todo.extend(node)
    return [schema, *out]


def test_every_request_body_has_an_example(spec):
    schemas = request_schemas(spec)
    assert len(schemas) >= 13, sorted(schemas)
    missing = [path for path, schema in schemas.items() if not schema.get("examples")]
    assert not missing, f"no example on {missing}"


def test_every_example_is_answered(client, spec):
    """Each example of each endpoint, as /docs sends it: 200 (the jobs endpoint: 202, a queued job)."""
    failures = []
    for path, schema in request_schemas(spec).items():
        for example in schema["examples"]:
            answer = client.post(path, json=example)
            expected = 202 if path == "/v1/jobs" else 200
            if answer.status_code != expected:
                failures.append((path, example, answer.status_code, answer.text[:300]))
    assert not failures, failures


def test_two_body_examples_fill_one_form_each(spec):
    """body1 + body2, or dimensionless: never all three (that example answered 422 before)."""
    for path in ("/v1/two-body/equilibria", "/v1/two-body/figure"):
        for example in request_schemas(spec)[path]["examples"]:
            physical = {"body1", "body2"} <= example.keys()
            assert physical != ("dimensionless" in example), example


def test_examples_folder_holds_the_docs_examples(spec):
    """One file per POST endpoint, equal to the first example of /docs: one source of truth (the schemas)."""
    schemas = request_schemas(spec)
    expected = {example_file(path).name: schema["examples"][0] for path, schema in schemas.items()}
    found = {f.name: json.loads(f.read_text()) for f in EXAMPLES_DIR.glob("*.json")}
    assert sorted(found) == sorted(expected)
    for name, body in expected.items():
        assert found[name] == body, f"examples/{name} differs from the /docs example"


def test_every_request_field_is_described(spec):
    """Units and meaning are stated where a client reads them: each property of a request model has a description."""
    undescribed = []
    for path, schema in request_schemas(spec).items():
        for node in referenced(spec, schema):
            for name, prop in node.get("properties", {}).items():
                text = (prop.get("description") or "").strip()
                if not text or text.startswith(
                    GENERIC_EXACT
                ):  # the type's own words say nothing of the field
                    undescribed.append(f"{node.get('title')}.{name} ({path})")
    assert not undescribed, sorted(set(undescribed))


def test_descriptions_state_si_units_and_the_frame(spec):
    """The physical inputs name their SI units; the answers name the orbital frame and the angles in words."""
    components = spec["components"]["schemas"]
    hinged = components["HingedBodyIn"]["properties"]
    assert "kg" in hinged["mass"]["description"] and " m" in hinged["hinge"]["description"]
    assert "kg m^2" in components["InertiaIn"]["properties"]["A"]["description"]
    angles = components["AnglesOut"]["properties"]
    assert "orbit normal" in angles["pitch"]["description"] and "x axis" in angles["roll"]["description"]
    frame = components["TwoBodyEquilibriumOut"]["properties"]["direction_cosines"]["description"]
    assert "r x v" in frame and "radius vector" in frame
    beta = components["StabilityRequest"]["properties"]["beta"]["description"]
    assert "angular velocity" in beta and "mean motion" in beta
    margin = components["Stability"]["properties"]["margin"]["description"]
    assert "per rad^2" in margin and "omega0" in margin


def test_every_answer_field_is_described(spec):
    """Answers too: each property of every model that is not itself a model (those carry their own docstring)."""

    def is_model(prop: dict) -> bool:
        inner = [prop, prop.get("items", {}), *prop.get("anyOf", [])]
        return any("$ref" in p or "$ref" in p.get("items", {}) for p in inner)

    undescribed = []
    for name, schema in spec["components"]["schemas"].items():
        if name in ("HTTPValidationError", "ValidationError"):  # FastAPI's own
            continue
        for field, prop in schema.get("properties", {}).items():
            text = (prop.get("description") or "").strip()
            if not is_model(prop) and (not text or text.startswith(GENERIC_EXACT)):
                undescribed.append(f"{name}.{field}")
    assert not undescribed, sorted(undescribed)

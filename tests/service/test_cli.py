import io
import json

from service.cli import call


def test_call_unknown_path_exits_one(tmp_path):
    f = tmp_path / "body.json"
    f.write_text("{}")
    out = io.StringIO()
    assert call("/v1/no-such-model", str(f), out=out) == 1
    assert "detail" in json.loads(out.getvalue())


def test_call_prints_csv_and_svg_answers_as_they_are(tmp_path):
    f = tmp_path / "atlas.json"
    f.write_text(
        json.dumps(
            {
                "model": "rigid-body",
                "fixed": {"B": "3/2", "C": 2},
                "sweep": [{"name": "A", "from": 1, "to": 2, "steps": 3}],
                "refine": 0,
            }
        )
    )
    out = io.StringIO()
    assert call("/v1/atlas/csv", str(f), out=out) == 0
    rows = out.getvalue().splitlines()
    assert rows[0].startswith("A,A_exact,count") and len(rows) == 4 and rows[1].split(",")[2] == "24"
    out = io.StringIO()
    assert call("/v1/atlas/figure", str(f), out=out) == 0
    assert "<svg" in out.getvalue() and not out.getvalue().lstrip().startswith("{")


def test_call_rejects_unreadable_json(tmp_path):
    f = tmp_path / "body.json"
    f.write_text("{not json")
    out = io.StringIO()
    assert call("/v1/two-body/equilibria", str(f), out=out) == 1


# --- `orbeq call` and `orbeq job` against the same code and a real server ------------------

import pytest  # noqa: E402
from servers import free_port, running_server, server_env  # noqa: E402

from service.cli import main  # noqa: E402


def test_call_answers_jobs_with_the_same_validation(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("ORBEQ_DB", str(tmp_path / "call.sqlite3"))
    f = tmp_path / "job.json"
    f.write_text(json.dumps({"path": "/v1/jobs", "request": {}}))
    assert main(["call", "/v1/jobs", str(f)]) == 1
    assert json.loads(capsys.readouterr().out)["detail"][0]["loc"] == ["body", "path"]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli")
    with running_server(server_env(folder / "jobs.sqlite3"), folder / "server.log") as (_, url):
        yield url


def test_job_submit_wait_and_status(server, tmp_path, capsys):
    f = tmp_path / "nap.json"
    f.write_text(json.dumps({"seconds": 0.6, "steps": 6}))
    assert main(["job", "--url", server, "submit", "/v1/test/nap", str(f)]) == 0
    job = json.loads(capsys.readouterr().out)
    assert job["state"] in ("queued", "running", "done")
    assert main(["job", "--url", server, "wait", job["id"], "--timeout", "30"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out) == {"slept": 0.6, "steps": 6}
    assert "100%" in captured.err  # the tqdm bar
    assert main(["job", "--url", server, "status", job["id"]]) == 0
    assert json.loads(capsys.readouterr().out)["state"] == "done"


def test_job_submit_wait_prints_the_result_and_bad_input_exits_one(server, tmp_path, capsys):
    f = tmp_path / "nap.json"
    f.write_text(json.dumps({"seconds": 0.1, "steps": 1}))
    assert main(["job", "--url", server, "submit", "/v1/test/nap", str(f), "--wait", "--timeout", "30"]) == 0
    assert json.loads(capsys.readouterr().out)["slept"] == 0.1
    f.write_text(json.dumps({"seconds": "soon"}))
    assert main(["job", "--url", server, "submit", "/v1/test/nap", str(f)]) == 1
    assert "seconds" in capsys.readouterr().out
    assert main(["job", "--url", server, "status", "0000"]) == 1
    assert main(["job", "--url", server, "wait", "0000", "--timeout", "5"]) == 1


def test_job_commands_report_an_unreachable_server(tmp_path, capsys):
    url = f"http://127.0.0.1:{free_port()}"
    assert main(["job", "--url", url, "status", "abc"]) == 1
    assert "cannot reach" in capsys.readouterr().out
    assert main(["job", "--url", url, "wait", "abc", "--timeout", "0.5"]) == 1
    assert "not finished" in capsys.readouterr().out


def test_job_cancel_stops_a_job_and_refuses_a_finished_one(server, tmp_path, capsys):
    f = tmp_path / "long.json"
    f.write_text(json.dumps({"seconds": 30, "steps": 300}))
    assert main(["job", "--url", server, "submit", "/v1/test/nap", str(f)]) == 0
    job_id = json.loads(capsys.readouterr().out)["id"]
    assert main(["job", "--url", server, "cancel", job_id]) == 0
    assert json.loads(capsys.readouterr().out)["state"] == "cancelled"
    assert main(["job", "--url", server, "cancel", job_id]) == 1  # 409: already finished
    assert "already finished (cancelled)" in json.loads(capsys.readouterr().out)["detail"]
    assert main(["job", "--url", server, "wait", job_id, "--timeout", "10"]) == 1  # ends at once: not done
    assert json.loads(capsys.readouterr().out)["state"] == "cancelled"
    assert main(["job", "--url", server, "status", job_id]) == 1
    capsys.readouterr()
    assert main(["job", "--url", server, "cancel", "0000"]) == 1  # 404
    assert "no job" in json.loads(capsys.readouterr().out)["detail"]


def _without_seconds(answer: dict) -> dict:
    return {k: v for k, v in answer.items() if k != "seconds"}


@pytest.mark.parametrize(
    "path, body",
    [
        (
            "/v1/two-body/equilibria",
            {
                "body1": {"mass": 117, "inertia": {"A": 31, "B": 43, "C": 52}, "hinge": "7/5"},
                "body2": {"mass": 13, "inertia": {"A": 3, "B": 11, "C": "25/2"}, "hinge": "-9/4"},
                "select": "not-unstable",
            },
        ),
        ("/v1/two-body/equilibria", {"dimensionless": {"m1": "2/3", "m2": -3, "n1": "5/4", "n2": "-7/2"}}),
        ("/v1/rigid-body/equilibria", {"inertia": {"A": 3, "B": "41/10", "C": 5}}),
    ],
)
def test_call_runs_the_pipeline_to_the_same_answer_as_the_service(tmp_path, monkeypatch, path, body):
    """`orbeq call` answers a model's equilibria by its pipeline alone: the same answer as the application's."""
    from fastapi.testclient import TestClient

    from service.app import create_app
    from service.settings import Settings

    monkeypatch.setenv("ORBEQ_DB", str(tmp_path / "cli.db"))
    f = tmp_path / "body.json"
    f.write_text(json.dumps(body))
    out = io.StringIO()
    assert call(path, str(f), out) == 0
    mine = json.loads(out.getvalue())
    app = create_app(Settings.from_env().with_(run_jobs=False, store_results=False))
    with TestClient(app) as client:
        theirs = client.post(path, json=body)
    assert theirs.status_code == 200
    assert _without_seconds(mine) == _without_seconds(theirs.json())


def test_call_refers_a_refused_body_to_the_service(tmp_path, monkeypatch):
    monkeypatch.setenv("ORBEQ_DB", str(tmp_path / "cli.db"))
    f = tmp_path / "body.json"
    f.write_text(json.dumps({"inertia": {"A": 3, "B": 4, "C": 99}}))  # breaks the triangle inequality
    out = io.StringIO()
    assert call("/v1/rigid-body/equilibria", str(f), out) == 1
    assert "detail" in json.loads(out.getvalue())

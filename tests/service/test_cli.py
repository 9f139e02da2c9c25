import io
import json
import sys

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


NO_ENGINE = {
    "bodies": [  # four spatial bodies in general position: no kept start for four (mechanics/chain/starts)
        {"mass": 100, "inertia_tensor": [[30, 1, 0], [1, 40, 2], [0, 2, 50]], "next": [1, "1/2", "-1/3"]},
        {
            "mass": 10,
            "inertia_tensor": [[2, 0, 1], [0, 12, 0], [1, 0, 13]],
            "prev": [-1, 1, 0],
            "next": [1, 0, 1],
        },
        {
            "mass": 5,
            "inertia_tensor": [[3, 1, 0], [1, 4, 0], [0, 0, 6]],
            "prev": [0, -1, 1],
            "next": [1, 1, 0],
        },
        {"mass": 2, "inertia_tensor": [[2, 0, 0], [0, 3, "1/2"], [0, "1/2", 4]], "prev": [-1, 0, 1]},
    ],
    "planar": False,
}
"""A chain no engine reaches (mechanics.chain.engines.engine_for: 'none'): the service answers 413."""


def test_call_words_a_chain_no_engine_reaches_as_the_service_does(tmp_path, capsys):
    """`orbeq call` has no budget, but a chain no engine reaches is refused all the same, with the service's 413
    detail and exit 1: no traceback (it raised ValueError from the solver before)."""
    f = tmp_path / "chain.json"
    f.write_text(json.dumps(NO_ENGINE))
    out = io.StringIO()
    assert call("/v1/chain/equilibria", str(f), out=out) == 1
    assert "out of reach of every engine" in json.loads(out.getvalue())["detail"]
    assert "Traceback" not in capsys.readouterr().err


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
    assert captured.err == ""  # stderr is not a terminal here: no bar (a terminal's: test_job_wait_draws_...)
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


# --- standard error: no warnings, a progress bar on a terminal only, --quiet (issue 30) -----------------------

import os  # noqa: E402
import subprocess  # noqa: E402
from pathlib import Path  # noqa: E402

from processes import run_with_stderr  # noqa: E402
from servers import orbeq_command  # noqa: E402

from service.cli import _parser  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
ATLAS_CSV = {
    "model": "rigid-body",
    "fixed": {"B": "3/2", "C": 2},
    "sweep": [{"name": "A", "from": 1, "to": 2, "steps": 3}],
    "refine": 0,
}
"""A request `orbeq call` sends through the application itself (no pipeline of its own): the path that printed a
StarletteDeprecationWarning on every call."""


def _cli_env(db: Path) -> dict[str, str]:
    """The user's environment with its own database, and DeprecationWarnings shown wherever they are raised
    (Python hides those raised inside libraries by default: here any of them would land on stderr)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("ORBEQ_")}
    env.update(ORBEQ_DB=str(db), PYTHONWARNINGS="default::DeprecationWarning")
    return env


def _run(args: list[str], env: dict[str, str], stderr: str, tmp: Path) -> tuple[int, str, str]:
    """Run `orbeq ARGS`; (exit status, stdout, stderr) with stderr written to a file or to a terminal (a pty)."""
    return run_with_stderr(orbeq_command() + args, env, stderr, cwd=REPO)


def test_call_through_the_application_writes_nothing_on_stderr(tmp_path):
    """The StarletteDeprecationWarning came from running the app under Starlette's TestClient (a test tool that
    deprecates the httpx installed beside it): `orbeq call` now posts through httpx's ASGI transport."""
    env = _cli_env(tmp_path / "call.sqlite3")
    request = tmp_path / "atlas.json"
    request.write_text(json.dumps(ATLAS_CSV))
    rc, out, err = _run(["call", "/v1/atlas/csv", str(request)], env, "file", tmp_path)
    assert rc == 0, err
    assert out.splitlines()[1].split(",")[2] == "24"  # the answer itself
    assert err == ""
    refused = tmp_path / "refused.json"  # a body the pipeline refuses goes through the app too: its 422
    refused.write_text(json.dumps({"inertia": {"A": 3, "B": 4, "C": 99}}))
    rc, out, err = _run(["call", "/v1/rigid-body/equilibria", str(refused)], env, "file", tmp_path)
    assert rc == 1 and "triangle" in json.loads(out)["message"]
    assert err == ""


def test_call_draws_its_progress_bar_on_a_terminal_only(tmp_path):
    env = _cli_env(tmp_path / "call.sqlite3")
    request = tmp_path / "rigid.json"
    request.write_text(json.dumps({"inertia": {"A": 3, "B": "41/10", "C": 5}}))
    args = ["call", "/v1/rigid-body/equilibria", str(request)]
    rc, out, err = _run(args, env, "file", tmp_path)
    assert rc == 0 and json.loads(out)["count"] == 24
    assert err == ""
    rc, out, err = _run(args, env, "terminal", tmp_path)
    assert rc == 0 and json.loads(out)["count"] == 24
    assert "%|" in err, repr(err)  # tqdm's bar, drawn (and cleared: leave=False) on the terminal
    for quiet in (["-q", *args], [args[0], "--quiet", *args[1:]]):
        rc, out, err = _run(quiet, env, "terminal", tmp_path)
        assert rc == 0 and json.loads(out)["count"] == 24
        assert err == "", repr(err)


def test_job_wait_draws_its_bar_on_a_terminal_only_and_not_with_quiet(server, tmp_path):
    env = _cli_env(tmp_path / "unused.sqlite3")
    request = tmp_path / "nap.json"
    request.write_text(json.dumps({"seconds": 0.5, "steps": 5}))
    submit = ["job", "--url", server, "submit", "/v1/test/nap", str(request), "--wait", "--timeout", "60"]
    rc, out, err = _run(submit, env, "file", tmp_path)
    assert rc == 0 and json.loads(out) == {"slept": 0.5, "steps": 5}
    assert err == ""
    request.write_text(json.dumps({"seconds": 0.8, "steps": 4}))  # another job, waited for on a terminal
    submitted = subprocess.check_output(orbeq_command() + submit[:-3], env=env, cwd=REPO)
    job_id = json.loads(submitted)["id"]
    wait = ["job", "--url", server, "wait", job_id, "--timeout", "60"]
    rc, out, err = _run(wait, env, "terminal", tmp_path)
    assert rc == 0 and json.loads(out)["slept"] == 0.8
    assert f"job {job_id[:8]}" in err and "100%" in err and "done" in err, repr(err)
    rc, out, err = _run(wait, env, "file", tmp_path)  # the same job, done: its result, no bar into a file
    assert rc == 0 and json.loads(out)["slept"] == 0.8
    assert err == ""
    for quiet in (["job", "-q", *wait[1:]], [*wait, "--quiet"], ["--quiet", *wait]):
        rc, out, err = _run(quiet, env, "terminal", tmp_path)
        assert rc == 0 and json.loads(out)["slept"] == 0.8
        assert err == "", (quiet, repr(err))


@pytest.mark.parametrize(
    "argv, quiet",
    [
        (["call", "/p", "f"], False),
        (["-q", "call", "/p", "f"], True),
        (["call", "--quiet", "/p", "f"], True),
        (["job", "wait", "ID"], False),
        (["--quiet", "job", "wait", "ID"], True),
        (["job", "-q", "wait", "ID"], True),
        (["job", "wait", "ID", "-q"], True),
        (["job", "status", "ID", "--quiet"], True),
    ],
)
def test_quiet_is_read_before_or_after_the_command(argv, quiet):
    assert _parser().parse_args(argv).quiet is quiet


def test_call_into_a_pipe_closed_early_ends_quietly(tmp_path):
    """`orbeq call ... | head -c 100`: the reader leaves after 100 bytes; exit 141 (SIGPIPE's), no traceback."""
    env = _cli_env(tmp_path / "pipe.sqlite3")
    request = REPO / "examples" / "two-body-equilibria.json"
    child = subprocess.Popen(
        orbeq_command() + ["call", "--quiet", "/v1/two-body/equilibria", str(request)],
        cwd=REPO,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert child.stdout is not None and child.stderr is not None
    head = child.stdout.read(100)
    child.stdout.close()  # the answer (megabytes) is far longer than a pipe's buffer
    err = child.stderr.read().decode()
    assert child.wait(timeout=120) == 141, err
    assert head.startswith(b"{") and "Traceback" not in err and err == ""


def test_a_pipeline_call_loads_neither_the_web_stack_nor_sympy(tmp_path):
    """Issue 27's cold `orbeq call` of an off-axis two-body chain within 2 s: the pipeline's answer needs neither
    FastAPI (0.5 s to import; only a refusal is worded by service.errors) nor sympy (0.2 s; the exact derivations
    import it where they run). Measured here: 2.3-2.7 s before, 1.7-1.95 s after (session 28)."""
    request = tmp_path / "chain.json"
    bus = [[1200, -20, 15], [-20, 1500, 8], [15, 8, 1800]]
    part = [[4, "1/7", 0], ["1/7", 5, "-1/3"], [0, "-1/3", 6]]
    request.write_text(
        json.dumps(
            {
                "bodies": [
                    {"mass": 500, "inertia_tensor": bus, "next": ["1/2", "3/10", "-1/5"]},
                    {"mass": 10, "inertia_tensor": part, "prev": [-1, "1/3", "1/2"]},
                ]
            }
        )
    )
    script = (
        "import sys, io\n"
        "from service.cli import call\n"
        f"assert call('/v1/chain/equilibria', {str(request)!r}, out=io.StringIO(), quiet=True) == 0\n"
        "print(sorted(m for m in ('fastapi', 'starlette', 'sympy') if m in sys.modules))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=REPO, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"

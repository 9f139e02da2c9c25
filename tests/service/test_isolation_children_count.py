"""Children counted against the computations they made (issue 29, item 8 of "What to build").

bench/load.py --mix hostile counted 204 children (201 request + 3 job) against 203 requests computed. The child
it could not place was a synchronous solve (the mirror class m1 m2 = n1 n2 = 1, m1 = -n2) that ran for the
hand-off's ORBEQ_SYNC_SECONDS while the bench's flood kept the job queue full: at the hand-off its job was refused,
the child stopped, and every client sharing it answered 429. The bench took every 429 for "refused, computed
nothing", so that child was counted as started and never as computed. The product did what it documents (the child
had to start: most such solves end within the wait); the count was wrong.

Now every answer of a request that started a child names it (`service.gate.CHILD_HEADER`, one token for identical
requests sharing it, " job" when it goes on as its job's run), and the bench counts the children the answers name.
Before: no answer named its child, and the bench had no count but "distinct 200 answers computed now + job runs".
"""

from __future__ import annotations

import importlib.util
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nap_app
from fastapi.testclient import TestClient

from service.isolation import STARTED
from service.settings import Settings

NAP = "/v1/test/nap"
CHILD_HEADER = "x-orbeq-child"
"""The header naming an answer's child, as clients read it (`service.gate.CHILD_HEADER`)."""
LOAD = Path(__file__).resolve().parents[2] / "bench" / "load.py"


def load_bench():
    """bench/load.py as a module (bench/ is scripts, not a package)."""
    if "orbeq_bench_load" not in sys.modules:
        spec = importlib.util.spec_from_file_location("orbeq_bench_load", LOAD)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        sys.modules["orbeq_bench_load"] = module
        spec.loader.exec_module(module)
    return sys.modules["orbeq_bench_load"]


def settings_for(db, **changes) -> Settings:
    """A server that hands a solve off after `sync_seconds` and dispatches nothing by itself: no poll during the
    test, and a scheduler that is not there (jobs put in the store stay queued)."""
    return Settings(
        db_path=db,
        app_ref=nap_app.APP_REF,
        sync_budget_seconds=60.0,
        calibrate=False,
        store_results=False,
        run_jobs=True,
        poll_seconds=3600.0,
        dask_scheduler="tcp://127.0.0.1:9",
        sync_workers=2,
    ).with_(**changes)


def child_of(response) -> str | None:
    return response.headers.get(CHILD_HEADER)


def started() -> dict[str, int]:
    return {"request": STARTED["request"], "job": STARTED["job"]}


def test_identical_requests_refused_at_the_hand_off_name_the_one_child_that_ran(tmp_path):
    """The bench's case: the queue full at the hand-off, three identical requests sharing one child, all 429."""
    bench = load_bench()
    app = nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3", max_queued=1, sync_seconds=1.0))
    with TestClient(app) as c:
        app.state.store.submit("filler", NAP, {"seconds": 1}, max_queued=1)  # the queue is full, and stays so
        before = started()
        body = {"seconds": 8, "steps": 80}
        together = threading.Barrier(3)

        def post(_: int):
            together.wait()
            return c.post(NAP, json=body)

        with ThreadPoolExecutor(3) as pool:
            answers = list(pool.map(post, range(3)))
        refused_at_once = c.post(NAP, json={"seconds": "x"})  # the route's model refuses it: no child
        children = {k: STARTED[k] - v for k, v in before.items()}
    assert [a.status_code for a in answers] == [429] * 3, [a.text for a in answers]
    assert all("ORBEQ_MAX_QUEUED" in a.json()["detail"] for a in answers)
    assert children == {"request": 1, "job": 0}, children
    tokens = {child_of(a) for a in answers}
    assert len(tokens) == 1 and None not in tokens, tokens  # before: no answer named a child
    assert refused_at_once.status_code == 422 and child_of(refused_at_once) is None

    seen = bench.Seen()
    for answer in [*answers, refused_at_once]:
        seen.record(bench.Sent("nap", NAP, body, (200, 202, 422, 429)), 0.0, answer, None)
    done = bench.computations(seen, job_runs=0)
    assert done["total"] == children["request"] + children["job"], done  # before: 0 computed against 1 child
    assert done["by answer"] == {"429": 1}
    assert len(seen.computed_sync) == 0  # the old count: no 200 computed now, no job run


def test_a_handed_off_child_is_counted_once_and_a_stopped_one_too(tmp_path):
    """Adopted: the 202 names the child as its job's run (the job's attempt is that child, not another). Pointed to
    that job: the second identical request's child ran until its hand-off and was stopped, and is counted."""
    bench = load_bench()
    app = nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3", sync_seconds=0.3))
    with TestClient(app) as c:
        before = started()
        body = {"seconds": 3, "steps": 30}
        adopted = c.post(NAP, json=body)
        # the job of this request runs (the first child): this one's child is stopped at its hand-off
        pointed = c.post(NAP, json=body)
        assert adopted.status_code == 202 and adopted.json()["state"] == "running", adopted.text
        assert pointed.status_code == 202 and pointed.json()["id"] == adopted.json()["id"], pointed.text
        final, _ = nap_app.wait_for(c, adopted.json()["id"], timeout=60)
        children = {k: STARTED[k] - v for k, v in before.items()}
    assert final["state"] == "done" and final["attempts"] == 1, final
    assert children == {"request": 2, "job": 0}, children
    token, _, became = (child_of(adopted) or "").partition(" ")
    assert token and became == "job", child_of(adopted)
    other = child_of(pointed)
    assert other is not None and " " not in other and other != token, other

    seen = bench.Seen()
    for answer in (adopted, pointed):
        seen.record(bench.Sent("nap", NAP, body, (202,)), 0.0, answer, None)
    done = bench.computations(seen, job_runs=final["attempts"])
    assert done["total"] == children["request"] + children["job"] == 2, done
    assert done["handed-off runs"] == 1


def test_an_answer_computed_now_names_its_child_and_a_stored_one_none(tmp_path):
    app = nap_app.build_app(settings_for(tmp_path / "orbeq.sqlite3", store_results=True, run_jobs=False))
    with TestClient(app) as c:
        before = started()
        first = c.post(NAP, json={"seconds": 0.01, "steps": 1})
        again = c.post(NAP, json={"seconds": 0.01, "steps": 1})
        children = {k: STARTED[k] - v for k, v in before.items()}
    assert first.status_code == 200 and first.headers["x-orbeq-stored"] == "false"
    assert again.status_code == 200 and again.headers["x-orbeq-stored"] == "true"
    assert child_of(first) and child_of(again) is None
    assert children == {"request": 1, "job": 0}, children


def test_the_header_is_the_gates_and_the_benchs():
    import service.gate as gate

    assert gate.CHILD_HEADER == load_bench().CHILD == CHILD_HEADER


def test_the_bench_counts_each_named_child_once():
    """Without a server: the statuses alone would count one computation here (the one 200), the children say three."""
    bench = load_bench()
    import httpx

    def answer(status: int, **headers: str) -> httpx.Response:
        return httpx.Response(
            status, headers=headers, json={"id": "j1"} if status == 202 else {"detail": "-"}
        )

    seen = bench.Seen()
    cases = [
        ({"m": 1}, answer(429, **{CHILD_HEADER: "a"})),  # refused at the hand-off, after running
        ({"m": 1}, answer(429, **{CHILD_HEADER: "a"})),  # the same child, shared
        ({"m": 2}, answer(200, **{CHILD_HEADER: "b", "x-orbeq-stored": "false"})),
        ({"m": 2}, answer(200, **{"x-orbeq-stored": "true"})),  # from the store: no child
        ({"m": 3}, answer(202, **{CHILD_HEADER: "c job", "location": "/v1/jobs/j1"})),  # its job's run
        ({"m": 4}, answer(429)),  # slots busy: no child
        ({"m": 5}, answer(413)),  # over the budget at the gate: no child
    ]
    for body, response in cases:
        seen.record(
            bench.Sent("x", "/v1/two-body/equilibria", body, (200, 202, 413, 429)), 0.0, response, None
        )
    done = bench.computations(seen, job_runs=1)  # job j1's one attempt is child c
    assert done["named children"] == 3 and done["handed-off runs"] == 1 and done["total"] == 3, done
    assert done["computed twice"] == []

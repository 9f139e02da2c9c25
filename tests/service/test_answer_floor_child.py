"""The floor of an answer (issue 29, item 7), in the child and after it: a child's teardown, its collector and the
store's write are off the request's path.

- The child closes its end of the pipe once its answer is written, and is reaped in a thread of its own: the
  request does not wait for the teardown of a copy of the server (about 10 ms), and no child stays a zombie.
- The child freezes the objects it inherited (`gc.freeze`): its collector does not scan, and so copy, the server's
  pages; the server's own collector is untouched.
- A large answer crosses a widened pipe whole.
- The stored-answer middleware sends an answer, then writes it to the store.
"""

from __future__ import annotations

import gc
import os
import threading
import time

import httpx
import nap_app
import psutil
import pytest
from servers import in_thread

from service.isolation import OverTime, StoppedOnRequest, run_isolated
from service.settings import Settings
from service.store import Store


def _pid() -> int:
    return os.getpid()


def _frozen() -> int:
    return gc.get_freeze_count()


def _bulk(n: int) -> bytes:
    return bytes(range(256)) * (n // 256)


def gone(pid: int, timeout: float) -> bool:
    """True once `pid` no longer exists, not even as a zombie, within `timeout` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if psutil.Process(pid).status() != psutil.STATUS_ZOMBIE:
                time.sleep(0.02)
                continue
        except psutil.NoSuchProcess:
            return True
        time.sleep(0.02)
    return False


def test_a_child_that_answered_is_reaped_aside_and_leaves_no_zombie():
    pids = [run_isolated(_pid, seconds=30) for _ in range(5)]
    assert len(set(pids)) == 5 and os.getpid() not in pids
    assert all(gone(pid, timeout=10) for pid in pids)


def _nap() -> None:
    time.sleep(30)


def test_a_child_stopped_at_its_limit_or_on_request_leaves_no_zombie():
    """The reaping aside is for children that answered: one killed (past its time, or stopped) is waited for before
    the call returns, whatever became of the answer."""
    before = {c.pid for c in psutil.Process().children()}
    with pytest.raises(OverTime):
        run_isolated(_nap, seconds=0.3)
    with pytest.raises(StoppedOnRequest):
        run_isolated(_nap, seconds=30, stop=lambda: "enough", check_every=0.05)
    left = [c for c in psutil.Process().children() if c.pid not in before]
    assert not [c for c in left if c.status() == psutil.STATUS_ZOMBIE]


def test_the_child_freezes_what_it_inherited_and_the_server_does_not():
    before = gc.get_freeze_count()
    assert (
        run_isolated(_frozen, seconds=30) > len(gc.get_objects()) // 2
    )  # the server's objects, frozen there
    assert gc.get_freeze_count() == before  # here the collector still sees them: nothing leaks


def test_an_answer_larger_than_the_pipe_crosses_whole():
    for n in (0, 1 << 16, 3 << 20):
        assert run_isolated(_bulk, (n,), seconds=60) == _bulk(n)


def test_an_answer_is_sent_before_the_store_writes_it(tmp_path, monkeypatch):
    write = Store.save_answer
    writing = threading.Event()

    def slow_write(self, *args, **kwargs):
        writing.set()
        time.sleep(2.0)
        return write(self, *args, **kwargs)

    monkeypatch.setattr(Store, "save_answer", slow_write)
    settings = Settings(
        db_path=tmp_path / "orbeq.sqlite3", app_ref=nap_app.APP_REF, run_jobs=False, calibrate=False
    )
    with (
        in_thread(nap_app.build_app(settings)) as port,
        httpx.Client(base_url=f"http://127.0.0.1:{port}") as client,
    ):
        start = time.monotonic()
        first = client.post("/v1/test/nap", json={"seconds": 0, "steps": 1})
        took = time.monotonic() - start
        assert first.status_code == 200 and first.headers["x-orbeq-stored"] == "false"
        assert took < 1.5  # the two seconds of the write come after the answer
        assert writing.wait(10)
        deadline = time.monotonic() + 20
        while (again := client.post("/v1/test/nap", json={"seconds": 0, "steps": 1})).headers[
            "x-orbeq-stored"
        ] != "true":
            assert time.monotonic() < deadline, "the answer was never kept"
            time.sleep(0.2)
        assert again.json() == first.json()

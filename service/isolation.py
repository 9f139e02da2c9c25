"""Work in a child process that can be killed: a wall-clock limit, a memory limit, a stop on request.

FLINT holds the GIL through a whole Groebner basis, so a solve in a thread of the server freezes
every other request, and nothing cooperative (a progress callback) can stop it. `run_isolated`
forks the calling process (a copy of the application as it is, in a few milliseconds), runs the
function in the child and waits for its pickled answer without holding the GIL. The child is
killed (SIGKILL) when it outruns `seconds` or when `stop()` names a reason (a cancelled job, a
client gone), and dies with the thread that forked it (PR_SET_PDEATHSIG), so a server killed with
`kill -9` leaves no solve running. Its address space is limited to what the server already maps
plus `memory_bytes` (RLIMIT_AS): past that, allocations fail and the child ends.
"""

from __future__ import annotations

import ctypes
import fcntl
import gc
import os
import pickle
import resource
import select
import signal
import threading
import time
from collections import Counter
from collections.abc import Callable
from typing import Any

from service.sqlite_file import no_open_connections

_IN_CHILD = False

STARTED: Counter[str] = Counter()
"""Children started by this process, by purpose ("request", "job", "read", ...): the metrics count solves with it."""

CHILD_NICENESS = 5


def in_child() -> bool:
    """True inside a child of `run_isolated` (whose requests must not fork again)."""
    return _IN_CHILD


class Stopped(Exception):
    """The child was stopped, or ended, without an answer."""


class OverTime(Stopped):
    """The child ran longer than its wall-clock limit and was killed."""

    def __init__(self, seconds: float):
        super().__init__(f"ran longer than its limit of {seconds:g} s and was stopped")
        self.seconds = seconds


class OverMemory(Stopped):
    """The child ran out of its memory limit."""

    def __init__(self, memory_bytes: int | None, detail: str = ""):
        limit = f"{memory_bytes / 2**20:.0f} MiB" if memory_bytes else "the machine's memory"
        super().__init__(f"needed more memory than its limit of {limit} and was stopped{detail}")
        self.memory_bytes = memory_bytes


class StoppedOnRequest(Stopped):
    """`stop()` named a reason: the child was killed."""


class ChildFailed(Stopped):
    """The function raised in the child (the message is its type and text, shortened)."""


def _die_with_parent() -> None:
    """Ask the kernel to SIGKILL this process when the thread that forked it ends (Linux; elsewhere a no-op)."""
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def child_name(purpose: str) -> str:
    """The name a child of `purpose` shows in `ps`, `top` and /proc/PID/comm (at most 15 bytes): "orbeq-job"."""
    return f"orbeq-{purpose}"[:15]


def _name_this_process(name: str) -> None:
    """Set this process's name (PR_SET_NAME, Linux; elsewhere a no-op): an operator, or a test, tells children apart."""
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(15, name.encode("ascii"), 0, 0, 0)  # PR_SET_NAME
    except (OSError, AttributeError):
        pass


def _mapped_bytes() -> int:
    """This process's virtual size now (VmSize), 0 when unknown."""
    try:
        with open("/proc/self/statm", encoding="ascii") as f:
            return int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


def _child(
    write_fd: int, parent: int, fn: Callable[..., Any], args: tuple, memory_bytes: int | None, purpose: str
) -> None:
    global _IN_CHILD
    gc.freeze()  # the collector leaves the server's objects alone: scanning them would copy their pages
    _IN_CHILD = True
    status = 0
    try:
        _die_with_parent()
        _name_this_process(child_name(purpose))
        if os.getppid() != parent:  # the parent ended before the request above took effect
            os._exit(1)
        try:
            os.nice(CHILD_NICENESS)  # the server's event loop goes first when the cores are busy
        except OSError:
            pass
        if memory_bytes:
            limit = _mapped_bytes() + memory_bytes
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        try:
            outcome = ("ok", fn(*args))
        except MemoryError:
            outcome = ("memory", "")
        except BaseException as exc:  # noqa: BLE001 - everything goes back to the parent
            outcome = ("error", f"{type(exc).__name__}: {str(exc)[:500]}")
        try:
            data = pickle.dumps(outcome, protocol=pickle.HIGHEST_PROTOCOL)
        except MemoryError:
            data = pickle.dumps(("memory", ""))
        except Exception as exc:  # noqa: BLE001
            data = pickle.dumps(("error", f"the answer could not be sent back: {type(exc).__name__}"))
        view = memoryview(data)
        while view:
            view = view[os.write(write_fd, view) :]
        os.close(write_fd)  # the parent reads its end to the end now, not after this process's teardown
    except BaseException:  # noqa: BLE001
        status = 1
    finally:
        os._exit(status)


def _kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def run_isolated(
    fn: Callable[..., Any],
    args: tuple = (),
    *,
    seconds: float,
    memory_bytes: int | None = None,
    stop: Callable[[], str | None] | None = None,
    check_every: float = 0.25,
    purpose: str = "other",
) -> Any:
    """`fn(*args)` in a forked child; its return value (picklable), or `Stopped` saying why not.

    `stop` is called about every `check_every` seconds while the child runs; a reason it returns
    kills the child (`StoppedOnRequest`). Past `seconds` the child is killed (`OverTime`). `purpose` names the
    child in `STARTED` and in the process table (`child_name`).
    """
    read_fd, write_fd = os.pipe()
    _widen(write_fd)
    parent = os.getpid()
    with no_open_connections():
        pid = os.fork()
    if pid == 0:  # pragma: no cover - the child (coverage does not follow forks)
        os.close(read_fd)
        _child(write_fd, parent, fn, args, memory_bytes, purpose)
    STARTED[purpose] += 1
    os.close(write_fd)
    chunks: list[bytes] = []
    deadline = time.monotonic() + seconds
    try:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                _kill(pid)
                raise OverTime(seconds)
            ready, _, _ = select.select([read_fd], [], [], min(check_every, left))
            if ready:
                chunk = os.read(read_fd, 1 << 20)
                if not chunk:
                    break
                chunks.append(chunk)
                continue
            reason = stop() if stop is not None else None
            if reason:
                _kill(pid)
                raise StoppedOnRequest(reason)
    except BaseException:
        _kill(pid)
        _reap(pid)  # stopped (its limit, a request, an error here): waited for at once, never left a zombie
        raise
    finally:
        os.close(read_fd)
    data = b"".join(chunks)
    if not data:  # killed, or ended without an answer: its wait status says how
        return _outcome(data, memory_bytes, _reap(pid))
    _reap_aside(pid)
    return _outcome(data, memory_bytes)


PIPE_BYTES = 1 << 20
"""The pipe's capacity asked for (F_SETPIPE_SZ, at most /proc/sys/fs/pipe-max-size, 1 MiB by default): a 2.7 MB
answer crosses in three writes instead of forty-odd 64 KiB ones, each waiting for the parent to read."""


def _widen(fd: int) -> None:
    """Ask for a pipe of PIPE_BYTES (Linux); the default capacity stays where that is refused."""
    try:
        fcntl.fcntl(fd, getattr(fcntl, "F_SETPIPE_SZ", 1031), PIPE_BYTES)
    except OSError:
        pass


def _reap_aside(pid: int) -> None:
    """Wait for a child that has sent its whole answer in a thread of its own: its teardown (about 10 ms for a copy
    of the server) is off the request's path, and it is never left a zombie."""
    threading.Thread(target=_reap, args=(pid,), name=f"reap-{pid}", daemon=True).start()


def _reap(pid: int) -> int | None:
    """Wait for the child (killed or ending); its wait status."""
    try:
        return os.waitpid(pid, 0)[1]
    except ChildProcessError:
        return None


def _outcome(data: bytes, memory_bytes: int | None, status: int | None = None) -> Any:
    if not data:
        # No answer: killed from outside, or a C allocation under RLIMIT_AS aborted the process.
        how = (
            f"signal {os.WTERMSIG(status)}" if status is not None and os.WIFSIGNALED(status) else "no answer"
        )
        raise OverMemory(memory_bytes, f" (the process ended: {how})")
    kind, value = pickle.loads(data)
    if kind == "ok":
        return value
    if kind == "memory":
        raise OverMemory(memory_bytes)
    raise ChildFailed(value)

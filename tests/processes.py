"""Child processes of the tests and benchmarks: stopped politely, then for sure."""

from __future__ import annotations

import subprocess


def stop(proc: subprocess.Popen, grace: float = 15.0) -> None:
    """SIGTERM, wait `grace` seconds, then SIGKILL; never leaves the process running."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(grace)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(10)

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


def run_with_stderr(
    command: list[str], env: dict[str, str], stderr: str, cwd=None, timeout: float = 300
) -> tuple[int, str, str]:
    """Run `command`; (exit status, stdout, stderr) with stderr written to a file ("file") or to a terminal of
    24 x 120 (a pty: a real one has a size, and tqdm draws nothing on a 0-row one)."""
    if stderr == "file":
        done = subprocess.run(command, env=env, cwd=cwd, capture_output=True, timeout=timeout)
        return done.returncode, done.stdout.decode(), done.stderr.decode()
    import fcntl
    import os
    import pty
    import struct
    import termios
    import threading

    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 120, 0, 0))
    chunks: list[bytes] = []

    def drain() -> None:
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:  # EIO: the terminal's last writer is gone
                return
            if not data:
                return
            chunks.append(data)

    reader = threading.Thread(target=drain, daemon=True)
    reader.start()
    try:
        proc = subprocess.Popen(command, env=env, cwd=cwd, stdout=subprocess.PIPE, stderr=slave)
        os.close(slave)
        out, _ = proc.communicate(timeout=timeout)
        reader.join(10)
    finally:
        os.close(master)
    return proc.returncode, out.decode(), b"".join(chunks).decode("utf-8", "replace")

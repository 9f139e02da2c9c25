"""Code derived once with sympy and kept on disk, so that a restart (or a request) derives nothing.

The derived modules are plain Python over +, -, * (exact for Fractions, certified for arb balls), keyed by the
text of the deriving files and sympy's version.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

SYMBOLIC = Path(__file__).with_name("symbolic.py")


def _sympy_version() -> str:
    try:
        return version("sympy")
    except PackageNotFoundError:
        return "unknown"


def _cache_dir() -> Path:
    """Where derived code is kept across restarts: ORBEQ_CACHE, else $XDG_CACHE_HOME/orbeq, else ~/.cache/orbeq."""
    root = os.environ.get("ORBEQ_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "orbeq"
    )
    return Path(root)


def cached_code(tag: str, source: str, derive: Callable[[], str]) -> dict:
    """Exec the generated module `tag`: from the disk cache (keyed by the text of the deriving file `source`, of
    this file and mechanics.core.symbolic, and by sympy's version) or derived anew by `derive()` and written there
    atomically. A restart derives nothing, and nothing imports sympy unless `derive` runs."""
    stamp = b"".join(Path(f).read_bytes() for f in (source, __file__, SYMBOLIC)) + _sympy_version().encode()
    path = _cache_dir() / f"{tag}_{hashlib.sha256(stamp).hexdigest()[:16]}.py"
    try:
        text = path.read_text()
    except OSError:
        text = derive()
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(text)
            os.replace(tmp, path)  # atomic: a concurrent reader sees the whole file or none
        except OSError:
            pass  # a read-only home: derive again next time, never fail the answer
    namespace: dict = {}
    exec(compile(text, f"<orbeq {tag}>", "exec"), namespace)
    return namespace

"""Code derived once with sympy and kept on disk, so that a restart (or a request) derives nothing.

The derived modules are plain Python over +, -, * (exact for Fractions, certified for arb balls), keyed by the
text of the deriving files and sympy's version.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

SYMBOLIC = Path(__file__).with_name("symbolic.py")


def _sympy_version() -> str:
    """sympy's version, from its release.py: neither sympy nor importlib.metadata imported (40 ms at every start)."""
    spec = importlib.util.find_spec("sympy")
    try:
        text = Path(spec.origin).with_name("release.py").read_text() if spec and spec.origin else ""
    except OSError:
        text = ""
    found = re.search(r"""__version__\s*=\s*["']([^"']+)["']""", text)
    return found.group(1) if found else "unknown"


def _cache_dir() -> Path:
    """Where derived code is kept across restarts: ORBEQ_CACHE, else $XDG_CACHE_HOME/orbeq, else ~/.cache/orbeq."""
    root = os.environ.get("ORBEQ_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"), "orbeq"
    )
    return Path(root)


def _cached_text(name: str, sources: tuple[str, ...], derive: Callable[[], str]) -> str:
    """The text kept on disk as `name` with a key of the sources' text and sympy's version, else derived and kept
    (written atomically: a concurrent reader sees the whole file or none; a read-only home derives again)."""
    stamp = b"".join(Path(f).read_bytes() for f in sources) + _sympy_version().encode()
    stem, suffix = name.rsplit(".", 1)
    path = _cache_dir() / f"{stem}_{hashlib.sha256(stamp).hexdigest()[:16]}.{suffix}"
    try:
        return path.read_text()
    except OSError:
        text = derive()
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(text)
            os.replace(tmp, path)
        except OSError:
            pass  # a read-only home: derive again next time, never fail the answer
        return text


def cached_code(tag: str, source: str, derive: Callable[[], str]) -> dict:
    """Exec the generated module `tag`: from the disk cache (keyed by the text of the deriving file `source`, of
    this file and mechanics.core.derivation.symbolic, and by sympy's version) or derived anew by `derive()` and kept. A
    restart derives nothing, and nothing imports sympy unless `derive` runs."""
    text = _cached_text(f"{tag}.py", (source, __file__, str(SYMBOLIC)), derive)
    namespace: dict = {}
    exec(compile(text, f"<orbeq {tag}>", "exec"), namespace)
    return namespace


def cached_data(tag: str, sources: tuple[str, ...], derive: Callable[[], object]) -> Any:
    """JSON data derived once (e.g. a model's eliminants) and kept like `cached_code`, keyed by `sources`."""
    text = _cached_text(f"{tag}.json", (*sources, __file__), lambda: json.dumps(derive()))
    return json.loads(text)

"""The version that keys stored answers and counted atlas points: one hash of the source, and the engine libraries."""

from __future__ import annotations

import hashlib
from functools import lru_cache
from pathlib import Path

CODE_PACKAGES = ("groebner", "mechanics", "schemas", "service")
"""The packages whose source decides an answer: a stored answer is served only to the same code."""

ENGINE_PACKAGES = ("groebner", "mechanics")
"""The packages whose source decides a counted atlas point (the service only stores it)."""


@lru_cache(maxsize=4)
def code_fingerprint(root: Path | None = None, packages: tuple[str, ...] = CODE_PACKAGES) -> str:
    """A short hash of every .py file of `packages` under `root` (default: this checkout), names and contents."""
    root = root or Path(__file__).resolve().parent.parent
    digest = hashlib.sha256()
    for package in packages:
        for file in sorted((root / package).rglob("*.py")):
            digest.update(file.relative_to(root).as_posix().encode("utf-8") + b"\0")
            digest.update(file.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def engine_versions(distributions: tuple[str, ...] = ("python-flint", "numpy")) -> str:
    """The installed versions of the libraries the answers are computed with ("python-flint=0.6.0,numpy=...")."""
    from importlib.metadata import PackageNotFoundError, version

    found = []
    for name in distributions:
        try:
            found.append(f"{name}={version(name)}")
        except PackageNotFoundError:
            found.append(f"{name}=none")
    return ",".join(found)

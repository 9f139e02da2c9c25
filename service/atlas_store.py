"""Counted atlas points kept in the service's SQLite file, so no point is counted twice.

A point is identified by its model, its exact parameters, the application version and a fingerprint of the
engine's source (`service.fingerprint.code_fingerprint` of `groebner/` and `mechanics/`, every subpackage: a changed
solver never serves counts of the old one): whatever atlas
(or refinement) asks for it again, and after any restart, reads it from here. Each point is written as soon as it is
counted, so an atlas job cut short (cancel, `kill -9`) keeps every finished point.
"""

from __future__ import annotations

import hashlib
import json
import sqlite3
import time
from collections.abc import Iterable, Mapping
from contextlib import AbstractContextManager
from fractions import Fraction
from pathlib import Path

from mechanics.atlas.spec import PointCount
from service.fingerprint import ENGINE_PACKAGES, code_fingerprint
from service.sqlite_file import SqliteFile

_SCHEMA = """
CREATE TABLE IF NOT EXISTS atlas_points (
    key     TEXT PRIMARY KEY,
    model   TEXT NOT NULL,
    params  TEXT NOT NULL,
    result  TEXT NOT NULL,
    created REAL NOT NULL
);
"""


def point_key(model: str, params: Mapping[str, Fraction], version: str) -> str:
    """Model, exact parameters (as reduced fractions, any order), version and engine, hashed."""
    text = json.dumps(
        {
            "v": version,
            "engine": code_fingerprint(packages=ENGINE_PACKAGES),
            "model": model,
            "params": {k: str(Fraction(v)) for k, v in sorted(params.items())},
        },
        separators=(",", ":"),
    )
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


class PointStore:
    """The `atlas_points` table of one SQLite file."""

    def __init__(self, path: Path | str, version: str):
        self.path, self.version = Path(path), version
        self._file = SqliteFile(self.path, _SCHEMA)

    def _db(self) -> AbstractContextManager[sqlite3.Connection]:
        return self._file.connect()

    def get_many(
        self, model: str, points: Iterable[Mapping[str, Fraction]], margins: bool = False
    ) -> list[PointCount | None]:
        """The stored counts of these points (None where absent; with `margins`, also where a point was stored
        without its margins, so that a margin atlas never reads a count-only point)."""
        keys = [point_key(model, p, self.version) for p in points]
        if not keys:
            return []
        found: dict[str, PointCount] = {}
        with self._db() as db:
            for i in range(0, len(keys), 500):
                chunk = keys[i : i + 500]
                rows = db.execute(
                    f"SELECT key, result FROM atlas_points WHERE key IN ({','.join('?' * len(chunk))})", chunk
                ).fetchall()
                found.update({k: PointCount.from_dict(json.loads(r)) for k, r in rows})
        out = [found.get(k) for k in keys]
        return [None if r is None or (margins and r.margins is None) else r for r in out]

    def put(self, model: str, params: Mapping[str, Fraction], result: PointCount) -> None:
        with self._db() as db:
            db.execute(
                "INSERT OR REPLACE INTO atlas_points (key, model, params, result, created) VALUES (?, ?, ?, ?, ?)",
                (
                    point_key(model, params, self.version),
                    model,
                    json.dumps({k: str(v) for k, v in params.items()}),
                    json.dumps(result.to_dict()),
                    time.time(),
                ),
            )

    def count(self) -> int:
        with self._db() as db:
            return int(db.execute("SELECT COUNT(*) FROM atlas_points").fetchone()[0])

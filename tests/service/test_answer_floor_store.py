"""The floor of an answer (issue 29, item 7): a new store file gets pages as large as its cap allows, so that writing
a large answer costs a sixteenth of the system calls; an existing file keeps its pages; the cap still holds."""

from __future__ import annotations

import os
import sqlite3
from pathlib import Path

import pytest

from service.settings import Settings
from service.sqlite_file import (
    CHECKPOINT_BYTES,
    DEFAULT_PAGE_SIZE,
    LARGE_PAGE_SIZE,
    PAGES_IN_CAP,
    page_size_for,
)
from service.store import Store

MiB = 2**20


def page_size(db: Path) -> int:
    with sqlite3.connect(db) as conn:
        return conn.execute("PRAGMA page_size").fetchone()[0]


def file_bytes(db: Path) -> int:
    """The SQLite file and its journal, as they are on disk."""
    return sum(os.path.getsize(f"{db}{suffix}") for suffix in ("", "-wal") if os.path.exists(f"{db}{suffix}"))


def test_the_page_size_follows_the_cap():
    assert page_size_for(None) == page_size_for(Settings(db_path=Path("x")).store_bytes) == LARGE_PAGE_SIZE
    assert page_size_for(PAGES_IN_CAP * LARGE_PAGE_SIZE) == LARGE_PAGE_SIZE
    assert page_size_for(PAGES_IN_CAP * LARGE_PAGE_SIZE - 1) == LARGE_PAGE_SIZE // 2
    assert page_size_for(16 * MiB) == 16384
    assert page_size_for(5 * MiB) == page_size_for(96 * 1024) == page_size_for(0) == DEFAULT_PAGE_SIZE


@pytest.mark.parametrize(
    ("cap", "pages"), [(None, LARGE_PAGE_SIZE), (512 * MiB, LARGE_PAGE_SIZE), (MiB, 4096)]
)
def test_a_new_file_gets_the_pages_of_its_cap(tmp_path, cap, pages):
    db = tmp_path / "orbeq.sqlite3"
    store = Store(db, cap_bytes=cap)
    store.save_answer("k", "/v1/x", "application/json", b"x" * 100_000)
    assert page_size(db) == pages and store.answer("k") is not None
    # the journal is copied into the file at the same size whatever the pages
    with store._file.connect() as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        assert conn.execute("PRAGMA wal_autocheckpoint").fetchone()[0] == CHECKPOINT_BYTES // pages


def test_an_existing_file_keeps_its_pages(tmp_path):
    """A file made with small pages (by an older version, or under a small cap) is used as it is: never VACUUMed."""
    db = tmp_path / "orbeq.sqlite3"
    old = Store(db, cap_bytes=MiB)
    old.save_answer("old", "/v1/x", "application/json", b"o" * 50_000)
    job, _ = old.submit("key", "/v1/x", {"a": 1})
    assert page_size(db) == DEFAULT_PAGE_SIZE
    store = Store(db)  # the default cap: 64 KiB pages for a new file
    assert store.save_answer("new", "/v1/x", "application/json", b"n" * 50_000)
    assert page_size(db) == DEFAULT_PAGE_SIZE
    kept = store.answer("old")
    assert kept is not None and kept.body == b"o" * 50_000 and store.get(job.id) is not None
    with store._file.connect() as conn:
        checkpoint = conn.execute("PRAGMA wal_autocheckpoint").fetchone()[0]
    assert checkpoint == CHECKPOINT_BYTES // DEFAULT_PAGE_SIZE


def test_a_file_made_again_gets_large_pages(tmp_path):
    """A file that vanished under a running server is made again, as a new one."""
    db = tmp_path / "orbeq.sqlite3"
    store = Store(db)
    store.save_answer("a", "/v1/x", "application/json", b"a" * 1000)
    db.unlink()
    store.save_answer("b", "/v1/x", "application/json", b"b" * 1000)
    assert page_size(db) == LARGE_PAGE_SIZE and store.answer("b") is not None


def test_the_cap_holds_with_large_pages(tmp_path):
    """Answers of about 2.7 MB (the physical two-body example's size) into a store of the smallest cap with 64 KiB
    pages: what the cap counts stays under it, and the file beyond it by at most one answer (written before the
    oldest are deleted, in one transaction) and what SQLite adds, about 1 % of the cap."""
    db = tmp_path / "orbeq.sqlite3"
    cap = PAGES_IN_CAP * LARGE_PAGE_SIZE
    store = Store(db, cap_bytes=cap)
    body = os.urandom(1_350_000).hex().encode()
    for i in range(40):  # 108 MB: the cap is passed about twenty times over
        assert store.save_answer(f"k{i}", "/v1/two-body/equilibria", "application/json", body)
        assert store.stored_bytes() <= cap
    assert page_size(db) == LARGE_PAGE_SIZE
    assert file_bytes(db) <= cap + len(body) + cap // 100
    assert store.answer("k39") is not None and store.answer("k0") is None  # the oldest went first
    jobs = [store.submit(f"j{i}", "/v1/x", {"i": i})[0] for i in range(3)]
    for job in jobs:
        begun = store.begin(job.id, max_attempts=3)
        assert begun is not None
        store.finish(job.id, 200, {"data": "x" * 2_000_000}, run=begun.run)
    assert store.stored_bytes() <= cap and file_bytes(db) <= cap + len(body) + cap // 100

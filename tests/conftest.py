"""The tests' applications store jobs and answers in a session-temporary SQLite file, never in the user's own
state (`~/.local/state/orbeq`): answers stored by an earlier run must not answer this run's requests."""

from __future__ import annotations

import os
import sys
import tempfile

# support modules (chromium, processes, interval_check, msolve_oracle) import by bare name from any subfolder
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

os.environ["ORBEQ_DB"] = os.path.join(tempfile.mkdtemp(prefix="orbeq-tests-"), "orbeq.sqlite3")

"""Distinct equilibria closer than doubles tell apart are refused with the reason, never listed twice (TooClose).

Within e of the bifurcation m1 m2 = 4 two equilibria are about sqrt(e) apart: beyond e ~ 1e-32 their boxes in doubles
meet although the exact balls are disjoint. Closer to it than that the answer is a clear refusal (422 through the
service), farther from it every equilibrium is listed once and the answer passes its checks.
"""

from __future__ import annotations

from fractions import Fraction as F

from fastapi.testclient import TestClient
from hypothesis import given, settings
from hypothesis import strategies as st

from groebner.certify import TooClose
from mechanics.two_body import solve_dimensionless


def near_bifurcations(kind: int, k: int, c: int) -> tuple[F, F, F, F]:
    """Two points where equilibria merge, moved by e = 1 / (10^k + c): m1 m2 = 4 + e with n = (2/5, -7/3), and
    (m1, m2, n1, n2) = (1 + e, 1 + 2e, 1 - e, 1 + 3e)."""
    e = F(1, 10**k + c)
    return (F(2), 2 + e / 2, F(2, 5), F(-7, 3)) if kind == 0 else (1 + e, 1 + 2 * e, 1 - e, 1 + 3 * e)


@settings(max_examples=8, deadline=None)
@given(st.integers(0, 1), st.integers(6, 56), st.integers(1, 99))
def test_equilibria_closer_than_doubles_are_refused_and_no_others(kind, k, c):
    """Refused exactly where the merging pairs are closer than doubles tell apart (about sqrt(e) < 1e-16); answered,
    every check passed, where they are not; never a self-contradicting answer (InvariantViolated)."""
    try:
        r = solve_dimensionless(*near_bifurcations(kind, k, c))
    except TooClose as exc:
        assert k >= 30, f"refused at e = 1e-{k}, where doubles still tell the pairs apart: {exc}"
        assert "agree to double precision" in str(exc)
        return
    assert k <= 34, f"at e = 1e-{k} the pairs are closer than doubles, yet listed"
    assert r.complete and r.equilibria


def test_the_service_answers_422_with_the_reason(tmp_path):
    from service.app import create_app
    from service.settings import Settings

    q = 10**40 + 7
    body = {"dimensionless": {"m1": "2", "m2": f"{2 * q + 1}/{q}", "n1": "2/5", "n2": "-7/3"}}
    settings_ = Settings.from_env().with_(db_path=tmp_path / "jobs.sqlite3", store_results=False)
    with TestClient(create_app(settings_), raise_server_exceptions=False) as c:
        answer = c.post("/v1/two-body/equilibria", json=body)
    assert answer.status_code == 422 and "agree to double precision" in answer.json()["detail"], answer.text

"""groebner.strata keeps finite strata by their exact quotient system: a stratum met again is the same stratum, and
the random choices of the solves around it are the same as if it had been solved again."""

from __future__ import annotations

import random
from fractions import Fraction as F

import hypothesis.strategies as st
from hypothesis import given, settings

import groebner.strata as strata
from groebner.quotient import sign_symmetries
from groebner.strata import solve_stratum, zero_patterns
from mechanics.core.geometry.parameters import dimensionless_coefficients
from mechanics.two_body.system import COLUMN_PAIRS, two_body_system


def _text(stratum) -> tuple:
    return (
        stratum.zero,
        stratum.degree,
        stratum.dimension,
        tuple(tuple(str(v) for v in p.values) + (p.multiplicity, p.real) for p in stratum.points),
    )


def _solved(system, zero, seed):
    rng = random.Random(seed)
    stratum = solve_stratum(system, zero, rng, COLUMN_PAIRS, sign_symmetries(system, COLUMN_PAIRS))
    return _text(stratum), rng.getstate()


values = st.sampled_from([F(-49, 20) + F(k, 10) for k in range(0, 50, 7)])


@settings(max_examples=6, deadline=None)
@given(values, values, st.sampled_from([(1, 4), (2, 5), (1, 4, 7, 10), (0,), ()]))
def test_a_kept_stratum_is_the_stratum_solved_afresh(m1, n1, zero):
    """Solved fresh (nothing kept), then again (kept), then fresh again at another seed's state: same stratum, same
    rng state afterwards. A stratum with a22 = a32 = 0 does not depend on n1: the same one is kept for both (unless
    one of them has B = C for body 1, where the system itself changes)."""
    system = two_body_system(dimensionless_coefficients(m1, F(-7, 10), n1, F(17, 10)))
    strata._KEPT.clear()
    fresh = _solved(system, zero, 1)
    assert strata._KEPT, "a finite stratum is kept"
    assert _solved(system, zero, 1) == fresh
    strata._KEPT.clear()
    assert _solved(system, zero, 1) == fresh
    if zero == (1, 4) and 0 not in (
        m1 + n1,
        m1 + n1 + 1,
    ):  # m1 + n1 = 0: D3 = 0, an equation less (not (2.1))
        other = two_body_system(dimensionless_coefficients(m1, F(-7, 10), n1 + 1, F(17, 10)))
        kept = len(strata._KEPT)
        assert _solved(other, zero, 1)[0] == fresh[0]
        assert len(strata._KEPT) == kept  # met again: nothing new kept


def test_the_kept_strata_are_bounded(monkeypatch):
    monkeypatch.setattr(strata, "KEPT_STRATA", 3)
    strata._KEPT.clear()
    system = two_body_system(dimensionless_coefficients(F(3, 10), F(-7, 10), F(1, 2), F(17, 10)))
    for zero in list(zero_patterns(system))[:6]:
        _solved(system, zero, 2)
    assert len(strata._KEPT) == 3


class _Failed(dict):
    """_TRIAL_FAILED as if every stratum's last trial had failed."""

    def get(self, kind, default=None):
        return super().get(kind, True)


@settings(max_examples=5, deadline=None)
@given(values, values)
def test_every_stratum_is_the_same_with_or_without_its_unit_trial(m1, n1):
    """The unit trial (EMPTY_TRIAL) is skipped where it failed the last time (_TRIAL_FAILED): every stratum of a
    two-body point, the empty ones included, is then the one the trial route gives, with the same rng state after,
    and one found empty is tried again next time."""
    system = two_body_system(dimensionless_coefficients(m1, F(-7, 10), n1, F(17, 10)))
    zeros = list(zero_patterns(system))
    kept = strata._TRIAL_FAILED
    try:
        strata._KEPT.clear()
        strata._TRIAL_FAILED = {}
        tried = [_solved(system, zero, 2) for zero in zeros]
        strata._KEPT.clear()
        strata._TRIAL_FAILED = _Failed()
        assert [_solved(system, zero, 2) for zero in zeros] == tried
        empty = [zero for (zero, _, _), failed in strata._TRIAL_FAILED.items() if not failed]
        assert empty and all(not _solved(system, zero, 2)[0][1] for zero in empty)
    finally:
        strata._TRIAL_FAILED = kept


def test_forget_drops_what_is_kept():
    """After forget() nothing is kept (the benchmarks time a fresh solve with it), and the stratum solved again is
    the same."""
    system = two_body_system(dimensionless_coefficients(F(3, 10), F(-7, 10), F(1, 2), F(17, 10)))
    first = _solved(system, (1, 4), 3)
    assert strata._KEPT and strata._ELIMINATIONS
    strata.forget()
    assert not (strata._KEPT or strata._ELIMINATIONS or strata._TRIAL_FAILED)
    assert strata.representation.cache_info().currsize == 0
    assert _solved(system, (1, 4), 3) == first

"""groebner.basis.in_ideal_within: a remainder 0 on the generators of a stopped Buchberger run proves membership, and
a finished run decides; checked against the finished reduced basis (groebner.basis.groebner_basis)."""

from __future__ import annotations

import flint
import hypothesis.strategies as st
from hypothesis import given, settings

from groebner.basis import groebner_basis, in_ideal_within
from groebner.system import Polynomial, System, flint_context, integer_primitive

NAMES = ("x", "y", "z")
small = st.integers(-5, 5)
monomials = st.tuples(*[st.integers(0, 2)] * len(NAMES))
polynomials = st.dictionaries(monomials, small.filter(bool), min_size=1, max_size=4)
STOPPED = (4, 20, 64)
"""Limits that stop most runs here early: their remainders prove membership or say nothing."""
FINISHED = (10_000, 100_000, 100_000)


def _system(gens: list[dict]) -> System:
    return System(NAMES, tuple(Polynomial.from_terms(dict(g)) for g in gens))


def _combination(gens: list[dict], cofactors: list[dict], shift: int) -> dict:
    """sum cofactor_j gen_j + shift, as integer terms."""
    ctx = flint_context(NAMES)
    f = ctx.from_dict({(0, 0, 0): shift})
    for g, c in zip(gens, cofactors):
        f += ctx.from_dict(g) * ctx.from_dict(c)
    return {tuple(m): int(c) for m, c in zip(f.monoms(), f.coeffs())}


@settings(max_examples=60, deadline=None)
@given(
    st.lists(polynomials, min_size=1, max_size=3),
    st.lists(polynomials, min_size=3, max_size=3),
    st.sampled_from([0, 0, 1, 3]),
)
def test_a_proof_is_never_wrong_and_a_finished_run_decides(gens, cofactors, shift):
    system = _system(gens)
    f = _combination(gens, cofactors, shift)
    basis = groebner_basis(system)
    member = basis.contains(dict(integer_primitive(Polynomial.from_terms(f)))) if f else True
    if shift == 0:
        assert member  # a combination of the generators
    if in_ideal_within(system, f, STOPPED):
        assert member
    assert in_ideal_within(system, f, FINISHED) == member


def test_a_stopped_run_can_prove_membership():
    """The case it was made for: the run is stopped, yet the remainder is 0."""
    x, y, z = flint.fmpz_mpoly_ctx.get(NAMES, "degrevlex").gens()
    gens = [x**2 * y - z**3 + 1, y**3 - x * z + 2, z**2 * x - y + 3]
    system = _system([{tuple(m): int(c) for m, c in zip(g.monoms(), g.coeffs())} for g in gens])
    run, done = flint.fmpz_mpoly_vec(gens, gens[0].context()).buchberger_naive(limits=(4, 20, 64))
    assert not done
    f = run[len(run) - 1]  # an S-polynomial's remainder, not a generator
    assert all(f != g for g in gens)
    terms = {tuple(m): int(c) for m, c in zip(f.monoms(), f.coeffs())}
    assert in_ideal_within(system, terms, (4, 20, 64))

"""Saturation by a variable, by Bayer's method (CLO 8.4; Bayer's thesis, 1982).

For a homogeneous ideal and degrevlex with w the smallest variable, dividing each element of the reduced basis by
the largest power of w dividing it gives a basis of the saturation by w. Inhomogeneous ideals go through a
homogenizing variable (saturation commutes with dehomogenization); saturation by a polynomial g goes through a new
variable w = g (groebner.isolated.members, groebner.equidimensional.saturated_by).
"""

from __future__ import annotations

from collections.abc import Sequence

import flint

from groebner.system import Monomial, flint_context

IntTerms = dict[Monomial, int]


def saturate_by_variable(
    polys: Sequence[IntTerms], n: int, i: int, homogenizer_first: bool = False
) -> list[IntTerms]:
    """Generators of <polys> : x_i^oo in n variables, by Bayer's method (module docstring).

    Only x_i smallest in degrevlex matters to the method. The order is x_0 .. x_(n-1), the homogenizer, x_i; with
    `homogenizer_first`, the homogenizer, x_(n-1) .. x_0, x_i, which halves the time of a closure's step (on the
    family strata of (2, 1/2, -1/2, -2) saturated by one coordinate: 0.04-0.08 s against 0.09-0.19 s) and makes
    that of members (the new variable w = g) ten times longer on one stratum there.
    """
    hom = []
    for d in polys:
        deg = max(sum(m) for m in d)
        hom.append({m + (deg - sum(m),): c for m, c in d.items()})
    others = [j for j in range(n + 1) if j != i]  # the homogenizer is n
    order = ([n] + others[-2::-1] if homogenizer_first else others) + [i]
    ctx = flint_context(tuple(f"_v{j}" for j in order))
    gens = [ctx.from_dict({tuple(m[j] for j in order): c for m, c in d.items()}) for d in hom]
    out = []
    for g in flint.fmpz_mpoly_vec(gens, ctx).buchberger_naive().autoreduction():
        if g.is_zero():
            continue
        monoms = g.monoms()
        low = min(m[-1] for m in monoms)
        terms: IntTerms = {}
        for m, c in zip(monoms, g.coeffs()):
            full = [0] * (n + 1)
            for pos, j in enumerate(order):
                full[j] = m[pos]
            full[i] -= low
            key = tuple(full[:n])  # the homogenizer set to 1
            terms[key] = terms.get(key, 0) + int(c)
        terms = {m: c for m, c in terms.items() if c}
        if terms:
            out.append(terms)
    return out


def saturation(
    polys: Sequence[IntTerms], n: int, variables: Sequence[int], homogenizer_first: bool = False
) -> list[IntTerms]:
    """<polys> : (prod of the given variables)^oo, one variable at a time (saturate_by_variable)."""
    out = list(polys)
    for i in variables:
        out = saturate_by_variable(out, n, i, homogenizer_first)
    return out


def with_new_variable(g: IntTerms, n: int) -> IntTerms:
    """w - g in n + 1 variables, w = x_n: the equation that makes a new variable stand for g."""
    return {**{m + (0,): -c for m, c in g.items()}, (0,) * n + (1,): 1}


def saturate_through_new_variable(polys: Sequence[IntTerms], n: int, g: IntTerms) -> list[IntTerms]:
    """Generators of (<polys> + (w - g)) : w^oo in n + 1 variables (w = x_n), by Bayer's method: with w replaced by
    g, the saturation <polys> : g^oo (module docstring)."""
    lifted = [{m + (0,): c for m, c in f.items()} for f in polys] + [with_new_variable(g, n)]
    return saturate_by_variable(lifted, n + 1, n)

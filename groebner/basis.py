"""Reduced Groebner bases over Q (degree reverse lexicographic order) on FLINT's fmpz_mpoly.

The basis is computed exactly: Buchberger's algorithm (FLINT's implementation,
run on integer primitive generators) followed by autoreduction. Everything
derived from it below (dimension, standard monomials, normal forms) is exact.
Reference: Cox, Little, O'Shea, Ideals, Varieties, and Algorithms, ch. 2 and 5.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from typing import cast

import flint

from groebner.system import Monomial, System, flint_context, integer_primitive


class QuotientTooLarge(ValueError):
    """The quotient ring has more standard monomials than the solver will handle densely."""


_SLACK = "_nf_marker"
"""A variable no generator contains; reducing m + _nf_marker recovers the exact scale of NF(m)."""


@dataclass(frozen=True)
class GroebnerBasis:
    """A reduced Groebner basis of the ideal of a system, in degrevlex order."""

    variables: tuple[str, ...]
    polys: tuple[flint.fmpz_mpoly, ...]
    ctx: flint.fmpz_mpoly_ctx = field(repr=False)

    @property
    def leading_monomials(self) -> tuple[Monomial, ...]:
        n = len(self.variables)
        return tuple(tuple(p.monoms()[0][:n]) for p in self.polys)

    @property
    def is_unit(self) -> bool:
        """True when the ideal is the whole ring: the system has no solution at all."""
        return any(all(e == 0 for e in m) for m in self.leading_monomials)

    def dimension(self) -> int:
        """Krull dimension: the largest set of variables free of every leading monomial (CLO 9.3)."""
        if self.is_unit:
            return -1
        supports = {frozenset(i for i, e in enumerate(m) if e) for m in self.leading_monomials}
        return largest_free_set(frozenset(supports), frozenset(range(len(self.variables))))

    def standard_monomials(self, limit: int = 50_000) -> list[Monomial]:
        """The monomials outside the leading-term ideal: a basis of Q[x]/I (CLO 5.3, Prop. 4); zero-dimensional ideals only.

        Found degree by degree: every divisor of a standard monomial is standard, so each one is x_i times a
        standard monomial s; then a leading monomial dividing x_i s but not s has exponent (x_i s)_i in x_i, and
        only those are tested (`_leading_by_exponent`). Sorted by degree, then exponents.
        """
        n = len(self.variables)
        by_exponent = _leading_by_exponent(self.leading_monomials)

        def standard(m: Monomial, i: int) -> bool:
            return not any(all(a <= b for a, b in zip(lm, m)) for lm in by_exponent.get((i, m[i]), ()))

        zero = (0,) * n
        if any(not any(lm) for lm in self.leading_monomials):
            return []
        frontier = [zero]
        found = 0
        std: list[Monomial] = []
        while frontier:
            std += frontier
            found += len(frontier)
            if found > limit:
                raise QuotientTooLarge(f"more than {limit} standard monomials")
            layer = {m[:i] + (m[i] + 1,) + m[i + 1 :]: i for m in frontier for i in range(n)}
            frontier = [m for m, i in layer.items() if standard(m, i)]
        return sorted(std, key=lambda m: (sum(m), m))

    def normal_form(self, monomial: Monomial) -> dict[Monomial, Fraction]:
        """NF(x^m) exactly: the unique combination of standard monomials congruent to x^m."""
        out, scale = self.scaled_normal_form(self.ctx.from_dict({tuple(monomial) + (0,): 1}))
        return {m: Fraction(c, scale) for m, c in out.items()}

    def contains(self, terms: dict[Monomial, int]) -> bool:
        """True when the polynomial (integer terms in the basis' variables) lies in the ideal: its normal form is 0
        (CLO 2.6, Corollary 2)."""
        poly = self.ctx.from_dict({tuple(m) + (0,): c for m, c in terms.items()})
        vec = flint.fmpz_mpoly_vec(list(self.polys), self.ctx)
        return poly.reduction_primitive_part(vec).is_zero()  # type: ignore[attr-defined]

    def scaled_normal_form(self, poly: flint.fmpz_mpoly) -> tuple[dict[Monomial, int], int]:
        """NF(poly) as integer coefficients over one common denominator (the marker variable keeps the scale)."""
        n = len(self.variables)
        marker = self.ctx.gens()[n]
        vec = flint.fmpz_mpoly_vec(list(self.polys), self.ctx)
        r = (poly + marker).reduction_primitive_part(vec)  # type: ignore[attr-defined]
        scale, out = None, {}
        for m, c in r.to_dict().items():
            if m[n]:
                scale = int(c)
            else:
                out[tuple(m[:n])] = int(c)
        if scale is None:
            raise ArithmeticError("normal form lost its marker")
        return out, scale


def largest_free_set(supports: frozenset[frozenset[int]], variables: frozenset[int]) -> int:
    """The size of the largest U within `variables` that contains no support (CLO 9.3, the dimension's definition).

    Branch on a smallest support s inside the variables left: U misses some v of s, so the answer is the best over
    v of the same question without v (each set of variables left is answered once); when no support lies inside
    them, all of them are free.

    >>> largest_free_set(frozenset({frozenset({0}), frozenset({1, 2})}), frozenset(range(3)))
    1
    """
    return _best(variables, list(supports), {})


def _best(left: frozenset[int], candidates: list[frozenset[int]], known: dict[frozenset[int], int]) -> int:
    """`largest_free_set` for the variables `left`, each set answered once in `known`. A module function, not a
    closure: a closure that calls itself is a reference cycle, garbage for the collector that a count pauses
    (mechanics.models.collector_paused) at every point whose dimension is asked (m1 = -m2 = n1, two-body)."""
    if left not in known:
        inside = [s for s in candidates if s <= left]
        if not inside:
            known[left] = len(left)
        else:
            smallest = min(inside, key=len)
            known[left] = max(_best(left - {v}, inside, known) for v in smallest)
    return known[left]


def _leading_by_exponent(lms: tuple[Monomial, ...]) -> dict[tuple[int, int], list[Monomial]]:
    """The leading monomials by (variable i, their exponent in x_i), for every i they contain."""
    out: dict[tuple[int, int], list[Monomial]] = {}
    for lm in lms:
        for i, e in enumerate(lm):
            if e:
                out.setdefault((i, e), []).append(lm)
    return out


def _generators(
    system: System, ctx: flint.fmpz_mpoly_ctx, pad: tuple[int, ...] = ()
) -> list[flint.fmpz_mpoly]:
    """The system's nonzero equations as integer primitive polynomials of ctx (exponents padded by `pad`)."""
    gens = [ctx.from_dict({m + pad: c for m, c in integer_primitive(f).items()}) for f in system.equations]
    return [g for g in gens if not g.is_zero()]


@lru_cache(maxsize=16)
def groebner_basis(system: System) -> GroebnerBasis:
    """The reduced degrevlex Groebner basis of the ideal generated by the system's equations.

    The latest few are kept: a stratum found not finite by its representation (groebner.exact) is split next
    (groebner.isolated.pieces), and the basis that proved its dimension is the one the split begins with.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> gb = groebner_basis(System.from_sympy([x**2 + y**2 - 1, x - y], [x, y]))
    >>> [str(p) for p in gb.polys], gb.dimension(), gb.standard_monomials()
    (['x - y', '2*y^2 - 1'], 0, [(0, 0), (0, 1)])
    """
    variables = system.variables
    ctx = flint_context(variables + (_SLACK,))
    gens = _generators(system, ctx, (0,))
    if not gens:
        return GroebnerBasis(variables, (), ctx)
    return _reduced(variables, ctx, flint.fmpz_mpoly_vec(gens, ctx).buchberger_naive())


def groebner_basis_within(system: System, limits: tuple[int, int, int]) -> GroebnerBasis | None:
    """groebner_basis(system) when Buchberger's algorithm finishes within `limits` (basis length, polynomial
    length, coefficient bits: unit_within), else None. The limits bound the work and depend on the input only."""
    variables = system.variables
    ctx = flint_context(variables + (_SLACK,))
    gens = _generators(system, ctx, (0,))
    if not gens:
        return GroebnerBasis(variables, (), ctx)
    run = flint.fmpz_mpoly_vec(gens, ctx).buchberger_naive(limits=limits)
    found, done = cast(tuple[flint.fmpz_mpoly_vec, bool], run)  # the stubs do not know the limits
    return _reduced(variables, ctx, found) if done else None


def _reduced(
    variables: tuple[str, ...], ctx: flint.fmpz_mpoly_ctx, vec: flint.fmpz_mpoly_vec
) -> GroebnerBasis:
    """The reduced basis of a Groebner basis `vec` (autoreduction), by leading monomial; 1 when it holds a unit."""
    n = len(variables)
    vec = vec.autoreduction()
    polys = sorted((p for p in vec if not p.is_zero()), key=lambda p: p.monoms()[0][::-1])
    if any(all(e == 0 for e in p.monoms()[0][:n]) for p in polys):
        polys = [ctx.from_dict({(0,) * (n + 1): 1})]
    return GroebnerBasis(variables, tuple(polys), ctx)


def in_ideal_within(system: System, terms: dict[Monomial, int], limits: tuple[int, int, int]) -> bool:
    """True when the polynomial (integer terms) is proven to lie in the ideal: its remainder on the generators that
    Buchberger's algorithm has found within `limits` is 0. Every generator found lies in the ideal, so a remainder 0
    writes c f as a combination of them (c a nonzero integer, the division's scale); when the run has finished they
    are a Groebner basis and the test decides (CLO 2.6, Corollary 2). False proves nothing. On the 13-variable
    surface of (7, 1/7, -1/7, -7) the first equation's remainder on the 26 generators found within
    (100, 1000, 1000) is 0 in 5 ms, where the finished basis takes 0.2-0.4 s.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> s = System.from_sympy([x * y - 1, y**2 - 2], [x, y])
    >>> in_ideal_within(s, {(1, 0): 2, (0, 1): -1}, (10, 10, 64)), in_ideal_within(s, {(1, 0): 1}, (10, 10, 64))
    (True, False)
    """
    ctx = flint_context(system.variables)
    gens = _generators(system, ctx)
    poly = ctx.from_dict({tuple(m): c for m, c in terms.items()})
    if poly.is_zero():
        return True
    if not gens:
        return False
    run = flint.fmpz_mpoly_vec(gens, ctx).buchberger_naive(limits=limits)
    found, _ = cast(tuple[flint.fmpz_mpoly_vec, bool], run)  # the stubs do not know the limits
    return bool(poly.reduction_primitive_part(found).is_zero())  # type: ignore[attr-defined]


def unit_within(system: System, limits: tuple[int, int, int]) -> bool:
    """True when Buchberger's algorithm, stopped at `limits` (basis length, polynomial length, coefficient bits),
    has put a nonzero constant among the generators: then 1 is in the ideal and the system has no solution.

    A run stopped early still generates the same ideal (FLINT's buchberger_naive with limits), so a constant among
    its generators proves 1 in I; False proves nothing. The limits bound the work and depend on the input only.

    >>> import sympy
    >>> x, y = sympy.symbols("x y")
    >>> unit_within(System.from_sympy([x * y - 1, x], [x, y]), (10, 10, 64))
    True
    >>> unit_within(System.from_sympy([x * y - 1], [x, y]), (10, 10, 64))
    False
    """
    ctx = flint_context(system.variables)
    gens = _generators(system, ctx)
    if any(g.is_constant() for g in gens):
        return True
    if not gens:
        return False
    run = flint.fmpz_mpoly_vec(gens, ctx).buchberger_naive(limits=limits)
    # (the basis so far, whether it is complete): the type stubs do not know the limits
    found, _ = cast(tuple[flint.fmpz_mpoly_vec, bool], run)
    return any(p.is_constant() and not p.is_zero() for p in found)

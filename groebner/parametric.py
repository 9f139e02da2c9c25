"""Systems with parameters: strata proven empty at a parameter point by an eliminant computed once for all points.

For a system F(x, p) = 0 and a zero pattern S, let J_S = (F) + (x_i : i in S) + (t prod_{j not in S} x_j - 1) in
Q[x, t, p]: its points over p0 are the solutions at p0 with exactly the coordinates in S zero (the stratum S).
Every g in J_S ∩ Q[p] vanishes wherever the stratum is not empty, so one g with g(p0) != 0 proves the stratum
empty at p0 (elimination ideal: Cox, Little, O'Shea, "Ideals, Varieties, and Algorithms", ch. 3, §1-2). A lex
basis of J_S with x > t > p contains generators of J_S ∩ Q[p] (the Elimination Theorem, ibid. §1, Thm. 2).

Learn once, apply at every point: `eliminants` is one basis per pattern in the parameters as variables; at a
point, `empty_at` only evaluates its polynomials exactly, where a basis of the stratum would be computed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import cast

import flint

from groebner.system import Monomial, Polynomial, System, integer_primitive

Pattern = tuple[int, ...]


@dataclass(frozen=True)
class ParametricSystem:
    """Equations in the variables and the parameters (polynomial in both; exponents: variables, then parameters)."""

    variables: tuple[str, ...]
    parameters: tuple[str, ...]
    equations: tuple[Polynomial, ...]

    def at(self, values: Sequence[Fraction]) -> System:
        """The system at the parameter point `values` (equations that vanish there are dropped).

        >>> f = Polynomial.from_terms({(1, 1): Fraction(1), (0, 0): Fraction(-1)})  # p x - 1
        >>> ParametricSystem(("x",), ("p",), (f,)).at([Fraction(2)]).equations[0].terms
        (((0,), Fraction(-1, 1)), ((1,), Fraction(2, 1)))
        """
        n = len(self.variables)
        out = []
        for f in self.equations:
            terms: dict[Monomial, Fraction] = {}
            for m, c in f.terms:
                x, p = m[:n], m[n:]
                terms[x] = terms.get(x, Fraction(0)) + c * _power_product(values, p)
            g = Polynomial.from_terms(terms)
            if not g.is_zero:
                out.append(g)
        return System(self.variables, tuple(out))


def _power_product(values: Sequence[Fraction], exponents: Sequence[int]) -> Fraction:
    out = Fraction(1)
    for v, e in zip(values, exponents):
        if e:
            out *= Fraction(v) ** e
    return out


def eliminants(
    ps: ParametricSystem, zero: Pattern, limits: tuple[int, int, int] | None = None
) -> tuple[Polynomial, ...]:
    """Generators of J_S ∩ Q[p] for the zero pattern S (polynomials in the parameters), from a lex basis of J_S.

    With `limits` (basis length, polynomial length, coefficient bits) Buchberger's algorithm stops where FLINT's
    buchberger_naive does with them: the generators so far still generate J_S, so those in the parameters alone are
    still in J_S ∩ Q[p] (each proves the stratum empty where it is not 0), though maybe not all of them. The limits
    bound the work by the input alone, where a time limit would make the result depend on the machine's load.

    >>> f = Polynomial.from_terms({(1, 1): Fraction(1), (0, 0): Fraction(-1)})  # p x - 1: x = 0 needs -1 = 0
    >>> eliminants(ParametricSystem(("x",), ("p",), (f,)), (0,))[0].terms
    (((0,), Fraction(1, 1)),)
    >>> eliminants(ParametricSystem(("x",), ("p",), (f,)), ())  # x = 1/p for every p != 0: dense, no eliminant
    ()
    """
    n = len(ps.variables)
    ctx = flint.fmpz_mpoly_ctx.get(ps.variables + ("_t",) + ps.parameters, "lex")
    gens = ctx.gens()
    lift = lambda m: tuple(m[:n]) + (0,) + tuple(m[n:])  # noqa: E731
    polys = [ctx.from_dict({lift(m): c for m, c in integer_primitive(f).items()}) for f in ps.equations]
    polys += [gens[i] for i in zero]
    sat = gens[n]
    for j in range(n):
        if j not in zero:
            sat *= gens[j]
    polys.append(sat - 1)
    vec = flint.fmpz_mpoly_vec(polys, ctx)
    if limits is None:
        basis = vec.buchberger_naive()
    else:  # (the generators so far, whether they are a basis): the type stubs do not know the limits
        basis, _ = cast(tuple[flint.fmpz_mpoly_vec, bool], vec.buchberger_naive(limits=limits))
    out = []
    for g in basis:
        monoms = g.monoms()
        if g.is_zero() or any(any(m[: n + 1]) for m in monoms):
            continue
        out.append(
            Polynomial.from_terms(
                {tuple(int(e) for e in m[n + 1 :]): Fraction(int(c)) for m, c in zip(monoms, g.coeffs())}
            )
        )
    return tuple(out)


@dataclass(frozen=True)
class Emptiness:
    """For some zero patterns, generators of J_S ∩ Q[p]: the stratum S is empty wherever one of them is not zero."""

    system: ParametricSystem
    eliminants: tuple[tuple[Pattern, tuple[Polynomial, ...]], ...]

    @staticmethod
    def learned(ps: ParametricSystem, patterns: Iterable[Pattern]) -> Emptiness:
        """The eliminants of each pattern that has some (patterns empty at one generic point are the candidates)."""
        found = ((z, eliminants(ps, z)) for z in patterns)
        return Emptiness(ps, tuple((z, g) for z, g in found if g))

    def empty_at(self, values: Sequence[Fraction]) -> frozenset[Pattern]:
        """The patterns whose stratum is proven empty at the parameter point: some eliminant is not 0 there."""
        return frozenset(
            z
            for z, gs in self.eliminants
            if any(sum((c * _power_product(values, m) for m, c in g.terms), Fraction(0)) != 0 for g in gs)
        )

    def to_dict(self) -> dict:
        """A JSON-able form (exponent lists and coefficient strings), for a cache kept across restarts."""
        poly = lambda f: [[list(m), str(c)] for m, c in f.terms]  # noqa: E731
        return {
            "variables": list(self.system.variables),
            "parameters": list(self.system.parameters),
            "equations": [poly(f) for f in self.system.equations],
            "eliminants": [[list(z), [poly(g) for g in gs]] for z, gs in self.eliminants],
        }

    @staticmethod
    def from_dict(d: Mapping) -> Emptiness:
        """The inverse of `to_dict`."""
        poly = lambda t: Polynomial.from_terms({tuple(m): Fraction(c) for m, c in t})  # noqa: E731
        ps = ParametricSystem(
            tuple(d["variables"]), tuple(d["parameters"]), tuple(poly(f) for f in d["equations"])
        )
        return Emptiness(ps, tuple((tuple(z), tuple(poly(g) for g in gs)) for z, gs in d["eliminants"]))


@dataclass(frozen=True)
class ParameterPoint:
    """A system given as a parametric family at a point, with the family's eliminants: what `solve` may skip."""

    emptiness: Emptiness
    values: tuple[Fraction, ...]

    def empty_strata(self, system: System) -> frozenset[Pattern]:
        """The strata proven empty here, after checking exactly that `system` is the family at this point."""
        family = self.emptiness.system.at(self.values)
        if _normalized(family) != _normalized(system):
            raise ValueError("the system is not the parametric family at these parameter values")
        return self.emptiness.empty_at(self.values)


def _normalized(system: System) -> tuple:
    return (
        system.variables,
        tuple(sorted(tuple(sorted(integer_primitive(f).items())) for f in system.equations)),
    )

"""Polynomial systems over Q: named variables and equations with rational coefficients."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction

import flint

Monomial = tuple[int, ...]
Terms = Mapping[Monomial, Fraction]


@dataclass(frozen=True)
class Polynomial:
    """A polynomial as a map from exponent vectors to nonzero rational coefficients."""

    terms: tuple[tuple[Monomial, Fraction], ...]

    @staticmethod
    def from_terms(terms: Terms) -> Polynomial:
        return Polynomial(
            tuple(
                sorted(
                    (tuple(m), c if type(c) is Fraction else Fraction(c)) for m, c in terms.items() if c != 0
                )
            )
        )

    @property
    def is_zero(self) -> bool:
        return not self.terms

    def degree(self) -> int:
        return max((sum(m) for m, _ in self.terms), default=-1)


@dataclass(frozen=True)
class System:
    """Equations f_1 = ... = f_k = 0 in the named variables, coefficients exact rationals."""

    variables: tuple[str, ...]
    equations: tuple[Polynomial, ...]

    @property
    def nvars(self) -> int:
        return len(self.variables)

    @staticmethod
    def from_sympy(equations: Iterable, variables: Sequence) -> System:
        """Build from sympy expressions with rational coefficients in the given symbols.

        >>> import sympy
        >>> x, y = sympy.symbols("x y")
        >>> s = System.from_sympy([x**2 - sympy.Rational(1, 2) * y, x * y - 1], [x, y])
        >>> s.variables, [format_polynomial(f, s.variables) for f in s.equations]
        (('x', 'y'), ['x^2 - 1/2*y', 'x*y - 1'])
        """
        import sympy

        gens = [sympy.Symbol(v) if isinstance(v, str) else v for v in variables]
        polys = []
        for e in equations:
            p = sympy.Poly(sympy.expand(e), *gens, domain="QQ")
            terms = {m: Fraction(int(c.p), int(c.q)) for m, c in p.terms()}
            polys.append(Polynomial.from_terms(terms))
        return System(tuple(str(g) for g in gens), tuple(q for q in polys if not q.is_zero))

    @staticmethod
    def from_flint(equations: Iterable[flint.fmpq_mpoly], variables: Sequence[str]) -> System:
        """Build from FLINT polynomials over Q in the given variables (the generators of their context).

        >>> ctx = flint.fmpq_mpoly_ctx.get(("x", "y"), "degrevlex")
        >>> x, y = ctx.gens()
        >>> s = System.from_flint([x**2 - flint.fmpq(1, 2) * y, x * y - 1], ("x", "y"))
        >>> [format_polynomial(f, s.variables) for f in s.equations]
        ['x^2 - 1/2*y', 'x*y - 1']
        """
        polys = [
            Polynomial.from_terms(
                {tuple(map(int, m)): Fraction(int(c.p), int(c.q)) for m, c in zip(e.monoms(), e.coeffs())}
            )
            for e in equations
        ]
        return System(tuple(variables), tuple(q for q in polys if not q.is_zero))

    def substitute_zero(self, zero: Iterable[int]) -> System:
        """The system with the variables of index in `zero` set to 0 (they stay as variables)."""
        zero = set(zero)
        eqs = []
        for f in self.equations:
            terms = {m: c for m, c in f.terms if not any(m[i] for i in zero)}
            if terms:
                eqs.append(Polynomial.from_terms(terms))
        eqs += [
            Polynomial.from_terms({tuple(int(j == i) for j in range(self.nvars)): Fraction(1)})
            for i in sorted(zero)
        ]
        return System(self.variables, tuple(eqs))

    def with_variable(self, name: str) -> System:
        """The same equations in one more (last) variable."""
        eqs = tuple(Polynomial(tuple((m + (0,), c) for m, c in f.terms)) for f in self.equations)
        return System(self.variables + (name,), eqs)

    def add(self, *equations: Polynomial) -> System:
        return System(self.variables, self.equations + tuple(equations))


def restricted(f: Polynomial, zero: Iterable[int], keep: Sequence[int]) -> Polynomial:
    """f at x_zero = 0, in the coordinates `keep` (the terms without a zero variable, exponents of `keep` only).

    >>> f = Polynomial.from_terms({(1, 1, 0): Fraction(2), (0, 0, 2): Fraction(-1)})
    >>> restricted(f, (0,), (1, 2)).terms
    (((0, 2), Fraction(-1, 1)),)
    """
    zs = set(zero)
    return Polynomial.from_terms(
        {tuple(m[i] for i in keep): c for m, c in f.terms if not any(m[i] for i in zs)}
    )


def saturated(system: System, extra: Sequence[Polynomial] = (), away: Sequence[Polynomial] = ()) -> System:
    """system + extra, saturated by t (prod of all variables) (prod of `away`) = 1, t a new last variable.

    >>> s = saturated(System(("x",), (Polynomial.from_terms({(2,): Fraction(1), (1,): Fraction(-1)}),)))
    >>> [format_polynomial(f, s.variables) for f in s.equations]
    ['x^2 - x', 'x*_t - 1']
    """
    n = system.nvars
    sat = Polynomial.from_terms({(1,) * n: Fraction(1)})
    for g in away:
        sat = _multiply(sat, g)
    t_sat = Polynomial.from_terms({**{m + (1,): c for m, c in sat.terms}, (0,) * (n + 1): Fraction(-1)})
    eqs = tuple(
        Polynomial(tuple((m + (0,), c) for m, c in f.terms)) for f in tuple(system.equations) + tuple(extra)
    )
    return System(system.variables + ("_t",), eqs + (t_sat,))


def _multiply(f: Polynomial, g: Polynomial) -> Polynomial:
    out: dict[tuple[int, ...], Fraction] = {}
    for m1, c1 in f.terms:
        for m2, c2 in g.terms:
            m = tuple(a + b for a, b in zip(m1, m2))
            out[m] = out.get(m, Fraction(0)) + c1 * c2
    return Polynomial.from_terms(out)


def format_polynomial(f: Polynomial, variables: Sequence[str]) -> str:
    """A polynomial written as text, e.g. '3/10*a21*b21 - a31^2'."""
    if f.is_zero:
        return "0"
    parts = []
    for m, c in sorted(f.terms, key=lambda t: (-sum(t[0]), t[0]), reverse=False):
        mono = "*".join(v if e == 1 else f"{v}^{e}" for v, e in zip(variables, m) if e)
        if not mono:
            parts.append(str(c))
        elif c == 1:
            parts.append(mono)
        elif c == -1:
            parts.append("-" + mono)
        else:
            parts.append(f"{c}*{mono}")
    return " + ".join(parts).replace("+ -", "- ")


def integer_primitive(f: Polynomial) -> dict[Monomial, int]:
    """The integer polynomial c f with c > 0 clearing denominators and content (same zero set)."""
    from math import gcd, lcm

    den = lcm(*(c.denominator for _, c in f.terms)) if f.terms else 1
    ints = {m: c.numerator * (den // c.denominator) for m, c in f.terms}
    g = gcd(*ints.values()) if ints else 1
    return {m: v // g for m, v in ints.items()} if g > 1 else ints


def flint_context(variables: Sequence[str], order: str = "degrevlex") -> flint.fmpz_mpoly_ctx:
    return flint.fmpz_mpoly_ctx.get(tuple(variables), order)

"""Evaluation of a system and its Jacobian: in floating point (numpy) and in ball arithmetic (arb/acb)."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import flint
import numpy as np

from groebner.system import Polynomial, System


def derivative(f: Polynomial, i: int) -> Polynomial:
    """d f / d x_i."""
    terms: dict[tuple[int, ...], Fraction] = {}
    for m, c in f.terms:
        if m[i]:
            mm = m[:i] + (m[i] - 1,) + m[i + 1 :]
            terms[mm] = terms.get(mm, Fraction(0)) + c * m[i]
    return Polynomial.from_terms(terms)


BallTerms = tuple[tuple[flint.fmpq, tuple[int, ...]], ...]
"""A polynomial ready for ball evaluation: per term its coefficient and its monomial's factors (i repeated e times)."""


def ball_terms(f: Polynomial) -> BallTerms:
    """The terms of f as (c, factors): c x^m = c x_i1 x_i2 ... x_id with i1 <= i2 <= ... (x_i^e is e factors x_i).

    >>> f = Polynomial.from_terms({(2, 1): Fraction(3, 2), (0, 0): Fraction(-1)})  # 3/2 x^2 y - 1
    >>> [(str(c), i) for c, i in ball_terms(f)]
    [('-1', ()), ('3/2', (0, 0, 1))]
    """
    return tuple(
        (flint.fmpq(c.numerator, c.denominator), tuple(i for i, e in enumerate(m) for _ in range(e)))
        for m, c in f.terms
    )


def terms_value(terms: BallTerms, x, zero):
    """sum_terms c x_i1 x_i2 ... at the balls x, multiplied left to right and added in order, starting from `zero`:
    every operation a ball operation, so the result holds every value of the polynomial on the balls."""
    total = zero
    for c, factors in terms:
        t = c
        for i in factors:
            t = t * x[i]
        total = total + t
    return total


def ball_value(f: Polynomial, x, zero):
    """f at the balls x (arb or acb; `zero` of the same type), in ball arithmetic: the result holds every value."""
    return terms_value(ball_terms(f), x, zero)


@dataclass(frozen=True)
class CompiledSystem:
    """A square or overdetermined system ready for repeated numeric and interval evaluation."""

    system: System
    jacobian: tuple[tuple[Polynomial, ...], ...]

    @staticmethod
    def of(system: System) -> CompiledSystem:
        jac = tuple(tuple(derivative(f, i) for i in range(system.nvars)) for f in system.equations)
        return CompiledSystem(system, jac)

    # floating point -------------------------------------------------------
    @staticmethod
    def _eval_float(f: Polynomial, x: np.ndarray) -> complex:
        total: complex = 0
        for m, c in f.terms:
            t: complex = float(c)
            for xi, e in zip(x, m):
                if e:
                    t = t * xi**e
            total = total + t
        return total

    def value(self, x: np.ndarray) -> np.ndarray:
        return np.array([self._eval_float(f, x) for f in self.system.equations])

    def jacobian_value(self, x: np.ndarray) -> np.ndarray:
        return np.array([[self._eval_float(d, x) for d in row] for row in self.jacobian])

    # balls -------------------------------------------------------------------
    @cached_property
    def _value_terms(self) -> tuple[BallTerms, ...]:
        return tuple(ball_terms(f) for f in self.system.equations)

    @cached_property
    def _jacobian_terms(self) -> tuple[tuple[BallTerms, ...], ...]:
        return tuple(tuple(ball_terms(d) for d in row) for row in self.jacobian)

    def value_ball(self, x: list, zero) -> list:
        return [terms_value(f, x, zero) for f in self._value_terms]

    def jacobian_ball(self, x: list, zero) -> list[list]:
        return [[terms_value(d, x, zero) for d in row] for row in self._jacobian_terms]


def newton(compiled: CompiledSystem, x: np.ndarray, steps: int = 8, tol: float = 1e-15) -> np.ndarray:
    """Newton's method (least squares for overdetermined systems) from x."""
    x = np.array(x, dtype=complex if np.iscomplexobj(x) else float)
    for _ in range(steps):
        F = compiled.value(x)
        J = compiled.jacobian_value(x)
        dx, *_ = np.linalg.lstsq(J, F, rcond=None)
        x = x - dx
        if np.max(np.abs(dx)) <= tol * (1 + np.max(np.abs(x))):
            break
    return x

"""Evaluation of a system and its Jacobian: in floating point (numpy) and in ball arithmetic (arb/acb)."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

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


def ball_value(f: Polynomial, x, zero):
    """f at the balls x (arb or acb; `zero` of the same type), in ball arithmetic: the result holds every value."""
    total = zero
    for m, c in f.terms:
        t = flint.fmpq(c.numerator, c.denominator)
        for xi, e in zip(x, m):
            for _ in range(e):
                t = t * xi
        total = total + t
    return total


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
    _eval_ball = staticmethod(lambda f, x, zero: ball_value(f, x, zero))

    def value_ball(self, x: list, zero) -> list:
        return [self._eval_ball(f, x, zero) for f in self.system.equations]

    def jacobian_ball(self, x: list, zero) -> list[list]:
        return [[self._eval_ball(d, x, zero) for d in row] for row in self.jacobian]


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

"""groebner.multiplicity against the whole ideal's Groebner basis: dim Q[x]/I, where every solution's multiplicity
is known by construction."""

from __future__ import annotations

from fractions import Fraction

import flint
import numpy as np
import sympy
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from groebner.basis import groebner_basis
from groebner.evaluate import CompiledSystem
from groebner.exact import precision
from groebner.multiplicity import NumberField, local_order, multiplicity, pivoted_columns
from groebner.strata import stratum_system
from groebner.system import System

small = st.integers(-3, 3)
X = sympy.symbols("x1 x2 x3")


def invertible(rows):
    return sympy.Matrix(rows).det() != 0


def degree(system: System) -> int:
    return len(groebner_basis(system).standard_monomials())


@settings(max_examples=25, deadline=None)
@given(
    m=st.integers(1, 5),
    q=st.lists(small, min_size=4, max_size=4),
    A=st.lists(st.lists(small, min_size=3, max_size=3), min_size=3, max_size=3).filter(invertible),
    P=st.lists(st.lists(small, min_size=3, max_size=3), min_size=3, max_size=3).filter(invertible),
    p=st.lists(st.fractions(-3, 3, max_denominator=4), min_size=3, max_size=3),
)
def test_a_single_solution_of_known_multiplicity_in_mixed_coordinates(m, q, A, P, p):
    """f = (y1^m, y2 - q2(y1), y3 - q3(y1)) has one solution, y = 0, of multiplicity m; so has P f(A (x - p))
    for invertible A and P, at x = p: the order found must be m, and dim Q[x]/I (the basis's count) is m too."""
    y1, y2, y3 = sympy.Matrix(A) * sympy.Matrix([X[i] - sympy.Rational(p[i]) for i in range(3)])
    f = [y1**m, y2 - q[0] * y1 - q[1] * y1**2, y3 - q[2] * y1**2 - q[3] * y1**3]
    F = [sympy.expand(e) for e in sympy.Matrix(P) * sympy.Matrix(f)]
    system = System.from_sympy(F, X)
    assert degree(system) == m
    Q = NumberField(flint.fmpq_poly([0, 1]))  # Q itself: Q[s]/(s)
    point = [flint.fmpq_poly([flint.fmpq(Fraction(v).numerator, Fraction(v).denominator)]) for v in p]
    compiled = CompiledSystem.of(system)
    orders = {local_order(compiled, point, Q, ([i], [j]), 8) for i in range(3) for j in range(3)}
    assert m in orders and orders <= {
        m,
        None,
    }  # a pivot whose minor is singular says nothing, none says otherwise


@settings(max_examples=20, deadline=None)
@given(
    a=st.integers(1, 4),
    b=st.integers(1, 4),
    crossed=st.booleans(),
    q=st.lists(small, min_size=3, max_size=3),
    A=st.lists(st.lists(small, min_size=3, max_size=3), min_size=3, max_size=3).filter(invertible),
    P=st.lists(st.lists(small, min_size=3, max_size=3), min_size=3, max_size=3).filter(invertible),
    p=st.lists(st.fractions(-3, 3, max_denominator=4), min_size=3, max_size=3),
)
def test_corank_two(a, b, crossed, q, A, P, p):
    """(y1^a, y2^b, y3 - q(y1, y2)) has one solution of multiplicity a b, (y1 y2, y1^a + y2^b, ...) one of
    multiplicity a + b (a, b >= 2 in the second); in mixed coordinates at x = p, where the Jacobian's corank is
    up to 2, the multiplicity found must be the basis's count, with the pivots chosen from the Jacobian."""
    import numpy as np

    from groebner.multiplicity import _pivots

    y1, y2, y3 = sympy.Matrix(A) * sympy.Matrix([X[i] - sympy.Rational(p[i]) for i in range(3)])
    if crossed:
        a, b = max(a, 2), max(b, 2)
        head = [y1 * y2, y1**a + y2**b]
    else:
        head = [y1**a, y2**b]
    f = head + [y3 - q[0] * y1 - q[1] * y2 - q[2] * y1 * y2]
    F = [sympy.expand(e) for e in sympy.Matrix(P) * sympy.Matrix(f)]
    system = System.from_sympy(F, X)
    expected = a + b if crossed else a * b
    assume(expected <= 8)  # the order the solver asks for
    assert degree(system) == expected
    Q = NumberField(flint.fmpq_poly([0, 1]))
    point = [flint.fmpq_poly([flint.fmpq(Fraction(v).numerator, Fraction(v).denominator)]) for v in p]
    at = {X[i]: sympy.Rational(p[i]) for i in range(3)}
    J = np.array(sympy.Matrix(F).jacobian(X).subs(at), dtype=float)
    assert local_order(CompiledSystem.of(system), point, Q, _pivots(J), 8) == expected


@settings(max_examples=15, deadline=None)
@given(
    d=st.sampled_from([2, 3, 5, 7, 10]),
    m=st.integers(1, 4),
    r=small,
    s=st.integers(1, 4),
)
def test_a_point_in_a_quadratic_field(d, m, r, s):
    """x^2 = d and (y - r x - s (1 + x))^m = 0: two conjugate points with x = +-sqrt(d), each of multiplicity m.

    The point is found from a ball around it among its stratum's representation, in the field Q(sqrt(d)); the
    basis counts deg I = 2 m."""
    x, y = X[:2]
    eqs = [x**2 - d, sympy.expand((y - r * x - s * (1 + x)) ** m)]
    system = System.from_sympy(eqs, [x, y])
    assert degree(system) == 2 * m
    with precision(256):
        root = flint.arb(d).sqrt()
        ball = [flint.acb(root), flint.acb(r * root + s * (1 + root))]
        if ball[1].contains(0):
            return  # the stratum with no zero coordinate does not hold this point
        assert multiplicity(stratum_system(system, ()), [0, 1], CompiledSystem.of(system), ball) == m


def test_a_ball_that_holds_no_solution_is_not_decided():
    """The point must be one of the stratum's: a ball beside every root gives None, never a number."""
    x, y = X[:2]
    system = System.from_sympy([x**2 - 2, (y - x) ** 2], [x, y])
    with precision(256):
        ball = [flint.acb(flint.arb(2).sqrt()), flint.acb(3)]
        assert multiplicity(stratum_system(system, ()), [0, 1], CompiledSystem.of(system), ball) is None


@settings(max_examples=200, deadline=None)
@given(
    st.integers(1, 3),
    st.integers(0, 10),
    st.integers(0, 2**32 - 1),
    st.booleans(),
    st.lists(st.integers(0, 12), max_size=3),
)
def test_pivoted_columns_are_lapacks(c, extra, seed, complex_entries, zero_columns):
    """pivoted_columns against scipy's QR with column pivoting (LAPACK geqp3) on random c x n matrices, real and
    complex, some columns zero: the same first c pivots."""
    from scipy.linalg import qr

    rng = np.random.default_rng(seed)
    n = c + extra
    X = rng.normal(size=(c, n)) + (1j * rng.normal(size=(c, n)) if complex_entries else 0)
    for k in zero_columns:
        X[:, k % n] = 0
    _, _, lapack = qr(X, pivoting=True)
    assert sorted(pivoted_columns(X, c)) == sorted(int(k) for k in lapack[:c])

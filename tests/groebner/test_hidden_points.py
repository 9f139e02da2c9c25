"""A family piece none of whose basis elements factors can still hold an isolated point (groebner.equidimensional):
a twisted cubic or a quartic curve and a point off it, in integer linear coordinates, where the reduced basis of
the union's ideal has no factoring element at some draws (5 of 30 before the split by leading coefficients)."""

import random

import pytest
import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st

import groebner.equidimensional as E
from groebner.isolated import separate
from groebner.system import System

x, y, z, t = sympy.symbols("x y z t")


def intersection(I: list, J: list) -> list:
    """Generators of I n J, by elimination of t from t I + (1 - t) J (CLO 4.3, Theorem 11)."""
    G = sympy.groebner([t * f for f in I] + [(1 - t) * g for g in J], t, x, y, z, order="lex")
    return [g for g in G.exprs if not g.has(t)]


def union(curve: list, point: tuple[int, int, int]) -> list:
    """Generators of I(curve) n I(point)."""
    return intersection(curve, [x - point[0], y - point[1], z - point[2]])


def moved(polys: list, entries: list[int]) -> list:
    """The polynomials in the coordinates M (x, y, z), M the 3 x 3 matrix of `entries`."""
    u = sympy.Matrix(3, 3, entries) * sympy.Matrix([x, y, z])
    return [sympy.expand(f.subs({x: u[0], y: u[1], z: u[2]}, simultaneous=True)) for f in polys]


def vanish(polys: list, point: tuple[int, int, int]) -> bool:
    return all(f.subs({x: point[0], y: point[1], z: point[2]}) == 0 for f in polys)


def listed(sep) -> list[tuple[complex, ...]]:
    return [tuple(complex(v.real.mid(), v.imag.mid()) for v in p.values) for p in sep.points]


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.integers(-2, 2), min_size=9, max_size=9),
    st.tuples(st.integers(2, 5), st.integers(2, 5), st.integers(-5, 5)),
    st.booleans(),
)
# the quartic is four lines; here one lies in z = 0, the only h_U of one independent set: the rest meets it
@example([2, -2, -2, 0, -2, 0, 0, -2, -1], (5, 3, -4), False)
def test_a_point_off_a_curve_is_isolated(entries, point, cubic):
    if sympy.Matrix(3, 3, entries).det() == 0:
        return
    curve = moved([y - x**2, z - x**3] if cubic else [x**2 + y**2 - z**2 - 1, x * y - z], entries)
    sep = separate(System.from_sympy(union(curve, point), [x, y, z]), random.Random(1))
    if vanish(curve, point):
        assert listed(sep) == []
    else:
        assert len(listed(sep)) == 1 and not any(sep.undecided) and not sep.hidden
        assert max(abs(a - b) for a, b in zip(listed(sep)[0], point)) < 1e-9


@settings(max_examples=15, deadline=None)
@given(
    st.lists(st.integers(-2, 2), min_size=9, max_size=9),
    st.tuples(st.integers(2, 5), st.integers(2, 5), st.integers(-5, 5)),
)
def test_a_point_off_a_surface_and_a_curve_is_isolated(entries, point):
    """A quadric surface, a conic off it (a component of lower dimension, in no part of pure dimension 2) and a
    point off both: the point is the one isolated point, the conic's points are not listed."""
    if sympy.Matrix(3, 3, entries).det() == 0:
        return
    surface = moved([z - x * y], entries)
    conic = moved([z - 7, x**2 + y**2 - 3], entries)
    sep = separate(System.from_sympy(union(intersection(surface, conic), point), [x, y, z]), random.Random(1))
    if vanish(surface, point) or vanish(conic, point):
        assert listed(sep) == []
    else:
        assert len(listed(sep)) == 1 and not any(sep.undecided) and not sep.hidden
        assert max(abs(a - b) for a, b in zip(listed(sep)[0], point)) < 1e-9


def test_a_piece_not_split_within_its_limits_says_so(monkeypatch: pytest.MonkeyPatch):
    """Past the limits the piece is kept whole and the separation says it may hide isolated points: never taken
    as pure in silence."""
    monkeypatch.setattr(E, "ORDER_LIMITS", ((1, 1, 1),) * 3)
    curve = moved([y - x**2, z - x**3], [1, 1, 0, 0, 1, 1, 1, 0, 1])
    sep = separate(System.from_sympy(union(curve, (2, 3, 5)), [x, y, z]), random.Random(1))
    assert sep.hidden
    assert any(p.dimension > 0 and p.split is None for p in sep.families)


@settings(max_examples=10, deadline=None)
@given(
    st.lists(st.integers(-2, 2), min_size=9, max_size=9),
    st.tuples(st.integers(2, 5), st.integers(2, 5), st.integers(-5, 5)),
)
def test_fewer_generators_than_variables_only_without_isolated_points(entries, point):
    """Krull's certificate (E.fewer_generators) never holds for a curve and a point off it, whose ideal needs as
    many generators as variables; it holds for the curve's ideal with a redundant generator added."""
    if sympy.Matrix(3, 3, entries).det() == 0:
        return
    curve = moved([y - x**2, z - x**3], entries)
    if not vanish(curve, point):
        assert not E.fewer_generators(System.from_sympy(union(curve, point), [x, y, z]))
    padded = curve + [sympy.expand((x + 2 * y) * curve[0] - z * curve[1])]
    assert E.fewer_generators(System.from_sympy(padded, [x, y, z]))

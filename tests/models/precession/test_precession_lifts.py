"""The integers of lambda_1, lambda_2 (mechanics/precession/lifts.py): the lift from the multipliers, the sum from
the winding of det Z, and the Krein bound that makes det Z never vanish."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from mechanics.precession.hamiltonian import PrecessionParameters
from mechanics.precession.lambdas import _symplectic_pairs, circular_modes, floquet_modes
from mechanics.precession.lifts import difference_band, lifted_lambdas, winding
from mechanics.precession.monodromy import fundamental_solution
from mechanics.precession.stability import analyse_linear


def _fraction(x: float) -> float:
    """x mod 1 in [-1/2, 1/2)."""
    return x - np.floor(x + 0.5)


@given(
    lambda2=st.floats(-3.0, 3.0),
    gap=st.floats(0.001, 0.999),
    band=st.integers(-2, 5),
    swap=st.booleans(),
    noise=st.floats(-1e-6, 1e-6),
)
def test_lift_recovers_both_lambdas_from_fractions_sum_and_band(lambda2, gap, band, swap, noise):
    """Any lambda_1 > lambda_2 with lambda_1 - lambda_2 in (B, B + 1) comes back from its fractions, in either
    order, its sum (slightly off, as an integration gives it) and B; `first` names lambda_1's multiplier."""
    lambda1 = lambda2 + band + gap
    f = [_fraction(lambda1), _fraction(lambda2)]
    assume(abs(f[0] - f[1]) > 1e-9)
    if swap:
        f = f[::-1]
    lam, first = lifted_lambdas(np.array(f), lambda1 + lambda2 + noise, band)
    assert lam == pytest.approx([lambda1, lambda2], abs=1e-9)
    assert int(first) == (1 if swap else 0)


def test_lift_is_vectorised_and_nan_where_undefined():
    f = np.array([[0.0673, -0.1646], [-0.1646, 0.0673], [np.nan, 0.1]])
    lam, first = lifted_lambdas(f, np.array([2.9027, 2.9027, 1.0]), np.array([3, 3, 3]))
    assert lam[:2] == pytest.approx(np.array([[3.0673, -0.1646]] * 2))
    assert first.tolist() == [0, 1, 0] and np.isnan(lam[2]).all()


def test_band_is_the_floor_of_omega1_plus_omega2():
    assert difference_band([1.4, 2.9], [1.4, 0.5]).tolist() == [2.0, 3.0]


def test_winding_counts_turns_of_a_sampled_loop():
    nu = np.linspace(0, 2 * np.pi, 400)
    total, step = winding((2 + np.cos(3 * nu)) * np.exp(-2.25j * nu))
    assert total == pytest.approx(-2.25) and step == pytest.approx(2.25 * 2 * np.pi / 399)


def _z_matrix(alpha, e):
    """Z(nu): the +i parts z_m = y_m - i y_(2+m) of the two Krein-positive Floquet solutions, shape (t, 2, 2)."""
    p = PrecessionParameters(alpha, e)
    sol = fundamental_solution(p, samples=512)
    values, vectors = np.linalg.eig(sol.monodromy)
    U = np.stack([u for _, u in _symplectic_pairs(vectors, values)], axis=1)
    y = np.einsum("ij,tjk,kl->til", np.linalg.inv(circular_modes(p).N), sol.X, U)
    return y[:, :2, :] - 1j * y[:, 2:, :]


@settings(max_examples=15, deadline=None)
@given(alpha=st.floats(0.872, 1.999), e=st.floats(0.0, 0.93))
@example(alpha=1.5, e=0.8984375)
@example(alpha=1.50390625, e=0.8984375)
def test_z_has_singular_values_at_least_two_along_the_orbit(alpha, e):
    """Z^* Z = 4 I + W^* W on the stable set (the Krein form), so det Z never vanishes and its winding is an invariant."""
    assume(analyse_linear(PrecessionParameters(alpha, e), samples=8).first_approximation.stable)
    sigma = np.linalg.svd(_z_matrix(alpha, e), compute_uv=False)
    assert sigma.min() >= 2.0 * (1 - 1e-6)


def test_one_entry_of_z_loses_two_turns_where_det_z_keeps_its_winding():
    """The root of the old misreading at (1.5, 0.898): the entry of Z of lambda_1's solution that stays farthest from
    zero winds 1.067 times there (3.059 at alpha = 1.4975, the same region), while det Z winds lambda_1 + lambda_2."""
    e = 0.8984375
    for alpha, lost in ((1.4975, 0), (1.5, 2)):
        p = PrecessionParameters(alpha, e)
        modes = floquet_modes(fundamental_solution(p, samples=512), p)
        Z = _z_matrix(alpha, e)
        assert winding(np.linalg.det(Z))[0] == pytest.approx(sum(modes.lambdas), abs=1e-9)
        assert 3 < modes.lambdas[0] < 3.1
        values = np.linalg.eigvals(fundamental_solution(p, samples=8).monodromy)
        assert min(abs(_fraction(np.angle(v) / (2 * np.pi) - modes.lambdas[0])) for v in values) < 1e-9
        k1 = 0 if winding(Z[:, 0, 0])[0] > winding(Z[:, 0, 1])[0] else 1  # lambda_1's solution winds more
        steadiest = int(np.argmax(np.abs(Z[:, :, k1]).min(axis=0)))
        assert winding(Z[:, steadiest, k1])[0] == pytest.approx(modes.lambdas[0] - lost, abs=1e-9)

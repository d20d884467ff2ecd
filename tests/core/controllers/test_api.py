"""Facts about the adding-a-power-integrator law (8.26)–(8.27), (8.64)–(8.65)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.controllers.api import exponents, force, gain_roots, signed_power, virtual_law


def test_exponents_for_the_cart_pole_with_ell_1_are_seventeenths():
    q, S = exponents(4, 1)
    expected = [
        Fraction(17, 17),
        Fraction(15, 17),
        Fraction(13, 17),
        Fraction(11, 17),
        Fraction(9, 17),
    ]
    np.testing.assert_allclose(q, [float(f) for f in expected], rtol=1e-15)
    assert S == pytest.approx(15 / 17) == pytest.approx(q[1])


def test_exponents_for_ell_2_are_thirty_thirds():
    q, S = exponents(4, 2)
    np.testing.assert_allclose(q[1:], [31 / 33, 29 / 33, 27 / 33, 25 / 33])
    assert pytest.approx(31 / 33) == S


@pytest.mark.parametrize(("n", "ell"), [(2, 1), (3, 4), (4, 1), (6, 3)])
def test_every_exponent_is_a_ratio_of_odd_integers(n, ell):
    q, S = exponents(n, ell)
    for value in [*q, S]:
        ratio = Fraction(value).limit_denominator(10_000)
        assert ratio.numerator % 2 == 1 and ratio.denominator % 2 == 1


def test_signed_power_is_odd():
    assert signed_power(-8.0, 1 / 3) == pytest.approx(-2.0)
    assert signed_power(8.0, 1 / 3) == pytest.approx(2.0)
    assert signed_power(0.0, 0.5) == 0.0


def test_recursion_matches_the_errors_written_out_for_n_4():
    beta = np.array([0.9, 0.3, 3.0, 64.0])
    q, S = exponents(4, 2)
    z = np.array([0.4, -0.3, 0.2, -0.5])
    e1 = z[0] - 0.1
    e2 = signed_power(z[1], 1 / q[1]) - signed_power(-beta[0] * signed_power(e1, q[1]), 1 / q[1])
    e3 = signed_power(z[2], 1 / q[2]) - signed_power(-beta[1] * signed_power(e2, q[2]), 1 / q[2])
    e4 = signed_power(z[3], 1 / q[3]) - signed_power(-beta[2] * signed_power(e3, q[3]), 1 / q[3])
    sigma = signed_power(e4, 1 + S - q[3])
    g_hat = 0.7
    v_expected = -beta[3] * signed_power(e4, q[4]) - g_hat * np.sign(sigma)
    v, s = virtual_law(z, 0.1, beta[3], gain_roots(beta, q), q, S, g_hat)
    assert v == pytest.approx(v_expected, rel=1e-12)
    assert s == pytest.approx(sigma, rel=1e-12)


def test_at_the_origin_the_law_is_silent():
    q, S = exponents(4, 1)
    beta = np.array([1.0, 1.0, 1.0, 1.0])
    assert virtual_law(np.zeros(4), 0.0, 1.0, gain_roots(beta, q), q, S, 5.0) == (0.0, 0.0)


def test_force_takes_the_sign_of_the_input_gain():
    assert force(3.0, -0.2) == -3.0
    assert force(3.0, 0.2) == 3.0


def test_set_point_moves_the_cart_there():
    result = simulate({"preset": "scenario-1", "controller": {"x_ref": 0.5}})
    assert result.status == "converged"
    assert result.trajectory.x[-1] == pytest.approx(0.5, abs=1e-3)


def test_the_law_stabilises_an_ideal_chain_of_any_order_in_finite_time():
    # ż1 = z2, ż2 = z3, ż3 = v: the chain the recursion is designed for (n = 3, ℓ = 1), no
    # uncertainty, so Ĝ stays 0. Exponential decay spends the same time on every decade of
    # the state's size; finite-time decay spends geometrically less on each, so the sum —
    # the time to reach zero — is finite.
    q, S = exponents(3, 1)
    beta = np.array([1.0, 2.0, 4.0])
    roots = gain_roots(beta, q)
    z, ts = np.array([1.0, 0.0, 0.0]), 1e-3
    sizes = []
    for _ in range(60_000):
        v, _ = virtual_law(z, 0.0, beta[-1], roots, q, S, 0.0)
        z = z + ts * np.array([z[1], z[2], v])
        sizes.append(np.max(np.abs(z)))
    sizes = np.array(sizes)
    last_above = [np.nonzero(sizes > 10.0**-k)[0][-1] * ts for k in range(1, 9)]
    decade_times = np.diff(last_above)
    assert np.all(decade_times[1:] < 0.8 * decade_times[:-1]), decade_times
    assert sizes[-1] < 1e-10

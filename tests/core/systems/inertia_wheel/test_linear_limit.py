"""Facts about the inertia-wheel pendulum's linear limit and its gain check."""

from __future__ import annotations

import numpy as np
import pytest

from cartpole_ftc.analysis.gains import central_jacobian, check, ordered, report
from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve
from cartpole_ftc.systems.inertia_wheel.linear_limit import (
    characteristic_polynomial,
    closed_loop_rates,
)
from cartpole_ftc.systems.inertia_wheel.presets import WHEEL_BETA
from cartpole_ftc.systems.inertia_wheel.schema import (
    KIT_MASS_MOMENT,
    KIT_PENDULUM_INERTIA,
    KIT_WHEEL_INERTIA,
)

KIT = (KIT_PENDULUM_INERTIA, KIT_WHEEL_INERTIA, KIT_MASS_MOMENT, 9.81)


def numerical_roots(beta, plant, model) -> np.ndarray:
    rates = lambda s: closed_loop_rates(s, beta, plant, model)  # noqa: E731
    return ordered(np.linalg.eigvals(central_jacobian(rates, np.zeros(4), np.full(4, 1e-6))))


@pytest.mark.parametrize(
    "scale",
    [(1.0, 1.0, 1.0), (1.2, 0.8, 1.0), (0.8, 1.2, 1.1), (1.3, 1.3, 0.7)],
)
@pytest.mark.parametrize("beta", [WHEEL_BETA, [0.5, 0.3, 12.0, 8.0], [13.0, 12.0, 11.0, 20.0]])
def test_the_closed_form_roots_are_the_jacobians_eigenvalues(beta, scale):
    plant = (KIT[0] * scale[0], KIT[1] * scale[1], KIT[2] * scale[2], KIT[3])
    exact = ordered(np.roots(characteristic_polynomial(beta, plant, KIT)))
    numeric = numerical_roots(beta, plant, KIT)
    np.testing.assert_allclose(exact, numeric, rtol=1e-6, atol=1e-6)


def test_with_the_model_equal_to_the_plant_it_is_the_cart_poles_form():
    k1, k2, k3, k4 = 0.9868 * 1.077 * 11.77 * 11.63, 1.077 * 11.77 * 11.63, 11.77 * 11.63, 11.63
    a = KIT_MASS_MOMENT * 9.81 / KIT_PENDULUM_INERTIA
    expected = [1.0, k4, k3 - a, k2, k1]
    np.testing.assert_allclose(characteristic_polynomial(WHEEL_BETA, KIT, KIT), expected)


def test_the_presets_gains_have_the_roots_their_comment_gives():
    roots = ordered(np.roots(characteristic_polynomial(WHEEL_BETA, KIT, KIT)))
    np.testing.assert_allclose(roots, [-3.14, -2.90, -2.80 + 2.86j, -2.80 - 2.86j], atol=0.005)


def test_the_gain_check_takes_a_wheel_request_and_names_its_probe_states():
    result = check(resolve({"preset": "wheel-catch"}))
    assert result.linear_limit.stable and result.linear_limit.jacobian_deviation < 1e-8
    assert result.true_plant_linear_limit is None and result.probe.converged
    assert "inertia-wheel pendulum is not the ideal chain" in result.ideal_chain.meaning
    assert "from theta = 0, theta_dot = 0, phi = 0.01, phi_dot = 0: converged" in report(result)
    perturbed = [r.initial_state for r in result.probe.runs]
    assert [s.phi for s in perturbed] == [0.0, 0.0, 0.01, 0.0]


def test_the_mismatched_wheels_check_has_a_true_plant_part_and_its_probe_does_not_settle():
    result = check(resolve({"preset": "wheel-mismatch"}))
    true = result.true_plant_linear_limit
    assert true is not None and true.stable and true.jacobian_deviation < 1e-8
    assert not result.probe.converged  # the wobble of the wheel stays above the band
    assert "as the gain check's probe finds" in PRESETS["wheel-mismatch"].description

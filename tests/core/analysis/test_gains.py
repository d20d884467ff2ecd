"""Facts about the gain check: the ideal chain, the cart–pole's linear limit, the probe."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from cartpole_ftc.analysis import gains
from cartpole_ftc.analysis.gains import (
    LoopPlant,
    characteristic_polynomial,
    check,
    deviation,
    ideal_chain,
    jacobian,
    linear_limit,
    loop_plant,
    ordered,
    probe,
    verdict,
)
from cartpole_ftc.executors import LocalExecutor
from cartpole_ftc.plant import accelerations
from cartpole_ftc.presets import PAPER_BETA
from cartpole_ftc.results import resolve
from cartpole_ftc.rig.actuator import DC_MOTOR
from cartpole_ftc.schema import DEFAULT_BETA

CHAPTER_PLANT = (2.0, 1.0, 0.5, 9.81)


def roots(beta, plant=CHAPTER_PLANT, l_hat=0.5):
    return ordered(np.roots(characteristic_polynomial(beta, plant, l_hat)))


def test_the_printed_gains_are_unstable_with_11_87_plus_minus_25_99j():
    found = roots(PAPER_BETA)
    assert (found[-2].real, found[-2].imag) == pytest.approx((11.87, 25.99), abs=0.005)
    assert found[-1] == found[-2].conjugate()
    assert found.real[:2] == pytest.approx([-29.97, -13.77], abs=0.005)


def test_the_default_gains_are_stable_with_a_slow_lightly_damped_pair():
    found = roots(DEFAULT_BETA)
    assert found == pytest.approx([-96.06, -0.695, -0.12 + 1.634j, -0.12 - 1.634j], abs=0.005)


def test_the_closed_form_is_method_md_polynomial_when_the_model_is_the_plant():
    b1, b2, b3, b4 = beta = (0.7, 0.3, 2.0, 50.0)
    M, m, l, g = plant = (1.5, 0.4, 0.8, 9.81)
    expected = [
        1,
        b4 / (M * l),
        (b3 * b4 - (M + m) * g) / (M * l),
        g * b2 * b3 * b4 / (M * l),
        g * b1 * b2 * b3 * b4 / (M * l),
    ]
    assert characteristic_polynomial(beta, plant, l) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("seed", range(12))
def test_the_jacobian_of_the_closed_loop_agrees_with_the_closed_form(seed):
    rng = np.random.default_rng(seed)
    beta = np.exp(rng.uniform(np.log(0.1), np.log(100.0), 4))
    plant = (*rng.uniform([0.5, 0.1, 0.2], [5.0, 3.0, 2.0]), rng.uniform(1.0, 20.0))
    l_hat = plant[2] * rng.uniform(0.7, 1.3)  # the law's l̂ differs from the plant's l
    x_ref = rng.uniform(-5.0, 5.0)
    numeric = ordered(np.linalg.eigvals(jacobian(beta, plant, l_hat, x_ref)))
    exact = roots(beta, plant, l_hat)
    assert deviation(exact, numeric) < 1e-6
    assert np.poly(jacobian(beta, plant, l_hat, x_ref)) == pytest.approx(
        characteristic_polynomial(beta, plant, l_hat), rel=1e-6, abs=1e-6
    )


def test_the_ideal_chain_test_names_the_printed_gains_failing_condition():
    chain = ideal_chain(PAPER_BETA)
    assert not chain.stable
    failing = [c for c in chain.conditions if not c.holds]
    assert [(c.condition, c.left, c.right) for c in failing] == [
        ("β3(β4 − β2) > β4β1", 88.0, 260.0)
    ]


def test_gains_that_pass_the_ideal_chain_can_fail_the_cart_poles_linear_limit():
    result = check(resolve({"preset": "hand-tuned", "controller": {"beta": [1, 1, 3, 20]}}))
    assert result.ideal_chain.stable
    assert not result.linear_limit.stable
    assert result.linear_limit.slowest_mode.eigenvalue == pytest.approx((0.448, 5.37), abs=0.005)
    assert result.verdict == "linear limit: unstable, 0.45 ± 5.37j"


def test_a_linear_limit_unstable_gain_set_still_holds_the_set_point_at_ell_1_not_at_5():
    request = {"preset": "hand-tuned", "controller": {"beta": [1, 1, 3, 20], "ell": 1}}
    assert probe(resolve(request)).converged
    request["controller"]["ell"] = 5
    at_five = probe(resolve(request))
    assert not at_five.converged
    assert {r.status for r in at_five.runs} == {"diverged"}


def test_the_default_check_reads_stable_with_a_time_constant_of_8_3_s():
    result = check(resolve({"preset": "hand-tuned"}))
    assert result.verdict == "linear limit: stable, slowest mode −0.12 ± 1.63j (τ = 8.3 s)"
    slowest = result.linear_limit.slowest_mode
    assert slowest.time_constant == pytest.approx(1 / 0.12048, rel=1e-4)
    assert slowest.damping == pytest.approx(0.12048 / abs(-0.12048 + 1.63376j), rel=1e-4)
    assert result.linear_limit.jacobian_deviation < 1e-6
    assert result.true_plant_linear_limit is None
    assert result.probe.converged and len(result.probe.runs) == 4


def test_the_printed_gains_verdict_and_probe_say_unstable():
    result = check(resolve({"preset": "paper-gains"}))
    assert result.verdict == "linear limit: unstable, 11.87 ± 25.99j"
    assert not result.probe.converged


def test_a_model_unlike_the_plant_gets_a_second_linear_limit_for_the_true_plant():
    following = resolve({"preset": "hand-tuned", "plant": {"pole_length": 0.6}})
    assert check(following).true_plant_linear_limit is None  # model null: it is the plant
    model = {"cart_mass": 2.0, "pole_mass": 1.0, "pole_length": 0.5}
    mismatched = resolve({"preset": "hand-tuned", "plant": {"pole_length": 0.6}, "model": model})
    result = check(mismatched)
    true = result.true_plant_linear_limit
    assert true is not None and true.stable
    expected = roots(DEFAULT_BETA, (2.0, 1.0, 0.6, 9.81), l_hat=0.5)
    assert np.array([complex(*e) for e in true.eigenvalues]) == pytest.approx(expected)
    assert true.jacobian_deviation < 1e-6
    nominal = np.array([complex(*e) for e in result.linear_limit.eigenvalues])
    assert nominal == pytest.approx(roots(DEFAULT_BETA))
    assert "; true plant: stable, slowest mode" in result.verdict


def test_the_probe_runs_the_same_through_an_executor():
    request = resolve({"preset": "hand-tuned", "controller": {"beta": [1, 1, 3, 20]}})
    executor = LocalExecutor(2)
    try:
        assert probe(request, executor) == probe(request)
    finally:
        executor.close()


def test_the_probe_starts_near_the_set_point_without_the_disturbance():
    request = resolve({"preset": "scenario-2", "controller": {"x_ref": 2.0}})
    runs = probe(request).runs
    assert [r.initial_state.x for r in runs] == pytest.approx([2.01, 2.0, 2.0, 2.0])
    assert [r.initial_state.theta for r in runs] == pytest.approx([0, 0, 0.01, 0])


def test_the_check_refuses_a_controller_that_is_not_the_api_law():
    with pytest.raises(ValidationError) as raised:
        check(resolve({"preset": "lqr-baseline"}))
    assert raised.value.errors()[0]["loc"] == ("controller", "kind")


def test_a_real_slowest_root_has_damping_one_and_no_imaginary_part_in_the_verdict():
    limit = linear_limit(resolve({"controller": {"beta": [0.1, 1, 20, 100]}}), "nominal model")
    assert limit.stable
    assert limit.slowest_mode.damping == 1.0
    assert verdict(limit) == "linear limit: stable, slowest mode −0.10 (τ = 9.9 s)"


def random_rig_plant(rng):
    """A plant with a pole of its own inertia, cart friction (viscous and Coulomb) and pivot
    friction, as a LoopPlant."""
    M, m, l = rng.uniform([0.5, 0.1, 0.2], [5.0, 3.0, 2.0])
    J = m * l * l * rng.uniform(0.0, 1.0)
    b, F_c, c = rng.uniform([0.0, 0.0, 0.0], [10.0, 0.2, 0.5])
    return LoopPlant(M, m, l, rng.uniform(1.0, 20.0), J, b, F_c, c)


@pytest.mark.parametrize("seed", range(12))
def test_with_inertia_and_friction_the_jacobian_agrees_with_the_closed_form(seed):
    rng = np.random.default_rng(seed)
    beta = np.exp(rng.uniform(np.log(0.1), np.log(100.0), 4))
    plant = random_rig_plant(rng)
    l_hat = plant.l * rng.uniform(0.7, 1.3)
    x_ref = rng.uniform(-5.0, 5.0)
    found = jacobian(beta, plant, l_hat, x_ref)
    assert np.poly(found) == pytest.approx(
        characteristic_polynomial(beta, plant, l_hat), rel=1e-6, abs=1e-6
    )
    assert deviation(roots(beta, plant, l_hat), ordered(np.linalg.eigvals(found))) < 1e-6


@pytest.mark.parametrize("seed", range(6))
def test_a_dc_motor_whose_amplifier_measures_the_true_velocity_cancels_its_back_emf(seed):
    rng = np.random.default_rng(100 + seed)
    beta = np.exp(rng.uniform(np.log(0.1), np.log(100.0), 4))
    plant = random_rig_plant(rng)
    motor = (DC_MOTOR, np.array([1e3, rng.uniform(0.5, 3.0), rng.uniform(1.0, 20.0)]))
    with_motor = jacobian(beta, plant, plant.l, 0.0, motor)
    assert with_motor == pytest.approx(jacobian(beta, plant, plant.l, 0.0), abs=1e-6)
    assert np.poly(with_motor) == pytest.approx(
        characteristic_polynomial(beta, plant, plant.l), rel=1e-6, abs=1e-6
    )


def test_cart_friction_beyond_the_law_s_velocity_gain_makes_the_loop_unstable():
    beta = (0.7, 0.3, 2.0, 50.0)
    k2 = beta[1] * beta[2] * beta[3]  # the law's gain on z2, N·s/m
    for b, stable in ((0.0, True), (k2, False), (1.2 * k2, False)):
        plant = LoopPlant(1.5, 0.4, 0.8, 9.81, J=0.02, b=b)
        coefficients = characteristic_polynomial(beta, plant, 0.8)
        assert coefficients[3] == pytest.approx(
            (k2 - b) * 0.4 * 9.81 * 0.8 / (1.5 * 0.4 * 0.64 + 1.9 * 0.02)
        )
        numeric = np.linalg.eigvals(jacobian(beta, plant, 0.8, 0.0))
        assert bool(np.all(roots(beta, plant, 0.8).real < -1e-9)) == stable
        assert bool(np.all(numeric.real < -1e-6)) == stable


def test_the_ip02_check_is_of_its_true_plant_with_inertia_friction_and_motor():
    request = resolve({"preset": "ip02"})
    result = check(request)
    true = result.true_plant_linear_limit
    assert true is not None and true.jacobian_deviation < 1e-6
    ip02 = LoopPlant(1.0731, 0.230, 0.3302, 9.81, J=7.88e-3, b=5.4, F_c=0.0, c=0.0024)
    assert loop_plant(request, "true plant") == ip02
    frictionless = characteristic_polynomial(
        request.controller.beta, loop_plant(request, "true plant")[:4], 0.3302
    )
    assert not np.allclose(true.coefficients, frictionless)  # the friction and J count
    assert result.verdict.startswith("linear limit: ") and "; true plant: " in result.verdict


@pytest.mark.parametrize("l_hat", [0.4, 0.5, 0.65])
def test_the_z3_coefficient_of_z2_dot_is_the_docstrings_a_against_a_numerical_derivative(l_hat):
    """ż2 = a·z3 + b(l − l̂)·u near upright, a = g(l̂(M+m) − l m)/(M l): g only if l̂ = l."""
    M, m, l, g = CHAPTER_PLANT

    def z2_dot(theta: float, u: float) -> float:
        """d/dt of z2 = ẋ + l̂·θ̇·sec θ (8.73) at rest with the pole at θ, along the plant."""
        x_ddot, theta_ddot = accelerations(theta, 0.0, u, M, m, l, g)
        return x_ddot + l_hat * theta_ddot / np.cos(theta)  # θ̇ = 0: no θ̇² term

    step = 1e-6
    a = (z2_dot(step, 0.0) - z2_dot(-step, 0.0)) / (2 * step)
    assert a == pytest.approx(g * (l_hat * (M + m) - l * m) / (M * l), rel=1e-6)
    assert (a == pytest.approx(g, rel=1e-6)) == (l_hat == l)
    force_gain = (z2_dot(0.0, step) - z2_dot(0.0, -step)) / (2 * step)
    assert force_gain == pytest.approx((l - l_hat) / (M * l), abs=1e-6)
    assert "a_z = g(l̂(M+m) − l m)/(M l), which is g only when l̂ = l" in " ".join(
        gains.__doc__.split()
    )

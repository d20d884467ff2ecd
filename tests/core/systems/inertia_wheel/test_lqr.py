"""Facts about the inertia-wheel pendulum's LQR baseline."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.linalg import LinAlgError

from cartpole_ftc.systems.inertia_wheel.lqr import linearise, lqr_gain
from cartpole_ftc.systems.inertia_wheel.presets import WHEEL_LQR
from cartpole_ftc.systems.inertia_wheel.schema import (
    KIT_MASS_MOMENT,
    KIT_PENDULUM_INERTIA,
    KIT_WHEEL_INERTIA,
)

KIT = (KIT_PENDULUM_INERTIA, KIT_WHEEL_INERTIA, KIT_MASS_MOMENT, 9.81)


def test_the_linearisation_is_the_plants_upright_one():
    J_p, I_w, mbar, g = KIT
    A, B = linearise(*KIT)
    a = mbar * g / J_p
    expected_A = np.array([[0, 1, 0, 0], [a, 0, 0, 0], [0, 0, 0, 1], [-a, 0, 0, 0]])
    expected_B = np.array([[0], [-1 / J_p], [0], [1 / I_w + 1 / J_p]])
    np.testing.assert_allclose(A, expected_A, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(B, expected_B, rtol=1e-8)


def test_the_gain_is_python_controls_lqr_and_stabilises_the_model():
    import control  # here, not at collection: it takes seconds to import

    q, r = WHEEL_LQR["q"], WHEEL_LQR["r"]
    gain = lqr_gain(*KIT, q, r)
    A, B = linearise(*KIT)
    K, _, poles = control.lqr(A, B, np.diag(q), np.array([[r]]))
    np.testing.assert_allclose(gain, np.ravel(K), rtol=1e-6)
    assert np.all(np.real(poles) < 0)


def test_without_a_weight_on_phi_there_is_no_stabilising_gain():
    with pytest.raises(LinAlgError):
        lqr_gain(*KIT, [1.0, 1.0, 0.0, 0.0], 1.0)

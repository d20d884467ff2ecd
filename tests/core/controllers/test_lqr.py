"""Facts about the LQR baseline."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.linalg import LinAlgError

from cartpole_ftc import simulate
from cartpole_ftc.controllers.lqr import linearise, lqr_gain

M, m, l, g = 2.0, 1.0, 0.5, 9.81


def test_linearisation_matches_the_textbook_matrices():
    A, B = linearise(M, m, l, g)
    expected_A = np.array(
        [[0, 1, 0, 0], [0, 0, -m * g / M, 0], [0, 0, 0, 1], [0, 0, (M + m) * g / (M * l), 0]]
    )
    np.testing.assert_allclose(A, expected_A, atol=1e-8)
    np.testing.assert_allclose(B.ravel(), [0, 1 / M, 0, -1 / (M * l)], atol=1e-8)


def test_gain_agrees_with_python_control_and_is_stabilising():
    import control  # here, not at collection: it takes seconds to import

    q, r = [1.0, 1.0, 10.0, 1.0], 0.01
    A, B = linearise(M, m, l, g)
    K_reference, _, _ = control.lqr(A, B, np.diag(q), r)
    K = lqr_gain(M, m, l, g, q, r)
    np.testing.assert_allclose(K, np.ravel(K_reference), rtol=1e-8)
    assert np.all(np.linalg.eigvals(A - B @ K[None, :]).real < 0)


def test_a_model_that_cannot_be_stabilised_has_no_gain():
    # Without gravity the pole's angle and the cart's position move together (θ̈ = −ẍ/l):
    # two modes stay at 0 whatever the force, and no gain stabilises the model.
    with pytest.raises(LinAlgError, match="no LQR gain stabilises this model"):
        lqr_gain(M, m, l, 0.0, [1.0, 1.0, 10.0, 1.0], 0.01)


def test_lqr_settles_from_a_small_tilt_and_fails_from_a_large_one():
    assert simulate({"preset": "lqr-baseline", "initial_state": {"theta": 0.3}}).status == (
        "converged"
    )
    assert simulate({"preset": "lqr-baseline", "initial_state": {"theta": 1.4}}).status == (
        "diverged"
    )

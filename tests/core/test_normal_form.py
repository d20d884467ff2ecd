"""Facts about the change of coordinates (8.73)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.normal_form import from_normal_form, to_normal_form


@pytest.mark.parametrize(
    "state", [(1.0, 0.0, math.pi / 3, 0.0), (-2.0, 0.7, -1.2, 3.0), (0.0, 0.0, 0.0, 0.0)]
)
def test_inverse_recovers_the_state(state):
    z = to_normal_form(*state, 0.5)
    np.testing.assert_allclose(from_normal_form(*z, 0.5), state, atol=1e-12)


def test_chapter_initial_state():
    z1, z2, z3, z4 = to_normal_form(1.0, 0.0, math.pi / 3, 0.0, 0.5)
    assert z1 == pytest.approx(1.0 + 0.5 * math.log(2.0 + math.sqrt(3.0)))
    assert (z2, z3, z4) == (0.0, math.pi / 3, 0.0)


def test_undefined_outside_the_domain():
    assert all(math.isnan(v) for v in to_normal_form(0.0, 0.0, math.pi / 2 + 0.1, 0.0, 0.5))


def test_z1_dot_equals_z2_and_z3_dot_equals_z4_along_a_closed_loop_run():
    # The nominal l differs from the plant's: the identity is kinematic and holds for the l
    # used in the transform, whatever the plant. LQR keeps the force smooth, so central
    # differences are accurate (the api law's sign(σ) term makes the force chatter).
    result = simulate(
        {
            "preset": "lqr-baseline",
            "plant": {"pole_length": 0.6, "cart_mass": 2.3},
            "model": {"pole_length": 0.5, "cart_mass": 2.0, "pole_mass": 1.0},
            "initial_state": {"x": 1.0, "theta": 0.6},
            "duration": 3.0,
            "control_period": 1e-4,
            "output_period": 1e-4,
        }
    )
    assert result.status != "diverged"
    tr = result.trajectory
    t, z1, z2, z3, z4 = (np.array(c, dtype=float) for c in (tr.t, tr.z1, tr.z2, tr.z3, tr.z4))
    # Central differences on 0.1 ms samples; their error is O(h²), about 1e-7 relative.
    z1_dot = (z1[2:] - z1[:-2]) / (t[2:] - t[:-2])
    z3_dot = (z3[2:] - z3[:-2]) / (t[2:] - t[:-2])
    assert np.max(np.abs(z1_dot - z2[1:-1])) < 1e-5 * np.max(np.abs(z2))
    assert np.max(np.abs(z3_dot - z4[1:-1])) < 1e-5 * np.max(np.abs(z4))


def test_z_columns_are_null_where_the_pole_is_below_horizontal():
    result = simulate(
        {"controller": {"kind": "none"}, "initial_state": {"theta": 2.5}, "duration": 1.0}
    )
    assert result.trajectory.z1[0] is None
    assert "NaN" not in result.model_dump_json()

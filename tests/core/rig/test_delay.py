"""Facts about the delay line between the controller and the actuator."""

from __future__ import annotations

import pytest

from cartpole_ftc.rig.delay import delay_line, delayed


@pytest.mark.parametrize("periods", [0, 1, 3])
def test_a_command_is_applied_d_periods_later_and_nothing_before(periods):
    line = delay_line(periods)
    commands = [float(k + 1) for k in range(10)]
    applied = [delayed(line, k, value) for k, value in enumerate(commands)]
    assert applied == [0.0] * periods + commands[: len(commands) - periods]

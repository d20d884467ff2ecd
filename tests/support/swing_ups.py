"""Swing-up requests that the tests of its statuses share: the IP02 swing-up from exactly
hanging, at rest (never caught) or pushed, caught by weak gains (lost) or by the balance
lab's. They swing with a fixed target, so that a push gives the same swing whatever the
preset's own swing law becomes."""

from __future__ import annotations

import math
from typing import Any

from cartpole_ftc.presets import IP02_BETA

# The IP02's swing law as it was with a fixed target, E_0 = 0.1 J through the nominal model:
# on the stiffer corners of ±20 % on m and l it never brings the pole to the catch.
FIXED_TARGET_SWING = {
    "energy_gain": 50.0,
    "energy_margin": 0.1,
    "energy_step": 0.0,
    "accel_limit": 6.0,
    "cart_gain": 6.0,
    "cart_damping": 3.0,
}
# Catch gains β too weak for the IP02's pole: it is caught and lost again.
WEAK_CATCH = [0.1, 0.1, 0.1, 1.0]


def hanging(theta_dot: float, duration: float = 15.0, **catch: Any) -> dict[str, Any]:
    """``ip02-swing-up`` from x0 = 0, θ0 = π exactly with θ̇0 = ``theta_dot`` (rad/s), for
    ``duration`` s, swinging with :data:`FIXED_TARGET_SWING`, caught by the ip02 preset's
    gains, its catch's fields changed by ``catch``."""
    return {
        "preset": "ip02-swing-up",
        "duration": duration,
        "initial_state": {"x": 0.0, "theta": math.pi, "theta_dot": theta_dot},
        "controller": {"swing": FIXED_TARGET_SWING, "catch": {"beta": IP02_BETA, **catch}},
    }

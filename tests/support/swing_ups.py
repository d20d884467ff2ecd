"""Swing-up requests that the tests of its statuses share: the IP02 swing-up from exactly
hanging, at rest (never caught) or pushed, caught by weak gains (lost) or by the preset's."""

from __future__ import annotations

import math
from typing import Any

# Catch gains β too weak for the IP02's pole: it is caught and lost again.
WEAK_CATCH = [0.1, 0.1, 0.1, 1.0]


def hanging(theta_dot: float, duration: float = 15.0, **catch: Any) -> dict[str, Any]:
    """``ip02-swing-up`` from x0 = 0, θ0 = π exactly with θ̇0 = ``theta_dot`` (rad/s), for
    ``duration`` s, its catch's fields changed by ``catch``."""
    return {
        "preset": "ip02-swing-up",
        "duration": duration,
        "initial_state": {"x": 0.0, "theta": math.pi, "theta_dot": theta_dot},
        "controller": {"catch": catch},
    }

"""What turns the controller's force into the force the cart gets.

| kind     | command (held over the period)                | force on the cart, N        |
|----------|-----------------------------------------------|-----------------------------|
| IDEAL    | F, the controller's force (N)                 | F                           |
| FORCE    | F clipped to ±limit (N)                       | F                           |
| DC_MOTOR | V = (F + k_e·ẋ_m)/k_f clipped to ±V_max (V)   | k_f·V − k_e·ẋ (true ẋ)      |

k_f is the motor's force per volt at stall (N/V), k_e its back-EMF damping (N·s/m); the
amplifier uses the *measured* velocity ẋ_m, the motor brakes with the true one at every
instant. With the IP02's numbers (Quanser): k_f = η_g K_g K_t/(R_m r) ≈ 1.72 N/V and
k_e = η_g K_g² K_t K_m/(R_m r²) ≈ 7.7 N·s/m. ``params`` = [limit (N or V), k_f, k_e].
"""

from __future__ import annotations

import numpy as np
from numba import njit

IDEAL, FORCE, DC_MOTOR = 0, 1, 2
NO_PARAMS = np.zeros(3)


@njit(cache=True, nogil=True)
def command(force: float, x_dot_measured: float, kind: int, params: np.ndarray):
    """(command, at the limit): what the amplifier holds over the period (N, or V for
    DC_MOTOR) for the controller's force (N), and whether it is at its limit (clipped)."""
    if kind == IDEAL:
        return force, False
    wanted = force if kind == FORCE else (force + params[2] * x_dot_measured) / params[1]
    return min(max(wanted, -params[0]), params[0]), abs(wanted) >= params[0]


@njit(cache=True, nogil=True)
def drive(command: float, kind: int, params: np.ndarray):
    """(force N, damping N·s/m): the cart gets force − damping·ẋ while ``command`` is held."""
    if kind == DC_MOTOR:
        return params[1] * command, params[2]
    return command, 0.0

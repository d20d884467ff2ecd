"""Classical RK4 over one control period with the input held (zero-order hold), made for
any system whose right-hand side is a compiled ``rates(s, t, step, u, damping, plant,
disturbance)`` of a 4-tuple state.

The step is made by a factory that closes over ``rates``: numba then calls it as a plain
compiled function and caches each system's step on disk (passed as an argument instead, a
function becomes a pointer that numba cannot cache).
"""

from __future__ import annotations

from numba import njit


def rk4_step_of(rates):
    """The compiled RK4 step ``step(s, t, k, u, plant, ts, disturbance, damping)`` of
    ``rates`` over [t, t + ts], u held, for control period number k."""

    @njit(cache=True, nogil=True)
    def rk4_step(s, t, step, u, plant, ts, disturbance, damping):
        h = 0.5 * ts
        k1 = rates(s, t, step, u, damping, plant, disturbance)
        s2 = (s[0] + h * k1[0], s[1] + h * k1[1], s[2] + h * k1[2], s[3] + h * k1[3])
        k2 = rates(s2, t + h, step, u, damping, plant, disturbance)
        s3 = (s[0] + h * k2[0], s[1] + h * k2[1], s[2] + h * k2[2], s[3] + h * k2[3])
        k3 = rates(s3, t + h, step, u, damping, plant, disturbance)
        s4 = (s[0] + ts * k3[0], s[1] + ts * k3[1], s[2] + ts * k3[2], s[3] + ts * k3[3])
        k4 = rates(s4, t + ts, step, u, damping, plant, disturbance)
        w = ts / 6.0
        return (
            s[0] + w * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            s[1] + w * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
            s[2] + w * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
            s[3] + w * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]),
        )

    return rk4_step

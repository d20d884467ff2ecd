"""The inertia-wheel pendulum's sampled-data closed loop, as :mod:`cartpole_ftc.simulator`'s
for the cart–pole: the controller at every control period, the plant by RK4 in between.

At t_k = k·Ts the controller reads the true state, computes its torque, which is clipped to
the least of ``controller.u_max`` and the rig's ``torque_limit`` (N·m) and held over
[t_k, t_k + Ts); the disturbance and the kicks are torques added to the motor's (the input
channel, as the cart–pole's act on the cart's force). Ĝ advances by Ts·γ·|σ_k| after each
period. The api law is the chapter's recursion (:mod:`cartpole_ftc.controllers.api`) on the
normal form of :mod:`~cartpole_ftc.systems.inertia_wheel.normal_form`, its torque
τ = sign(b4)·v; the LQR's is −K s on s = (θ, θ̇, φ, φ̇).

The run stops as *diverged* when the state grows without bound or |θ| reaches θ_max under
the api law, as *tripped* when |φ̇| passes the rig's ``wheel_speed_limit``. Its error is
e_k = max(|θ|, w·|φ̇|), w = ``WHEEL_SPEED_WEIGHT`` (0.01 s): settled means the pendulum
upright *and* the wheel at rest. The metrics that the cart–pole keeps of x keep the wheel's
speed here: ``max_cart_excursion`` is max |φ̇| (rad/s), ``iae_x`` ∫|φ̇| dt (rad), the steady
RMS "x" that of φ̇; the force's are the torque's (N·m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from cartpole_ftc.controllers.api import exponents, force, gain_roots, virtual_law
from cartpole_ftc.disturbances import disturbance_force, held_kick_force, loop_inputs
from cartpole_ftc.integrator import rk4_step_of
from cartpole_ftc.schema import WheelRequest
from cartpole_ftc.simulator import (
    _LEVELS,
    BLEW_UP,
    CONTROLLERS,
    EXCURSION,
    G_HAT,
    JUMPS,
    JUMPS2,
    LEFT_DOMAIN,
    N_METRICS,
    QUIET_FACTOR,
    QUIET_HOLD,
    RUNNING,
    TRIPPED_TRACK,
    U_MAX,
    U_MIN,
    Run,
    _bounded,
    _period,
    _steady,
    finished,
    quiet_from,
)
from cartpole_ftc.systems.inertia_wheel.lqr import lqr_gain
from cartpole_ftc.systems.inertia_wheel.normal_form import input_gain, to_normal_form
from cartpole_ftc.systems.inertia_wheel.plant import rates
from cartpole_ftc.systems.inertia_wheel.schema import COLUMNS, WHEEL_SPEED_WEIGHT, WheelPlant

TRIPPED_WHEEL = TRIPPED_TRACK  # the wheel's speed limit is its rig's one stop


@dataclass(frozen=True)
class WheelRun(Run):
    """A run of the inertia-wheel pendulum: :class:`~cartpole_ftc.simulator.Run` with its
    columns and its reasons; ``limits`` are [wheel-speed limit rad/s, torque limit N·m]."""

    @property
    def columns(self) -> tuple[str, ...]:
        """t, θ, θ̇, φ, φ̇, z1 … z4, u (N·m), Ĝ, u_min, u_max."""
        return COLUMNS

    excursion_column = "phi_dot"  # max_cart_excursion is the wheel's peak speed, rad/s

    def errors(self, x_ref: float = 0.0) -> np.ndarray:
        """The error max(|θ|, w·|φ̇|) at each sample, rad (``x_ref`` is the cart's: unused)."""
        theta, phi_dot = self.samples[:, 1], self.samples[:, 4]
        return np.maximum(np.abs(theta), WHEEL_SPEED_WEIGHT * np.abs(phi_dot))

    @property
    def reason(self) -> str | None:
        """Why the run stopped early, in words."""
        if self.stop == TRIPPED_WHEEL:
            return (
                f"the wheel passed the rig's wheel_speed_limit ({self.limits[0]:g} rad/s), "
                f"|φ̇| = {abs(self.stop_x):.4g} rad/s, at t = {self.stop_time:.4g} s"
            )
        return super().reason


def plant_parameters(plant: WheelPlant) -> np.ndarray:
    """[J_p kg·m², I_w kg·m², m̄ kg·m, g m/s²] of a wheel plant, as the compiled rates take it."""
    return np.array([plant.pendulum_inertia, plant.wheel_inertia, plant.mass_moment, plant.gravity])


def model_parameters(request: WheelRequest) -> tuple[float, float, float, float]:
    """(J_p, I_w, m̄, g) the controller believes: its nominal model with the plant's g."""
    model = request.nominal
    return (
        float(model.pendulum_inertia),
        float(model.wheel_inertia),
        float(model.mass_moment),
        float(request.plant.gravity),
    )


def run(
    request: WheelRequest, tolerance: float | None = None, stop_when_settled: bool = False
) -> WheelRun:
    """Simulate a validated inertia-wheel request (see :func:`cartpole_ftc.simulator.run`)."""
    tolerance = request.settling_tolerance if tolerance is None else tolerance
    ctrl = request.controller
    q, S = exponents(len(ctrl.beta), ctrl.ell)
    beta = np.asarray(ctrl.beta, dtype=np.float64)
    steps = request.control_steps
    limits = _limits(request)
    s0 = request.initial_state
    samples = np.empty((steps // request.steps_per_output + 2, len(COLUMNS)))
    last_above = np.full(_LEVELS.shape[0], -1, dtype=np.int64)
    loop = _closed_loop(
        np.array([s0.theta, s0.theta_dot, s0.phi, s0.phi_dot], dtype=np.float64),
        plant_parameters(request.plant),
        model_parameters(request),
        CONTROLLERS[ctrl.kind],
        (beta[-1], gain_roots(beta, q), q, float(S), float(ctrl.gamma), float(ctrl.g_hat0)),
        float(ctrl.theta_max),
        _lqr_gain(request),
        limits,
        loop_inputs(request),
        (float(request.control_period), steps, request.steps_per_output),
        (float(tolerance), quiet_from(request) if stop_when_settled else -1),
        round(QUIET_HOLD / request.control_period),
        samples,
        _LEVELS,
        last_above,
    )
    speed_limit, torque_limit = float(limits[0]), float(limits[1])
    return finished(
        WheelRun, loop, samples, last_above, request, tolerance, (speed_limit, torque_limit)
    )


def _limits(request: WheelRequest) -> np.ndarray:
    """[wheel-speed limit rad/s, torque limit N·m], infinite where there is none; the torque
    limit is the least of the controller's u_max and the rig's."""
    rig, u_max = request.rig, request.controller.u_max
    speed = math.inf if rig is None or rig.wheel_speed_limit is None else rig.wheel_speed_limit
    torque = math.inf if u_max is None else u_max
    if rig is not None and rig.torque_limit is not None:
        torque = min(torque, rig.torque_limit)
    return np.array([speed, torque], dtype=np.float64)


def _lqr_gain(request: WheelRequest) -> np.ndarray:
    """The LQR's K on the nominal model (zeros for the other controllers)."""
    ctrl = request.controller
    if ctrl.kind != "lqr":
        return np.zeros(4)
    return lqr_gain(*model_parameters(request), ctrl.q, ctrl.r)


@njit(cache=True, nogil=True)
def _rates(s, t, step, u, damping, plant, disturbance):
    """ṡ at state ``s`` under the torque u plus the disturbance's at time t (no damping)."""
    kind, params, noise = disturbance
    return rates(s, u + disturbance_force(t, step, kind, params, noise), plant)


_rk4_step = rk4_step_of(_rates)


@njit(cache=True, nogil=True)
def _wheel_error(s):
    """max(|θ|, w·|φ̇|): the pendulum's angle and the wheel's weighted speed, rad."""
    return max(abs(s[0]), WHEEL_SPEED_WEIGHT * abs(s[3]))


@njit(cache=True, nogil=True)
def _torque(law, s, z, api, lqr_k, g_hat):
    """(wanted torque N·m, σ) of the controller ``law`` at the state s with z its normal form."""
    if law == 1:
        beta_n, roots, q, S = api[0], api[1], api[2], api[3]
        v, sigma = virtual_law(z, 0.0, beta_n, roots, q, S, g_hat)
        return force(v, input_gain(s[0])), sigma
    if law == 2:
        return -(lqr_k[0] * s[0] + lqr_k[1] * s[1] + lqr_k[2] * s[2] + lqr_k[3] * s[3]), 0.0
    return 0.0, 0.0


@njit(cache=True, nogil=True)
def _record(out, row, t, s, z, u, g_hat):
    """Row ``row``: t, the state, its z, the torque and Ĝ."""
    out[row, 0] = t
    out[row, 1], out[row, 2], out[row, 3], out[row, 4] = s[0], s[1], s[2], s[3]
    out[row, 5], out[row, 6], out[row, 7], out[row, 8] = z[0], z[1], z[2], z[3]
    out[row, 9] = u
    out[row, 10] = g_hat
    out[row, U_MIN] = out[row, U_MAX] = u


@njit(cache=True, nogil=True)
def _closed_loop(
    state0,
    plant,
    model,
    law,
    api,
    theta_max,
    lqr_k,
    limits,
    inputs,
    timing,
    settling,
    hold,
    out,
    levels,
    last_above,
):
    """The loop over control periods; returns as :mod:`cartpole_ftc.simulator`'s does, the
    stop's (φ̇, θ) in place of its (x, θ)."""
    ts, steps, every = timing
    tolerance, quiet_step = settling
    kind_d, params, noise, kicks = inputs
    disturbance = (kind_d, params, noise)
    g_hat0 = api[5]
    s = (state0[0], state0[1], state0[2], state0[3])
    z = np.empty(4)
    g_hat, metrics = g_hat0, np.zeros(N_METRICS)
    metrics[G_HAT] = g_hat0
    settled, rows, stop, u, t, quiet, previous = 0, 0, 0, 0.0, 0.0, 0, 0.0
    quiet_level = tolerance * QUIET_FACTOR
    quarter = steps - steps // 4
    close_bin, final_row = False, False
    for k in range(steps + 1):
        t = k * ts
        if abs(s[3]) > limits[0]:
            stop, final_row = TRIPPED_WHEEL, True
            metrics[EXCURSION] = max(metrics[EXCURSION], abs(s[3]))
            break
        if law == 1 and abs(s[0]) >= theta_max:
            stop, final_row = LEFT_DOMAIN, True
            break
        z[0], z[1], z[2], z[3] = to_normal_form(s[0], s[1], s[2], s[3], model)
        wanted, sigma = _torque(law, s, z, api, lqr_k, g_hat)
        if not math.isfinite(wanted):
            stop = BLEW_UP
            break
        u = min(max(wanted, -limits[1]), limits[1])
        if k % every == 0 or k == steps:
            _record(out, rows, t, s, z, u, g_hat)
            rows += 1
        else:  # u_k is applied within the last recorded row's output bin
            out[rows - 1, U_MIN] = min(out[rows - 1, U_MIN], u)
            out[rows - 1, U_MAX] = max(out[rows - 1, U_MAX], u)
        error = _wheel_error(s)
        if error > tolerance:
            settled = k + 1
        for j in range(levels.shape[0]):
            if error > levels[j]:
                last_above[j] = k
        metrics[EXCURSION] = max(metrics[EXCURSION], abs(s[3]))
        if k >= quarter:
            _steady(metrics, s[3], s[0])
        if 0 <= quiet_step <= k:
            quiet = quiet + 1 if error < quiet_level else 0
            if quiet >= hold:
                close_bin = k % every != 0
                break
        if k == steps:
            break
        _period(metrics, u, ts, s[3], s[0], abs(wanted) >= limits[1])
        if k >= quarter and k > 0:
            metrics[JUMPS2] += (u - previous) ** 2
            metrics[JUMPS] += 1.0
        previous = u
        kicked = u + held_kick_force(t, ts, kicks)
        following = _rk4_step(s, t, k, kicked, plant, ts, disturbance, 0.0)
        g_hat += ts * api[4] * abs(sigma)
        metrics[G_HAT] = g_hat
        if not _bounded(following):
            stop, final_row = BLEW_UP, k % every != 0
            break
        s = following
    if stop != RUNNING:
        if final_row:
            z[0], z[1], z[2], z[3] = to_normal_form(s[0], s[1], s[2], s[3], model)
            _record(out, rows, t, s, z, u, g_hat)
            rows += 1
        settled = -1
    elif settled > steps:
        settled = -1
    elif close_bin:
        _record(out, rows, t, s, z, u, g_hat)
        rows += 1
    return stop, rows, t, (s[3], s[0]), settled, metrics

"""The sampled-data closed loop: controller at every control period, plant by RK4 in between.

At t_k = k·Ts the controller reads the true state, computes u_k (held constant over
[t_k, t_k + Ts), zero-order hold) and the plant is advanced by one classical RK4 step with
u_k plus the disturbance and the kicks' mean force over the period. Ĝ advances by
Ts·γ·|σ_k| after each period, so u_k uses Ĝ_k. A run stops as *diverged* when the state
grows without bound (a component beyond ``STATE_BOUND``, or NaN), or when |θ| ≥ θ_max under
the ``api`` controller (the normal form (8.73) is singular at ±π/2). Metrics accumulate at
the control rate; samples are kept every output period, each with the least and greatest force
over the control periods of its output bin.

The error e_k = max(|x_k − x_ref|, |θ_k|) is checked at every control instant, for the
settling time and for the time per decade (:data:`ERROR_DECADE_LEVELS`): for each level, the
last t_k at which e_k was above it.

With ``stop_when_settled`` a run may end before its duration, as *converged*: once every
disturbance window and kick is over and e_k has stayed below the tolerance × QUIET_FACTOR
(a hundredth) for QUIET_HOLD (1 s). Maps use it: the runs that matter to them, status,
settling time and peak force, are then the full runs' (their tests compare the two), and a
settled cell costs a fraction of a full run. Metrics that integrate over the run (∫u² dt,
IAE) stop there too.

:func:`run` is the one entry point: a validated request in, a :class:`Run` out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from cartpole_ftc.controllers.api import exponents, force, gain_roots, virtual_law
from cartpole_ftc.controllers.lqr import lqr_gain
from cartpole_ftc.disturbances import disturbance_force, held_kick_force, loop_inputs
from cartpole_ftc.normal_form import to_normal_form
from cartpole_ftc.plant import accelerations, pole_input_gain
from cartpole_ftc.schema import ERROR_DECADE_LEVELS, TRAJECTORY_COLUMNS, SimulationRequest

SETTLING_TOLERANCE = 1e-3  # m and rad
QUIET_FACTOR = 1e-2  # of the tolerance: an error this small is far inside it
QUIET_HOLD = 1.0  # s the error must stay that small before a run may stop early

CONTROLLERS = {"none": 0, "api": 1, "lqr": 2}
RUNNING, BLEW_UP, LEFT_DOMAIN = 0, 1, 2
# A state this large has left any physical meaning; stopping here also keeps every metric
# (∫u² dt included) a finite number.
STATE_BOUND = 1e6
N_COLUMNS = len(TRAJECTORY_COLUMNS)
U_MIN, U_MAX = TRAJECTORY_COLUMNS.index("u_min"), TRAJECTORY_COLUMNS.index("u_max")
_LEVELS = np.array(ERROR_DECADE_LEVELS)


@dataclass(frozen=True)
class Run:
    """What :func:`run` returns: samples as an array, and the run's outcome.

    ``samples`` has shape (rows, len(TRAJECTORY_COLUMNS)) in that order; z columns are NaN
    where |θ| ≥ π/2. ``settling_time`` is None when the run never settled.
    ``error_decades`` pairs each of ERROR_DECADE_LEVELS with the last time (s) the error was
    above it: 0.0 if it never was, None if it still was at the end or the run diverged.
    """

    samples: np.ndarray
    stop: int
    stop_time: float
    stop_theta: float
    settling_time: float | None
    settling_tolerance: float
    peak_force: float
    control_energy: float
    iae_x: float
    iae_theta: float
    max_cart_excursion: float
    final_g_hat: float
    error_decades: tuple[tuple[float, float | None], ...]

    @property
    def status(self) -> str:
        """converged, completed or diverged."""
        if self.stop != RUNNING:
            return "diverged"
        return "completed" if self.settling_time is None else "converged"

    @property
    def reason(self) -> str | None:
        """Why the run stopped early, in words."""
        if self.stop == BLEW_UP:
            return (
                f"the state grew without bound (beyond {STATE_BOUND:.0e} in SI units) "
                f"after t = {self.stop_time:.4g} s"
            )
        if self.stop == LEFT_DOMAIN:
            return (
                f"|θ| reached {abs(self.stop_theta):.4g} rad at t = {self.stop_time:.4g} s, "
                "leaving the normal form's domain (theta_max): the controller lost the pole"
            )
        return None


def run(
    request: SimulationRequest,
    tolerance: float = SETTLING_TOLERANCE,
    stop_when_settled: bool = False,
) -> Run:
    """Simulate a validated request; with ``stop_when_settled``, end it once it has settled
    for good (see the module docstring)."""
    plant, nominal, ctrl = request.plant, request.nominal, request.controller
    q, S = exponents(len(ctrl.beta), ctrl.ell)
    beta = np.asarray(ctrl.beta, dtype=np.float64)
    gain = np.zeros(4)
    if ctrl.kind == "lqr":
        gain = lqr_gain(
            nominal.cart_mass,
            nominal.pole_mass,
            nominal.pole_length,
            plant.gravity,
            ctrl.q,
            ctrl.r,
        )
    steps = request.control_steps
    inputs = loop_inputs(request)
    s0 = request.initial_state
    samples = np.empty((steps // request.steps_per_output + 2, N_COLUMNS))
    last_above = np.full(_LEVELS.shape[0], -1, dtype=np.int64)
    stop, rows, stop_time, stop_theta, settled_step, metrics = _closed_loop(
        np.array([s0.x, s0.x_dot, s0.theta, s0.theta_dot], dtype=np.float64),
        np.array([plant.cart_mass, plant.pole_mass, plant.pole_length, plant.gravity]),
        float(nominal.pole_length),
        CONTROLLERS[ctrl.kind],
        beta[-1],
        gain_roots(beta, q),
        q,
        float(S),
        float(ctrl.gamma),
        float(ctrl.g_hat0),
        float(ctrl.x_ref),
        float(ctrl.theta_max),
        gain,
        math.inf if ctrl.u_max is None else float(ctrl.u_max),
        inputs,
        float(request.control_period),
        steps,
        request.steps_per_output,
        float(tolerance),
        quiet_from(request) if stop_when_settled else -1,
        round(QUIET_HOLD / request.control_period),
        samples,
        _LEVELS,
        last_above,
    )
    samples = samples[:rows]
    ts = request.control_period
    return Run(
        samples=samples,
        stop=stop,
        stop_time=stop_time,
        stop_theta=stop_theta,
        settling_time=None if settled_step < 0 or stop != RUNNING else settled_step * ts,
        settling_tolerance=tolerance,
        peak_force=metrics[0],
        control_energy=metrics[1],
        iae_x=metrics[2],
        iae_theta=metrics[3],
        max_cart_excursion=metrics[4],
        final_g_hat=metrics[5],
        error_decades=_decades(last_above, stop, round(stop_time / ts), steps, ts, tolerance),
    )


def quiet_from(request: SimulationRequest) -> int:
    """The first control step after every disturbance window and kick; −1 if a disturbance
    never ends."""
    ends = [kick.time + kick.duration for kick in request.kicks]
    if request.disturbance.kind != "none":
        if request.disturbance.t_end is None:
            return -1
        ends.append(request.disturbance.t_end)
    return math.ceil(max(ends, default=0.0) / request.control_period)


def _decades(
    last_above: np.ndarray, stop: int, last: int, steps: int, ts: float, tolerance: float
) -> tuple[tuple[float, float | None], ...]:
    """(level, last time above it) per level; None when the error did not stay below it (it
    was still above at the ``last`` step) and, for a run ended early, below the quiet level,
    which it was not watched long enough to tell."""
    quiet = tolerance * QUIET_FACTOR if last < steps else 0.0
    return tuple(
        (level, None if stop != RUNNING or k == last or level < quiet else max(k, 0) * ts)
        for level, k in zip(ERROR_DECADE_LEVELS, last_above.tolist(), strict=True)
    )


@njit(cache=True, nogil=True)
def _rates(s, t, step, u, plant, disturbance):
    """ṡ of (8.72) at state ``s`` (a 4-tuple) under u plus the disturbance at time t."""
    kind, params, noise = disturbance
    total = u + disturbance_force(t, step, kind, params, noise)
    x_ddot, theta_ddot = accelerations(s[2], s[3], total, plant[0], plant[1], plant[2], plant[3])
    return s[1], x_ddot, s[3], theta_ddot


@njit(cache=True, nogil=True)
def _rk4_step(s, t, step, u, plant, ts, disturbance):
    """One classical RK4 step over [t, t + ts] with the force u held (zero-order hold)."""
    h = 0.5 * ts
    k1 = _rates(s, t, step, u, plant, disturbance)
    s2 = (s[0] + h * k1[0], s[1] + h * k1[1], s[2] + h * k1[2], s[3] + h * k1[3])
    k2 = _rates(s2, t + h, step, u, plant, disturbance)
    s3 = (s[0] + h * k2[0], s[1] + h * k2[1], s[2] + h * k2[2], s[3] + h * k2[3])
    k3 = _rates(s3, t + h, step, u, plant, disturbance)
    s4 = (s[0] + ts * k3[0], s[1] + ts * k3[1], s[2] + ts * k3[2], s[3] + ts * k3[3])
    k4 = _rates(s4, t + ts, step, u, plant, disturbance)
    w = ts / 6.0
    return (
        s[0] + w * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
        s[1] + w * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        s[2] + w * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
        s[3] + w * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]),
    )


@njit(cache=True, nogil=True)
def _bounded(s):
    """False once any state component is NaN or beyond ±STATE_BOUND."""
    return (
        abs(s[0]) < STATE_BOUND
        and abs(s[1]) < STATE_BOUND
        and abs(s[2]) < STATE_BOUND
        and abs(s[3]) < STATE_BOUND
    )


@njit(cache=True, nogil=True)
def _closed_loop(
    state0,
    plant,
    l_nominal,
    kind,
    beta_n,
    roots,
    q,
    S,
    gamma,
    g_hat0,
    x_ref,
    theta_max,
    lqr_k,
    u_max,
    inputs,
    ts,
    steps,
    every,
    tolerance,
    quiet_step,
    hold,
    out,
    levels,
    last_above,
):
    """The loop over control periods. Fills ``out`` and ``last_above`` (per level, the last
    step whose error was above it, −1 if none) and returns (stop, rows, stop time, θ at stop,
    first settled step or −1, [peak |u|, ∫u² dt, IAE x, IAE θ, max |x|, Ĝ]). From step
    ``quiet_step`` on (never if −1), ``hold`` steps in a row with the error below
    tolerance × QUIET_FACTOR end the run at the last of them."""
    s = (state0[0], state0[1], state0[2], state0[3])
    kind_d, params, noise, kicks = inputs
    disturbance = (kind_d, params, noise)
    z = np.empty(4)
    g_hat = g_hat0
    peak = energy = iae_x = iae_theta = excursion = 0.0
    settled, rows, stop, u, t, quiet = 0, 0, 0, 0.0, 0.0, 0
    quiet_level = tolerance * QUIET_FACTOR
    close_bin = False
    for k in range(steps + 1):
        t = k * ts
        if kind == 1 and abs(s[2]) >= theta_max:
            stop = 2  # u keeps the last value applied, for the record below
            break
        z[0], z[1], z[2], z[3] = to_normal_form(s[0], s[1], s[2], s[3], l_nominal)
        sigma = 0.0
        if kind == 1:
            v, sigma = virtual_law(z, x_ref, beta_n, roots, q, S, g_hat)
            # Only the sign of b4 is used (Assumption 8.2), −sign(cos θ) whatever the masses.
            u = force(v, pole_input_gain(s[2], plant[0], plant[1], l_nominal))
        elif kind == 2:
            u = -(lqr_k[0] * (s[0] - x_ref) + lqr_k[1] * s[1] + lqr_k[2] * s[2] + lqr_k[3] * s[3])
        if not math.isfinite(u):
            stop = 1
            break
        u = min(max(u, -u_max), u_max)
        if k % every == 0 or k == steps:
            _record(out, rows, t, s, z, u, g_hat)
            rows += 1
        else:  # u_k is applied within the last recorded row's output bin
            out[rows - 1, U_MIN] = min(out[rows - 1, U_MIN], u)
            out[rows - 1, U_MAX] = max(out[rows - 1, U_MAX], u)
        error = max(abs(s[0] - x_ref), abs(s[2]))
        if error > tolerance:
            settled = k + 1
        for j in range(levels.shape[0]):
            if error > levels[j]:
                last_above[j] = k
        excursion = max(excursion, abs(s[0]))
        if 0 <= quiet_step <= k:
            quiet = quiet + 1 if error < quiet_level else 0
            if quiet >= hold:
                close_bin = k % every != 0
                break
        if k == steps:
            break
        peak = max(peak, abs(u))
        energy += u * u * ts
        iae_x += abs(s[0] - x_ref) * ts
        iae_theta += abs(s[2]) * ts
        pushed = u + held_kick_force(t, ts, kicks)  # held over the period, as u is
        following = _rk4_step(s, t, k, pushed, plant, ts, disturbance)
        g_hat += ts * gamma * abs(sigma)
        if not _bounded(following):
            stop = 1  # s is the last bounded state, at t
            break
        s = following
    if stop != 0:
        if math.isfinite(u) and (stop == 2 or k % every != 0):
            z[0], z[1], z[2], z[3] = to_normal_form(s[0], s[1], s[2], s[3], l_nominal)
            _record(out, rows, t, s, z, u, g_hat)
            rows += 1
        settled = -1
    elif settled > steps:
        settled = -1
    elif close_bin:  # an early end closes its output bin with a row, as at k == steps
        _record(out, rows, t, s, z, u, g_hat)
        rows += 1
    metrics = np.array([peak, energy, iae_x, iae_theta, excursion, g_hat])
    return stop, rows, t, s[2], settled, metrics


@njit(cache=True, nogil=True)
def _record(out, row, t, s, z, u, g_hat):
    out[row, 0] = t
    out[row, 1], out[row, 2], out[row, 3], out[row, 4] = s[0], s[1], s[2], s[3]
    out[row, 5], out[row, 6], out[row, 7], out[row, 8] = z[0], z[1], z[2], z[3]
    out[row, 9] = u
    out[row, 10] = g_hat
    out[row, U_MIN] = out[row, U_MAX] = u

"""The sampled-data closed loop: controller at every control period, plant by RK4 in between.

At t_k = k·Ts the rig's sensors read the true state (:mod:`cartpole_ftc.rig`: counted,
noisy, velocities estimated; the true state itself without a rig), the controller computes
its force from what they read, the actuator turns it into a command held over
[t_k, t_k + Ts) (zero-order hold: a clipped force, or a motor's voltage), the delay line
passes it on d periods later, and the plant is advanced by one classical RK4 step under the
command's force plus the disturbance and the kicks' mean force over the period. A DC motor's
back-EMF brakes with the true ẋ inside the step. Ĝ advances by Ts·γ·|σ_k| after each
period, so u_k uses Ĝ_k.

A run stops as *diverged* when the state grows without bound (a component beyond
``STATE_BOUND``, or NaN), or when the controller's |θ| reaches θ_max under the ``api``
controller (the normal form (8.73) is singular at ±π/2); as *tripped* when the true |x|
passes the rig's track end or |θ| its watchdog's angle limit, checked at every control
instant. A run that reaches its end is *converged* once settled, else *completed*; a swing-up
swinging at its end is *never_caught* when the swing never brought the pole to the catch, or
*lost* when every catch was followed by a loss. Metrics accumulate at the control rate;
samples are kept every output period, each with the least and greatest force over the control
periods of its output bin.

The error e_k = max(|x_k − x_ref|, |θ_k|) of the true state is checked at every control
instant, for the settling time and for the time per decade (:data:`ERROR_DECADE_LEVELS`):
for each level, the last t_k at which e_k was above it. Over the duration's last quarter the
loop also sums what the steady state costs: the jumps u_k − u_{k−1} (chatter) and the
squares of x − x_ref and θ (steady RMS).

With ``stop_when_settled`` a run may end before its duration, as *converged*: once every
disturbance window and kick is over and e_k has stayed below the tolerance × QUIET_FACTOR
(a hundredth) for QUIET_HOLD (1 s). Maps use it: the runs that matter to them, status,
settling time and peak force, are then the full runs' (their tests compare the two), and a
settled cell costs a fraction of a full run. Metrics that integrate over the run (∫u² dt,
IAE, the last quarter's) stop there too.

:func:`run` is the one entry point: a validated request in, a :class:`Run` out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from cartpole_ftc.controllers.api import exponents, force, gain_roots, virtual_law
from cartpole_ftc.controllers.lqr import lqr_gain
from cartpole_ftc.controllers.swingup import (
    BALANCING,
    ENERGY_MARGIN,
    N_SWING,
    SWINGING,
    next_mode,
    pole_energy,
    raised_target,
    swing_force,
    wrapped,
    wrapped_angles,
)
from cartpole_ftc.disturbances import disturbance_force, held_kick_force, loop_inputs
from cartpole_ftc.integrator import rk4_step_of
from cartpole_ftc.normal_form import to_normal_form
from cartpole_ftc.plant import accelerations, pole_input_gain
from cartpole_ftc.rig.actuator import command, drive
from cartpole_ftc.rig.delay import delayed
from cartpole_ftc.rig.loop import loop_rig
from cartpole_ftc.rig.sensors import sense
from cartpole_ftc.rig.track import ANGLE_LIMIT, TRACK_END, trip_reason, tripped
from cartpole_ftc.schema import (
    ERROR_DECADE_LEVELS,
    MEASURED_COLUMNS,
    SWING_COLUMNS,
    TRAJECTORY_COLUMNS,
    Plant,
    SimulationRequest,
    columns_of,
)

QUIET_FACTOR = 1e-2  # of the tolerance: an error this small is far inside it
QUIET_HOLD = 1.0  # s the error must stay that small before a run may stop early

CONTROLLERS = {"none": 0, "api": 1, "lqr": 2, "swingup": 3}
SWINGUP = CONTROLLERS["swingup"]
RUNNING, BLEW_UP, LEFT_DOMAIN = 0, 1, 2
# A trip is the track's or the watchdog's code of rig.track, moved past the loop's own stops.
TRIP_OFFSET = 2
TRIPPED_TRACK, TRIPPED_ANGLE = TRIP_OFFSET + TRACK_END, TRIP_OFFSET + ANGLE_LIMIT
# A state this large has left any physical meaning; stopping here also keeps every metric
# (∫u² dt included) a finite number.
STATE_BOUND = 1e6
N_COLUMNS = len(TRAJECTORY_COLUMNS)
RIG_COLUMNS = TRAJECTORY_COLUMNS + MEASURED_COLUMNS
N_RIG_COLUMNS = len(RIG_COLUMNS)
U_MIN, U_MAX = TRAJECTORY_COLUMNS.index("u_min"), TRAJECTORY_COLUMNS.index("u_max")
_LEVELS = np.array(ERROR_DECADE_LEVELS)
# The loop's sums, in the order of its metrics array.
PEAK, ENERGY, IAE_X, IAE_THETA, EXCURSION, G_HAT = range(6)
CLIPPED, PERIODS, JUMPS2, JUMPS, X2, THETA2, QUARTER = range(6, 13)
# A swing-up's: how many catches and losses, the first and the last catch's step (−1: none).
CATCHES, LOSSES, FIRST_CATCH, LAST_CATCH = range(13, 17)
N_METRICS = 17


@dataclass(frozen=True)
class Run:
    """What :func:`run` returns: samples as an array, and the run's outcome.

    ``samples`` has shape (rows, len(columns)) in the order of ``columns``; z columns are
    NaN where |θ| ≥ π/2. ``settling_time`` is None when the run never settled.
    ``error_decades`` pairs each of ERROR_DECADE_LEVELS with the last time (s) the error was
    above it: 0.0 if it never was, None if it still was at the end or the run stopped early.
    ``chatter`` and ``steady_rms`` (x, θ) cover the duration's last quarter (None if the run
    ended before it); ``limits`` are the rig's [track half-length, angle limit]. A swing-up
    has ``swing`` (catches, losses, first and last catch time in s, None if never caught);
    its θ errors are of θ wrapped to (−π, π].
    """

    samples: np.ndarray
    stop: int
    stop_time: float
    stop_x: float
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
    saturation: float
    chatter: float | None
    steady_rms: tuple[float, float] | None
    limits: tuple[float, float]
    swing: tuple[int, int, float | None, float | None] | None = None

    @property
    def columns(self) -> tuple[str, ...]:
        """The names of the samples' columns: a run with a rig adds what its controller saw,
        a swing-up its mode and the pole's energy."""
        return columns_of(self.samples.shape[1])

    # The column whose largest |value| is max_cart_excursion: the cart's position, m.
    excursion_column = "x"

    def errors(self, x_ref: float = 0.0) -> np.ndarray:
        """The error max(|x − x_ref|, |θ|) at each sample, m and rad; a swing-up's of θ
        wrapped to (−π, π], as its settling error is."""
        x, theta = self.samples[:, 1], self.samples[:, 3]
        if self.swing is not None:
            theta = wrapped_angles(theta)
        return np.maximum(np.abs(x - x_ref), np.abs(theta))

    @property
    def status(self) -> str:
        """converged, completed, diverged or tripped; a swing-up that ran its course without
        settling and was swinging at its end is never_caught (no catch at all) or lost (every
        catch followed by a loss)."""
        if self.stop in (TRIPPED_TRACK, TRIPPED_ANGLE):
            return "tripped"
        if self.stop != RUNNING:
            return "diverged"
        if self.settling_time is not None:
            return "converged"
        if self.swing is not None and self.swing[0] == 0:
            return "never_caught"
        if self.swing is not None and self.swing[1] >= self.swing[0]:
            return "lost"
        return "completed"

    @property
    def loss_time(self) -> float | None:
        """When a swing-up lost the pole for good (status lost), s: the first sample swinging
        after its last catch (to the output period); None for any other run."""
        if self.status != "lost" or self.swing is None or self.swing[3] is None:
            return None
        times, mode = self.samples[:, 0], self.samples[:, self.columns.index("mode")]
        swinging = np.flatnonzero((times > self.swing[3]) & (mode == SWINGING))
        return float(times[swinging[0]]) if swinging.size else self.stop_time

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
        if self.stop in (TRIPPED_TRACK, TRIPPED_ANGLE):
            return trip_reason(
                self.stop - TRIP_OFFSET,
                np.array(self.limits),
                self.stop_x,
                self.stop_theta,
                self.stop_time,
            )
        return self._swing_reason()

    def _swing_reason(self) -> str | None:
        """Why a swing-up that ran its course was not balancing at its end, in words."""
        status = self.status
        if status == "never_caught":
            return f"the swing never brought |θ| within the catch angle in {self.stop_time:.4g} s"
        if status != "lost" or self.swing is None:
            return None
        catches, _, _, last = self.swing
        times = "once" if catches == 1 else f"{catches} times"
        lost = self.loss_time
        at = "" if lost is None else f" at t ≈ {lost:.4g} s"
        return (
            f"caught {times}, the last at t = {last:.4g} s, and lost back to the swing{at}; "
            "never caught again"
        )


def run(
    request: SimulationRequest,
    tolerance: float | None = None,
    stop_when_settled: bool = False,
) -> Run:
    """Simulate a validated request; with ``stop_when_settled``, end it once it has settled
    for good (see the module docstring). ``tolerance`` defaults to the request's."""
    tolerance = request.settling_tolerance if tolerance is None else tolerance
    plant, ctrl = request.plant, request.controller
    gains = ctrl.balancing
    q, S = exponents(len(gains.beta), gains.ell)
    beta = np.asarray(gains.beta, dtype=np.float64)
    steps = request.control_steps
    rig = loop_rig(request.rig, request.control_period, steps)
    s0 = request.initial_state
    swinging = ctrl.kind == "swingup"
    width = N_COLUMNS if request.rig is None else len(RIG_COLUMNS)
    width += len(SWING_COLUMNS) if swinging else 0
    samples = np.empty((steps // request.steps_per_output + 2, width))
    last_above = np.full(_LEVELS.shape[0], -1, dtype=np.int64)
    stop, rows, stop_time, stop_state, settled_step, metrics = _closed_loop(
        np.array([s0.x, s0.x_dot, s0.theta, s0.theta_dot], dtype=np.float64),
        plant_parameters(plant),
        float(request.nominal.pole_length),
        CONTROLLERS[ctrl.kind],
        CONTROLLERS[gains.kind],
        swing_parameters(request),
        beta[-1],
        gain_roots(beta, q),
        q,
        float(S),
        float(gains.gamma),
        float(gains.g_hat0),
        float(ctrl.x_ref),
        float(gains.theta_max),
        _lqr_gain(request),
        math.inf if ctrl.u_max is None else float(ctrl.u_max),
        loop_inputs(request),
        rig,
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
    ts = request.control_period
    return finished(
        Run,
        (stop, rows, stop_time, stop_state, settled_step, metrics),
        samples,
        last_above,
        request,
        tolerance,
        (float(rig.limits[0]), float(rig.limits[1])),
        swing=_swing_outcome(metrics, ts) if swinging else None,
    )


def finished(
    kind: type[Run],
    loop: tuple,
    samples: np.ndarray,
    last_above: np.ndarray,
    request: SimulationRequest,
    tolerance: float,
    limits: tuple[float, float],
    **extra: object,
) -> Run:
    """The ``kind`` of :class:`Run` a compiled loop's returns make: ``loop`` is its (stop,
    rows, stop time, stop's two values, first settled step, metrics)."""
    stop, rows, stop_time, stop_state, settled_step, metrics = loop
    ts, steps = request.control_period, request.control_steps
    return kind(
        samples=samples[:rows],
        stop=stop,
        stop_time=stop_time,
        stop_x=stop_state[0],
        stop_theta=stop_state[1],
        settling_time=None if settled_step < 0 or stop != RUNNING else settled_step * ts,
        settling_tolerance=tolerance,
        peak_force=metrics[PEAK],
        control_energy=metrics[ENERGY],
        iae_x=metrics[IAE_X],
        iae_theta=metrics[IAE_THETA],
        max_cart_excursion=metrics[EXCURSION],
        final_g_hat=metrics[G_HAT],
        error_decades=_decades(last_above, stop, round(stop_time / ts), steps, ts, tolerance),
        saturation=metrics[CLIPPED] / metrics[PERIODS] if metrics[PERIODS] else 0.0,
        chatter=_rms(metrics[JUMPS2], metrics[JUMPS]),
        steady_rms=None
        if metrics[QUARTER] == 0
        else (_rms(metrics[X2], metrics[QUARTER]), _rms(metrics[THETA2], metrics[QUARTER])),
        limits=limits,
        **extra,
    )


def _swing_outcome(metrics: np.ndarray, ts: float) -> tuple[int, int, float | None, float | None]:
    """(catches, losses, first catch s, last catch s) of a swing-up's metrics array."""
    first, last = metrics[FIRST_CATCH], metrics[LAST_CATCH]
    return (
        int(metrics[CATCHES]),
        int(metrics[LOSSES]),
        None if first < 0 else first * ts,
        None if last < 0 else last * ts,
    )


def swing_parameters(request: SimulationRequest) -> np.ndarray:
    """A swing-up's law and switch as :mod:`~cartpole_ftc.controllers.swingup` takes them
    (zeros for the other controllers): its gains, the catch and release angles (rad) and the
    controller's model [M kg, m kg, l m, J kg·m², g m/s²], J being the plant's, and the
    target's step (J)."""
    swing, catch = request.controller.swing, request.controller.catch
    if swing is None or catch is None:
        return np.zeros(N_SWING)
    nominal = request.nominal
    return np.array(
        [
            swing.energy_gain,
            swing.energy_margin,
            swing.accel_limit,
            swing.cart_gain,
            swing.cart_damping,
            catch.angle,
            catch.release_angle,
            nominal.cart_mass,
            nominal.pole_mass,
            nominal.pole_length,
            request.plant.pole_inertia,
            request.plant.gravity,
            swing.energy_step,
        ]
    )


def plant_parameters(plant: Plant) -> np.ndarray:
    """The plant as the compiled functions take it: [M kg, m kg, l m, g m/s², J kg·m²,
    cart viscous N·s/m, cart Coulomb N, pivot viscous N·m·s/rad]."""
    return np.array(
        [
            plant.cart_mass,
            plant.pole_mass,
            plant.pole_length,
            plant.gravity,
            plant.pole_inertia,
            plant.cart_friction,
            plant.cart_coulomb,
            plant.pivot_friction,
        ]
    )


def _lqr_gain(request: SimulationRequest) -> np.ndarray:
    """The LQR's K on the nominal model (zeros for the other controllers); a swing-up's
    catch's if it catches with an LQR."""
    ctrl, nominal = request.controller.balancing, request.nominal
    if ctrl.kind != "lqr":
        return np.zeros(4)
    return lqr_gain(
        nominal.cart_mass,
        nominal.pole_mass,
        nominal.pole_length,
        request.plant.gravity,
        ctrl.q,
        ctrl.r,
    )


def _rms(total: float, count: float) -> float | None:
    return None if count == 0 else math.sqrt(total / count)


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
def _rates(s, t, step, u, damping, plant, disturbance):
    """ṡ of the plant (:mod:`cartpole_ftc.plant`) at state ``s`` (a 4-tuple) under u plus
    the disturbance at time t, with ``damping`` (N·s/m, the motor's) added to the cart's."""
    kind, params, noise = disturbance
    total = u + disturbance_force(t, step, kind, params, noise)
    M, m, l, g, J, b, F_c, c = plant  # as plant_parameters orders them
    x_ddot, theta_ddot = accelerations(s[2], s[3], total, M, m, l, g, s[1], J, b + damping, F_c, c)
    return s[1], x_ddot, s[3], theta_ddot


_rk4 = rk4_step_of(_rates)


@njit(cache=True, nogil=True)
def _rk4_step(s, t, step, u, plant, ts, disturbance, damping=0.0):
    """One classical RK4 step over [t, t + ts] with the force u held (zero-order hold)."""
    return _rk4(s, t, step, u, plant, ts, disturbance, damping)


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
    catch_kind,
    swing,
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
    rig,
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
    step whose error was above it, −1 if none) and returns (stop, rows, stop time, (x, θ) at
    stop, first settled step or −1, the metrics array indexed by PEAK … QUARTER). From step
    ``quiet_step`` on (never if −1), ``hold`` steps in a row with the error below
    tolerance × QUIET_FACTOR end the run at the last of them. A swing-up (``kind``
    SWINGUP) swings with ``swing`` and balances with ``catch_kind``'s law, switching as
    :func:`~cartpole_ftc.controllers.swingup.next_mode` says; its errors and its balancing
    law use θ wrapped to (−π, π]."""
    s = (state0[0], state0[1], state0[2], state0[3])
    kind_d, params, noise, kicks = inputs
    disturbance = (kind_d, params, noise)
    limits, actuator, motor, sensing, resolution, sensor_noise, velocity, coeffs, line = rig
    memory = np.zeros((2, 4))  # the velocity filters' (rig.sensors.sense)
    z = np.empty(4)
    seen = s
    g_hat = g_hat0
    metrics = np.zeros(N_METRICS)
    metrics[FIRST_CATCH] = metrics[LAST_CATCH] = -1.0
    mode, law, theta_seen = SWINGING, kind, s[2]
    target, armed = swing[ENERGY_MARGIN], False  # the swing's E_0 (J) and its latch
    metrics[G_HAT] = g_hat0
    settled, rows, stop, u, t, quiet, previous = 0, 0, 0, 0.0, 0.0, 0, 0.0
    quiet_level = tolerance * QUIET_FACTOR
    quarter = steps - steps // 4  # the first step of the duration's last quarter
    close_bin, final_row = False, False
    stop_x, stop_theta = 0.0, 0.0
    for k in range(steps + 1):
        t = k * ts
        seen = sense(s, k, resolution, sensor_noise, velocity, coeffs, memory) if sensing else s
        trip = tripped(s[0], s[2], limits)
        if trip != 0:
            stop, final_row = TRIP_OFFSET + trip, True  # u keeps the last value, for the row
            stop_x, stop_theta = s[0], s[2]
            metrics[EXCURSION] = max(metrics[EXCURSION], abs(s[0]))  # where it hit the stop
            break
        if kind == 1 and abs(seen[2]) >= theta_max:
            stop, final_row = LEFT_DOMAIN, True
            stop_x, stop_theta = s[0], seen[2]
            break
        theta_seen = seen[2]
        if kind == SWINGUP:
            theta_seen = wrapped(seen[2])
            mode, law, g_hat = _switch(
                metrics, k, mode, theta_seen, swing, catch_kind, g_hat, g_hat0
            )
            armed = armed and mode == SWINGING  # a caught pole's turn says nothing of E_0
        z[0], z[1], z[2], z[3] = to_normal_form(seen[0], seen[1], theta_seen, seen[3], l_nominal)
        # The controller, written here: as a function of its own it cost 15 % of the loop.
        wanted, sigma = 0.0, 0.0
        if law == 1:
            v, sigma = virtual_law(z, x_ref, beta_n, roots, q, S, g_hat)
            # Only the sign of b4 is used (Assumption 8.2), −sign(cos θ) whatever the masses.
            wanted = force(v, pole_input_gain(theta_seen, plant[0], plant[1], l_nominal))
        elif law == 2:
            wanted = -(
                lqr_k[0] * (seen[0] - x_ref)
                + lqr_k[1] * seen[1]
                + lqr_k[2] * theta_seen
                + lqr_k[3] * seen[3]
            )
        elif law == SWINGUP:
            target, armed = raised_target(target, armed, theta_seen, seen[3], swing)
            wanted = swing_force(seen[0] - x_ref, seen[1], theta_seen, seen[3], swing, target)
        if not math.isfinite(wanted):
            stop = BLEW_UP
            break
        limited = min(max(wanted, -u_max), u_max)
        held, at_limit = command(limited, seen[1], actuator, motor)
        pushed, damping = drive(delayed(line, k, held), actuator, motor)
        u = pushed - damping * s[1]  # the force the cart gets at t_k
        if k % every == 0 or k == steps:
            _record(out, rows, t, s, z, u, g_hat, seen, l_nominal, sensing)
            if kind == SWINGUP:
                _record_swing(out, rows, s, mode, plant, l_nominal)
            rows += 1
        else:  # u_k is applied within the last recorded row's output bin
            out[rows - 1, U_MIN] = min(out[rows - 1, U_MIN], u)
            out[rows - 1, U_MAX] = max(out[rows - 1, U_MAX], u)
        theta = wrapped(s[2]) if kind == SWINGUP else s[2]  # the error's θ, rad
        error = max(abs(s[0] - x_ref), abs(theta))
        if error > tolerance:
            settled = k + 1
        for j in range(levels.shape[0]):
            if error > levels[j]:
                last_above[j] = k
        metrics[EXCURSION] = max(metrics[EXCURSION], abs(s[0]))
        if k >= quarter:
            _steady(metrics, s[0] - x_ref, theta)
        if 0 <= quiet_step <= k:
            quiet = quiet + 1 if error < quiet_level else 0
            if quiet >= hold:
                close_bin = k % every != 0
                break
        if k == steps:
            break
        _period(metrics, u, ts, s[0] - x_ref, theta, at_limit or abs(wanted) >= u_max)
        if k >= quarter and k > 0:
            metrics[JUMPS2] += (u - previous) ** 2
            metrics[JUMPS] += 1.0
        previous = u
        kicked = pushed + held_kick_force(t, ts, kicks)  # held over the period, as u is
        following = _rk4_step(s, t, k, kicked, plant, ts, disturbance, damping)
        g_hat += ts * gamma * abs(sigma)
        metrics[G_HAT] = g_hat
        if not _bounded(following):
            stop, final_row = BLEW_UP, k % every != 0  # s is the last bounded state, at t
            break
        s = following
    if stop in (RUNNING, BLEW_UP):  # where the run ended (a trip or LEFT_DOMAIN kept its own)
        stop_x, stop_theta = s[0], s[2]
    if stop != 0:
        if final_row:
            _record_state(out, rows, t, s, z, u, g_hat, seen, l_nominal)
            if kind == SWINGUP:
                _record_swing(out, rows, s, mode, plant, l_nominal)
            rows += 1
        settled = -1
    elif settled > steps:
        settled = -1
    elif close_bin:  # an early end closes its output bin with a row, as at k == steps
        _record(out, rows, t, s, z, u, g_hat, seen, l_nominal, sensing)
        if kind == SWINGUP:
            _record_swing(out, rows, s, mode, plant, l_nominal)
        rows += 1
    return stop, rows, t, (stop_x, stop_theta), settled, metrics


@njit(cache=True, nogil=True)
def _switch(metrics, k, mode, theta, swing, catch_kind, g_hat, g_hat0):
    """A swing-up's (mode, law, Ĝ) at step k from θ wrapped (rad), counting its catches and
    losses in ``metrics``. Each catch starts the balancing law afresh, Ĝ at Ĝ(0)."""
    following = next_mode(mode, abs(theta), swing)
    if following == BALANCING and mode == SWINGING:
        metrics[CATCHES] += 1.0
        metrics[LAST_CATCH] = k
        if metrics[FIRST_CATCH] < 0:
            metrics[FIRST_CATCH] = k
        g_hat = g_hat0
    elif following == SWINGING and mode == BALANCING:
        metrics[LOSSES] += 1.0
    return following, catch_kind if following == BALANCING else SWINGUP, g_hat


@njit(cache=True, nogil=True)
def _record_swing(out, row, s, mode, plant, l_nominal):
    """A swing-up's row: its mode, the pole's energy (J) and z of θ wrapped while balancing,
    none while swinging."""
    width = out.shape[1]
    out[row, width - 2] = mode
    m, l, g, J = plant[1], plant[2], plant[3], plant[4]
    out[row, width - 1] = pole_energy(s[2], s[3], m, l, g, J)
    if mode == BALANCING:
        z = to_normal_form(s[0], s[1], wrapped(s[2]), s[3], l_nominal)
    else:
        z = (math.nan, math.nan, math.nan, math.nan)
    out[row, 5], out[row, 6], out[row, 7], out[row, 8] = z


@njit(cache=True, nogil=True)
def _period(metrics, u, ts, x_error, theta, at_limit):
    """Adds one control period's force and errors to the run's sums."""
    metrics[PEAK] = max(metrics[PEAK], abs(u))
    metrics[ENERGY] += u * u * ts
    metrics[IAE_X] += abs(x_error) * ts
    metrics[IAE_THETA] += abs(theta) * ts
    metrics[PERIODS] += 1.0
    if at_limit:
        metrics[CLIPPED] += 1.0


@njit(cache=True, nogil=True)
def _steady(metrics, x_error, theta):
    """Adds one control instant of the last quarter to the steady RMS sums."""
    metrics[X2] += x_error * x_error
    metrics[THETA2] += theta * theta
    metrics[QUARTER] += 1.0


@njit(cache=True, nogil=True)
def _record_state(out, row, t, s, z, u, g_hat, seen, l_nominal):
    """A row at a stop: z of the true state, whatever the controller computed."""
    z[0], z[1], z[2], z[3] = to_normal_form(s[0], s[1], s[2], s[3], l_nominal)
    _record(out, row, t, s, z, u, g_hat, seen, l_nominal, False)


@njit(cache=True, nogil=True)
def _record(out, row, t, s, z, u, g_hat, seen, l_nominal, sensing):
    """Row ``row``: the true state and its z (the controller's own z when it sees the true
    state), u, Ĝ and, in a run with a rig, what the controller saw."""
    out[row, 0] = t
    out[row, 1], out[row, 2], out[row, 3], out[row, 4] = s[0], s[1], s[2], s[3]
    if sensing:
        out[row, 5], out[row, 6], out[row, 7], out[row, 8] = to_normal_form(
            s[0], s[1], s[2], s[3], l_nominal
        )
    else:
        out[row, 5], out[row, 6], out[row, 7], out[row, 8] = z[0], z[1], z[2], z[3]
    out[row, 9] = u
    out[row, 10] = g_hat
    out[row, U_MIN] = out[row, U_MAX] = u
    if out.shape[1] >= N_RIG_COLUMNS:
        out[row, 13], out[row, 14], out[row, 15], out[row, 16] = seen[0], seen[2], seen[1], seen[3]

"""The simulation request and result: one pydantic schema for REST, websocket, CLI and presets.

SI units throughout: metres, kilograms, seconds, newtons; angles in radians, angular
frequencies in rad/s. θ = 0 is the pole upright. A request is validated once, here; nothing
past this boundary re-checks it.

The defaults are the chapter's example plant and initial state (Section 8.5) with a gain set
that converges (the printed one does not: see the ``paper-gains`` preset).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, get_args

import numpy as np
from numpy.linalg import LinAlgError
from pydantic import (
    Field,
    ModelWrapValidatorHandler,
    ValidationError,
    model_validator,
)
from pydantic_core import InitErrorDetails

from cartpole_ftc import presets
from cartpole_ftc.bounds import exactly
from cartpole_ftc.columns import LAW_COLUMNS
from cartpole_ftc.controllers.lqr import lqr_gain
from cartpole_ftc.goals import MAX_GOALS, Goal, GoalResult
from cartpole_ftc.merge import deep_merge
from cartpole_ftc.plant import COULOMB_VELOCITY, damping_time
from cartpole_ftc.rig.schema import Rig
from cartpole_ftc.settings import get_settings
from cartpole_ftc.strict import Strict, field_error  # field_error: re-exported, used widely
from cartpole_ftc.systems.inertia_wheel import lqr as wheel_lqr
from cartpole_ftc.systems.inertia_wheel.schema import COLUMNS as WHEEL_COLUMNS
from cartpole_ftc.systems.inertia_wheel.schema import (
    WheelInitialState,
    WheelModel,
    WheelPlant,
    WheelRig,
)

LIMITS = get_settings()
MAX_DURATION = LIMITS.max_duration  # s
MAX_CONTROL_STEPS = LIMITS.max_control_steps
MAX_OUTPUT_SAMPLES = LIMITS.max_output_samples
MIN_CONTROL_PERIOD = 1e-5  # s
MAX_CONTROL_PERIOD = 0.05  # s
NORMAL_FORM_LIMIT = math.pi / 2  # rad: sec θ is infinite at ±π/2 (8.73)
CHAIN_ORDER = 4  # n for the cart–pole (8.72)
DEFAULT_BETA = tuple(presets.HAND_TUNED_BETA)  # the preset hand-tuned
MAX_KICKS = 100  # kicks in one request
MAX_KICK_DURATION = 10.0  # s: a pulse, not a second disturbance window
MAX_KICK_FORCE = 1e4  # N, as for the disturbance's amplitude
# The error levels of metrics.error_decades, m and rad: 1e-1 … 1e-8.
ERROR_DECADE_LEVELS = (1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)
SETTLING_TOLERANCE = 1e-3  # m and rad, unless the request sets another


def _preset_overrides(name: Any) -> dict[str, Any]:
    if isinstance(name, str) and name in presets.PRESETS:
        return presets.PRESETS[name].overrides
    error = field_error(
        ("preset",),
        "unknown_preset",
        f"unknown preset {name!r}; choose one of {', '.join(sorted(presets.PRESETS))}",
        name,
    )
    raise ValidationError.from_exception_data("SimulationRequest", [error])


def _within(prefix: tuple[str | int, ...], error: InitErrorDetails) -> InitErrorDetails:
    """An error of a part of the request, located from the request."""
    return {**error, "loc": prefix + tuple(error["loc"])}


def _gain_count_message(count: int) -> str:
    return (
        f"the cart–pole's chain has n = {CHAIN_ORDER} states, so beta needs {CHAIN_ORDER} "
        f"gains, got {count}"
    )


def _left_out(description: str) -> Any:
    """An optional field left out of the JSON when null, so that the requests and results
    without it read as they always did."""
    return Field(None, description=description, exclude_if=lambda v: v is None)


# Positive, and no smaller than a gram or a millimetre: below that the model means nothing.
Mass = Annotated[float, Field(ge=1e-3, le=1e4, description="mass, kg")]
Length = Annotated[float, Field(ge=1e-3, le=100, description="pivot-to-centre-of-mass distance, m")]


class Plant(Strict):
    """The true cart–pole (8.71): what is simulated (see :mod:`cartpole_ftc.plant`)."""

    cart_mass: Mass = Field(2.0, description="cart mass M, kg")
    pole_mass: Mass = Field(1.0, description="pole mass m, kg")
    pole_length: Length = Field(0.5, description="pivot to pole's centre of mass l, m")
    gravity: float = Field(9.81, ge=0, le=100, description="gravitational acceleration g, m/s²")
    pole_inertia: float = Field(
        0.0, ge=0, le=1e4, description="J of the pole about its centre of mass, kg·m²; 0: a point"
    )
    cart_friction: float = Field(0.0, ge=0, le=1e4, description="viscous on the cart, N·s/m")
    cart_coulomb: float = Field(
        0.0,
        ge=0,
        le=1e4,
        description=f"Coulomb on the cart, N, smoothed as F_c·tanh(ẋ/{COULOMB_VELOCITY:g} m/s)",
    )
    pivot_friction: float = Field(0.0, ge=0, le=1e4, description="viscous at the pivot, N·m·s/rad")


class NominalModel(Strict):
    """The controller's belief about the plant; differs from it to model uncertainty."""

    cart_mass: Mass = Field(2.0, description="nominal cart mass, kg")
    pole_mass: Mass = Field(1.0, description="nominal pole mass, kg")
    pole_length: Length = Field(0.5, description="nominal l used by the normal form (8.73), m")


class Gains(Strict):
    """The gains of a balancing law: ``beta``, ``ell``, ``gamma``, ``g_hat0`` and
    ``theta_max`` belong to the adding-a-power-integrator law (8.26)–(8.27), (8.64)–(8.65);
    ``q`` and ``r`` to the LQR baseline, designed on the nominal model linearised about
    upright. Another kind's fields are ignored."""

    kind: Literal["api", "lqr"] = Field(
        "api", description="api: the chapter's law; lqr: linear baseline"
    )
    beta: Annotated[
        list[Annotated[float, Field(gt=0, le=1e6)]],
        # Exactly n, whatever the kind (the simulator derives the api law's exponents from
        # beta for every run), counted before the items so a long list is one error.
        exactly(CHAIN_ORDER, "wrong_gain_count", _gain_count_message),
    ] = Field(
        default_factory=lambda: list(DEFAULT_BETA),
        min_length=CHAIN_ORDER,
        max_length=CHAIN_ORDER,
        description="api: β1..βn, one per state of the chain (n = 4 for the cart–pole), > 0",
    )
    ell: int = Field(1, ge=1, le=50, description="api: precision parameter ℓ ≥ 1 of the q_m")
    gamma: float = Field(1.0, ge=0, le=1e6, description="api: adaptation gain γ, dĜ/dt = γ|σ|")
    g_hat0: float = Field(0.0, ge=0, le=1e6, description="api: initial adaptive gain Ĝ(0), N")
    theta_max: float = Field(
        1.5,
        gt=0,
        lt=NORMAL_FORM_LIMIT,
        description="api: the run stops as diverged when |θ| reaches this, rad",
    )
    q: list[Annotated[float, Field(ge=0, le=1e9)]] = Field(
        default_factory=lambda: [1.0, 1.0, 10.0, 1.0],
        min_length=4,
        max_length=4,
        description="lqr: diagonal of Q for [x, ẋ, θ, θ̇], in the inverse squares of their units",
    )
    r: float = Field(0.01, gt=0, le=1e9, description="lqr: weight R on the force, 1/N²")


class Swing(Strict):
    """The energy-shaping swing law (:mod:`cartpole_ftc.controllers.swingup`):
    a = sat(k_E·(E − E_0)·θ̇ cos θ) − k_x (x − x_ref) − k_v ẋ, asked of the cart through the
    model."""

    energy_gain: float = Field(
        5.0, ge=0, le=1e4, description="k_E of the energy pump, m/s² per J per rad/s"
    )
    energy_margin: float = Field(
        0.1,
        ge=-1e4,
        le=1e4,
        description="E_0, the energy the swing aims at above upright at rest (below it if "
        "negative), J; its start when energy_step > 0",
    )
    accel_limit: float = Field(
        5.0, gt=0, le=1e3, description="a_max, the bound on the pump's acceleration, m/s²"
    )
    cart_gain: float = Field(6.0, ge=0, le=1e4, description="k_x of the cart-centring spring, 1/s²")
    cart_damping: float = Field(
        4.0, ge=0, le=1e4, description="k_v of the cart-centring damper, 1/s"
    )
    energy_step: float = Field(
        0.0,
        ge=0,
        le=1e3,
        description="J added to E_0 each time the pole turns back in the upper half uncaught "
        "(the target climbs to what the true plant needs); 0: E_0 fixed",
    )


# 0.35 rad (20°): the pole is caught as the swing brings it within it (Quanser's rotary
# swing-up uses 20°, its cart lab 10°); both catch laws of the IP02 presets hold it from there
# at the speed the swing brings, inside the motor's limit, and the normal form (8.73) is
# still far from its singularity at π/2.
CATCH_ANGLE = 0.35  # rad
CATCH_HYSTERESIS = 0.25  # rad: released at 0.6 rad, past where a caught pole still returns


class Catch(Gains):
    """The balancing law of a swing-up, and when it takes over: caught when |θ| wrapped to
    (−π, π] falls below ``angle``, released back to the swing when it passes ``angle`` +
    ``hysteresis`` (the api law needs that below its theta_max)."""

    angle: float = Field(
        CATCH_ANGLE, gt=0, lt=math.pi, description="catch when |θ| wrapped is below this, rad"
    )
    hysteresis: float = Field(
        CATCH_HYSTERESIS,
        ge=0,
        lt=math.pi,
        description="release to the swing when |θ| wrapped passes angle + hysteresis, rad",
    )

    @property
    def release_angle(self) -> float:
        """|θ| at which the balancing law gives the pole back to the swing, rad."""
        return self.angle + self.hysteresis


class Controller(Gains):
    """Which control law drives the cart, its gains and an optional actuator limit.

    The gains are the balancing law's (:class:`Gains`); ``swingup`` swings the pole up with
    ``swing`` and balances it with ``catch``'s own kind and gains; ``x_ref`` and ``u_max``
    belong to all.
    """

    kind: Literal["api", "lqr", "none", "swingup"] = Field(
        "api",
        description="api: the chapter's law; lqr: linear baseline; none: u = 0; swingup: "
        "energy swing-up, then the catch controller",
    )
    x_ref: float = Field(0.0, ge=-100, le=100, description="api, lqr, swingup: cart set-point, m")
    u_max: float | None = Field(
        None, gt=0, le=1e6, description="actuator limit |u| ≤ u_max, N; null for none"
    )
    swing: Swing | None = _left_out("swingup: the energy swing law; null: its defaults")
    catch: Catch | None = _left_out("swingup: the balancing law and its switch; null: its defaults")

    @model_validator(mode="after")
    def _swing_resolved(self) -> Controller:
        """A swing-up's request holds its swing and catch in full, defaults included."""
        if self.kind == "swingup":
            self.swing = self.swing or Swing()
            self.catch = self.catch or Catch()
        return self

    @property
    def balancing(self) -> Gains:
        """The gains of the law that balances: the catch's in a swing-up, else its own."""
        return self.catch if self.catch is not None and self.kind == "swingup" else self


class InitialState(Strict):
    """State at t = 0."""

    x: float = Field(1.0, ge=-100, le=100, description="cart position, m")
    x_dot: float = Field(0.0, ge=-100, le=100, description="cart velocity, m/s")
    theta: float = Field(math.pi / 3, ge=-100, le=100, description="pole angle from upright, rad")
    theta_dot: float = Field(0.0, ge=-1000, le=1000, description="pole angular velocity, rad/s")


class Disturbance(Strict):
    """An external force added to the cart's, acting only for t_start ≤ t < t_end."""

    kind: Literal["none", "sine", "step", "noise"] = Field(
        "none",
        description="sine: A·sin(ωt + φ); step: A; noise: Gaussian, standard deviation A, "
        "held over each control period",
    )
    amplitude: float = Field(1.0, ge=-1e4, le=1e4, description="A, N")
    frequency: float = Field(2.0, ge=0, le=1e4, description="ω of the sine, rad/s")
    phase: float = Field(0.0, ge=-1e3, le=1e3, description="φ of the sine, rad")
    t_start: float = Field(0.0, ge=0, le=MAX_DURATION, description="window start, s")
    t_end: float | None = Field(
        None, ge=0, le=MAX_DURATION, description="window end, s; null for the end of the run"
    )
    seed: int = Field(
        0, ge=0, le=2**32 - 1, strict=True, description="seed of the noise generator"
    )  # strict: true and false are not seeds

    @model_validator(mode="wrap")
    @classmethod
    def _window_ordered(cls, data: Any, handler: ModelWrapValidatorHandler) -> Any:
        window = handler(data)
        if window.t_end is not None and window.t_end < window.t_start:
            error = field_error(
                ("t_end",), "window_order", "t_end must not be before t_start", window.t_end
            )
            raise ValidationError.from_exception_data(cls.__name__, [error])
        return window


class Kick(Strict):
    """A short force pulse on the cart: ``force`` for time ≤ t < time + duration, added to
    the controller's force like the disturbance (held at its mean over each control period,
    so its impulse is exactly force·duration)."""

    time: float = Field(
        ge=0,
        le=MAX_DURATION,
        description="start of the pulse, s; before the run's duration",
    )
    force: float = Field(
        ge=-MAX_KICK_FORCE,
        le=MAX_KICK_FORCE,
        description="force on the cart while the pulse acts, N; positive pushes towards +x",
    )
    duration: float = Field(
        gt=0,
        le=MAX_KICK_DURATION,
        description="length of the pulse, s (impulse = force·duration)",
    )


# The systems a request may simulate (:mod:`cartpole_ftc.systems`).
System = Literal["cartpole", "inertia_wheel"]


class SimulationRequest(Strict):
    """Everything a run depends on; a run is reproducible from this alone.

    ``preset`` names a base request; any other field given overrides the preset's.
    """

    preset: str | None = Field(None, description="name of a preset to start from")
    system: System = Field(
        "cartpole",
        description="which system is simulated: cartpole, or inertia_wheel (its plant, model, "
        "initial state and rig have fields of their own: see WheelRequest)",
        exclude_if=lambda system: system == "cartpole",  # a cart–pole's reads as it always did
    )
    plant: Plant = Field(default_factory=Plant, description="the true cart–pole (8.71), SI units")
    model: NominalModel | None = Field(
        None, description="the controller's nominal model; null means it equals the plant"
    )
    controller: Controller = Field(
        default_factory=Controller, description="the control law, its gains and u_max"
    )
    initial_state: InitialState = Field(
        default_factory=InitialState, description="the state at t = 0 (m, m/s, rad, rad/s)"
    )
    disturbance: Disturbance = Field(
        default_factory=Disturbance, description="an external force on the cart, N, in a window"
    )
    kicks: list[Kick] = Field(
        default_factory=list,
        max_length=MAX_KICKS,
        description=f"force pulses on the cart, at most {MAX_KICKS}; each adds its force "
        "(N) for time ≤ t < time + duration (s); overlapping pulses add up",
    )
    duration: float = Field(40.0, gt=0, le=MAX_DURATION, description="simulated time, s")
    control_period: float = Field(
        0.001,
        ge=MIN_CONTROL_PERIOD,
        le=MAX_CONTROL_PERIOD,
        description="sampling period Ts of the controller (zero-order hold), s",
    )
    output_period: float = Field(
        0.01,
        gt=0,
        le=10,
        description="spacing of the returned samples, s; a multiple of control_period",
    )
    rig: Rig | None = Field(
        None,
        description="the bench: track, watchdog, actuator, sensors, delay; null: the ideal one",
    )
    settling_tolerance: float = Field(
        SETTLING_TOLERANCE,
        gt=0,
        le=10,
        description="the band of settling_time: max(|x − x_ref|, |θ|) below it, m and rad "
        "(a rig's encoders cannot resolve much less than their counts)",
    )
    goals: list[Goal] = Field(
        default_factory=list,
        max_length=MAX_GOALS,
        description=f"an assignment: at most {MAX_GOALS} thresholds on the run's metrics, each "
        'as text ("saturation<0.1") or {metric, op, value}; the answer says how each fared',
        exclude_if=lambda goals: not goals,  # a request without goals reads as it always did
    )

    @model_validator(mode="wrap")
    @classmethod
    def _resolve_and_check(cls, data: Any, handler: ModelWrapValidatorHandler) -> Any:
        if isinstance(data, dict) and data.get("preset") is not None:
            data = deep_merge(_preset_overrides(data["preset"]), data)
        # The system picks the request's class: its plant, model and state are its own.
        wheel = isinstance(data, dict) and data.get("system") == "inertia_wheel"
        if cls is SimulationRequest and wheel:
            return WheelRequest.model_validate(data)
        request = handler(data)
        errors = request._cross_field_errors()
        if errors:
            raise ValidationError.from_exception_data(cls.__name__, errors)
        return request

    def _cross_field_errors(self) -> list[InitErrorDetails]:
        errors = []
        steps = self.duration / self.control_period
        if steps > MAX_CONTROL_STEPS * (1 + 1e-9):
            errors.append(
                field_error(
                    ("control_period",),
                    "too_many_steps",
                    f"duration / control_period = {steps:.0f} control steps, "
                    f"more than the limit of {MAX_CONTROL_STEPS}",
                    self.control_period,
                )
            )
        if self.control_steps < 1:
            errors.append(
                field_error(
                    ("duration",),
                    "shorter_than_a_period",
                    "duration must be at least one control_period",
                    self.duration,
                )
            )
        ratio = self.output_period / self.control_period
        if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6 * ratio:
            errors.append(
                field_error(
                    ("output_period",),
                    "not_a_multiple",
                    "output_period must be a whole multiple of control_period",
                    self.output_period,
                )
            )
        elif self.duration / self.output_period > MAX_OUTPUT_SAMPLES:
            errors.append(
                field_error(
                    ("output_period",),
                    "too_many_samples",
                    f"duration / output_period exceeds {MAX_OUTPUT_SAMPLES} samples",
                    self.output_period,
                )
            )
        errors += self._kick_errors()
        return errors + self._system_errors()

    def _system_errors(self) -> list[InitErrorDetails]:
        """The errors of fields whose rules are the system's own."""
        errors = self._friction_errors()
        if self.rig is not None:
            errors += [_within(("rig",), e) for e in self.rig.errors_at(self.control_period)]
        if self.controller.kind == "api":
            errors += self._api_errors()
        if self.controller.balancing.kind == "lqr":
            errors += self._lqr_errors()
        if self.controller.kind == "swingup":
            errors += self._catch_errors()
        return errors

    def _catch_errors(self) -> list[InitErrorDetails]:
        catch = self.controller.catch
        if catch is None or catch.kind != "api" or catch.release_angle < catch.theta_max:
            return []
        return [
            field_error(
                ("controller", "catch", "hysteresis"),
                "release_outside_normal_form",
                f"angle + hysteresis = {catch.release_angle:.4g} rad must be below the catch's "
                f"theta_max = {catch.theta_max:.4g} rad: the api law is released to the swing "
                "before the normal form (8.73) is lost",
                catch.hysteresis,
            )
        ]

    def _kick_errors(self) -> list[InitErrorDetails]:
        return [
            field_error(
                ("kicks", index, "time"),
                "kick_after_end",
                f"a kick must start before the end of the run (duration = {self.duration:g} s)",
                kick.time,
            )
            for index, kick in enumerate(self.kicks)
            if kick.time >= self.duration
        ]

    def _friction_errors(self) -> list[InitErrorDetails]:
        """Frictions so stiff that one control period is longer than the time constant they
        give (:func:`~cartpole_ftc.plant.damping_time`): RK4 would not follow them."""
        p = self.plant
        # the pole about the pivot with the cart free: the least inertia it shows, kg·m²
        pole = p.pole_inertia + p.pole_mass * p.pole_length**2 * p.cart_mass / (
            p.cart_mass + p.pole_mass
        )
        # field → (its value, the inertia it brakes, the damping it adds up to)
        dampings = {
            ("plant", "cart_friction"): (p.cart_friction, p.cart_mass, p.cart_friction),
            ("plant", "cart_coulomb"): (
                p.cart_coulomb,
                p.cart_mass,
                p.cart_coulomb / COULOMB_VELOCITY,
            ),
            ("plant", "pivot_friction"): (p.pivot_friction, pole, p.pivot_friction),
        }
        motor = self.rig.actuator if self.rig is not None else None
        if motor is not None and motor.back_emf_damping > 0:
            total = p.cart_friction + motor.back_emf_damping
            dampings["rig", "actuator", "back_emf"] = (motor.back_emf, p.cart_mass, total)
        return [
            field_error(
                loc,
                "too_stiff",
                f"this friction brakes with a time constant of {damping_time(inertia, d):.3g} "
                f"s, shorter than the control period ({self.control_period:g} s): the "
                "integrator would not follow it",
                value,
            )
            for loc, (value, inertia, d) in dampings.items()
            if damping_time(inertia, d) < self.control_period
        ]

    # What an LQR needs of the weights, said when there is no gain.
    _LQR_NEEDS = "gravity > 0) and q must weigh x"

    def _lqr_gain(self) -> np.ndarray:
        """The LQR's gain on the nominal model, as the loop will compute it."""
        nominal, ctrl = self.nominal, self.controller.balancing
        return lqr_gain(
            nominal.cart_mass,
            nominal.pole_mass,
            nominal.pole_length,
            self.plant.gravity,
            ctrl.q,
            ctrl.r,
        )

    def _lqr_errors(self) -> list[InitErrorDetails]:
        ctrl = self.controller.balancing
        where = ("controller", "catch") if self.controller.kind == "swingup" else ("controller",)
        try:
            gain = self._lqr_gain()
        except (LinAlgError, ValueError) as error:
            reason = str(error)
        else:
            if np.all(np.isfinite(gain)):
                return []
            reason = "the gain is not finite"
        return [
            field_error(
                (*where, "q"),
                "no_lqr_solution",
                f"no stabilising LQR gain for these weights and this nominal model ({reason}); "
                f"the linearised model must be controllable ({self._LQR_NEEDS}",
                ctrl.q,
            )
        ]

    def _api_errors(self) -> list[InitErrorDetails]:
        errors = []
        gains = self.controller
        theta0 = self.initial_state.theta
        if abs(theta0) >= gains.theta_max:
            errors.append(
                field_error(
                    ("initial_state", "theta"),
                    "outside_normal_form",
                    f"|theta| = {abs(theta0):.4g} rad is outside the normal form's domain "
                    f"|theta| < theta_max = {gains.theta_max:.4g} rad (8.73 is singular at ±π/2)",
                    theta0,
                )
            )
        return errors

    @property
    def nominal(self) -> NominalModel:
        """The controller's model, defaulting to the true plant's parameters."""
        if self.model is not None:
            return self.model
        return NominalModel(
            cart_mass=self.plant.cart_mass,
            pole_mass=self.plant.pole_mass,
            pole_length=self.plant.pole_length,
        )

    @property
    def control_steps(self) -> int:
        """Number of whole control periods in the run (the run ends at or before duration)."""
        return math.floor(self.duration / self.control_period * (1 + 1e-12))

    @property
    def steps_per_output(self) -> int:
        """Control periods between two returned samples."""
        return round(self.output_period / self.control_period)


class WheelRequest(SimulationRequest):
    """A request for the inertia-wheel pendulum (``system: "inertia_wheel"``): its plant,
    model, initial state and rig replace the cart–pole's; the controller's fields mean what
    they mean for the cart–pole, with the torque τ (N·m) for the force (``u_max``, Ĝ(0)) and
    q weighing (θ, θ̇, φ, φ̇); the disturbance and the kicks are torques added to the
    motor's, N·m. The settling error is max(|θ|, 0.01 s·|φ̇|), rad: the pendulum upright and
    the wheel at rest (see :mod:`cartpole_ftc.systems.inertia_wheel.loop`)."""

    system: Literal["inertia_wheel"] = Field(
        "inertia_wheel", description="the inertia-wheel (reaction-wheel) pendulum"
    )
    plant: WheelPlant = Field(
        default_factory=WheelPlant, description="the true inertia-wheel pendulum, SI units"
    )
    model: WheelModel | None = Field(
        None, description="the controller's nominal model; null means it equals the plant"
    )
    initial_state: WheelInitialState = Field(
        default_factory=WheelInitialState, description="the state at t = 0 (rad, rad/s)"
    )
    rig: WheelRig | None = Field(
        None, description="the bench: the motor's torque limit, the wheel's speed limit"
    )

    _LQR_NEEDS = "gravity > 0) and q must weigh θ and φ"

    def _system_errors(self) -> list[InitErrorDetails]:
        errors = []
        ctrl = self.controller
        if ctrl.kind == "swingup":
            errors.append(
                field_error(
                    ("controller", "kind"),
                    "no_swing_up",
                    "the inertia wheel has no swing-up: choose api, lqr or none",
                    ctrl.kind,
                )
            )
        if ctrl.x_ref != 0.0:
            errors.append(
                field_error(
                    ("controller", "x_ref"),
                    "no_set_point",
                    "x_ref is the cart's set-point; the inertia wheel is balanced at θ = 0, φ = 0",
                    ctrl.x_ref,
                )
            )
        if ctrl.kind == "api":
            errors += self._api_errors()
        if ctrl.kind == "lqr":
            errors += self._lqr_errors()
        return errors

    def _lqr_gain(self) -> np.ndarray:
        model, ctrl = self.nominal, self.controller
        return wheel_lqr.lqr_gain(
            model.pendulum_inertia,
            model.wheel_inertia,
            model.mass_moment,
            self.plant.gravity,
            ctrl.q,
            ctrl.r,
        )

    @property
    def nominal(self) -> WheelModel:
        """The controller's model, defaulting to the true plant's parameters."""
        if self.model is not None:
            return self.model
        return WheelModel(
            pendulum_inertia=self.plant.pendulum_inertia,
            wheel_inertia=self.plant.wheel_inertia,
            mass_moment=self.plant.mass_moment,
        )


# Any system's request, as a result holds it: a request's body is validated by
# SimulationRequest, which hands an inertia wheel's to WheelRequest; the documents say both.
AnyRequest = WheelRequest | SimulationRequest


def request_class(system: str) -> type[SimulationRequest]:
    """The request class of a system's requests (an unknown one's is refused as it is)."""
    return WheelRequest if system == "inertia_wheel" else SimulationRequest


TRAJECTORY_COLUMNS = ("t", "x", "x_dot", "theta", "theta_dot", *LAW_COLUMNS)
# What the controller saw, in every run with a rig (the columns of Trajectory after the above).
MEASURED_COLUMNS = ("x_measured", "theta_measured", "x_dot_estimated", "theta_dot_estimated")
# What a swing-up adds, after the above (the Trajectory's mode and energy).
SWING_COLUMNS = ("mode", "energy")


def columns_of(width: int) -> tuple[str, ...]:
    """The columns of a run's samples by their number: the trajectory's, a rig's measured
    ones (17 or 19), a swing-up's (15 or 19)."""
    measured = MEASURED_COLUMNS if width - len(TRAJECTORY_COLUMNS) in (4, 6) else ()
    swing = SWING_COLUMNS if width - len(TRAJECTORY_COLUMNS) in (2, 6) else ()
    return TRAJECTORY_COLUMNS + measured + swing


class ErrorDecade(Strict):
    """When the error max(|x − x_ref|, |θ|) last exceeded one level."""

    level: float = Field(description="error level, m and rad (1e-1 … 1e-8)")
    time: float | None = Field(
        description="last instant of the control loop at which the error was above the level, "
        "s; 0 if it never was; null if it was still above at the end or the run diverged"
    )


class SteadyRMS(Strict):
    """Root mean squares of the true state's error at the control instants of a window."""

    x: float = Field(description="RMS of x − x_ref, m")
    theta: float = Field(description="RMS of θ, rad")


class Metrics(Strict):
    """Summary numbers of one run."""

    settling_time: float | None = Field(
        description="first time after which max(|x − x_ref|, |θ|) stays below the tolerance, "
        "s; null if it never does"
    )
    settling_tolerance: float = Field(description="tolerance of settling_time, m and rad")
    peak_force: float = Field(description="max |u| of the force the cart got, N")
    control_energy: float = Field(description="∫u² dt, N²·s")
    iae_x: float = Field(description="∫|x − x_ref| dt, m·s")
    iae_theta: float = Field(description="∫|θ| dt, rad·s")
    max_cart_excursion: float = Field(description="max |x|, m")
    final_g_hat: float = Field(description="Ĝ at the end of the run, N")
    error_decades: list[ErrorDecade] = Field(
        description="for each level 1e-1 … 1e-8, the last time the error max(|x − x_ref|, |θ|) "
        "was above it, checked every control period; the differences between consecutive "
        "levels are the times per decade (shrinking: finite time; constant: exponential)"
    )
    saturation: float = Field(
        0.0,
        description="share of the control periods in which the force (controller.u_max, "
        "rig.actuator's limit) or the motor's voltage was clipped at its limit, 0 … 1",
    )
    chatter: float | None = Field(
        None,
        description="RMS of u_k − u_{k−1} over the control periods of the duration's last "
        "quarter, N; null if the run ended before it",
    )
    steady_rms: SteadyRMS | None = Field(
        None,
        description="RMS of the true x − x_ref and θ over the duration's last quarter (the "
        "floor that sensors and chattering leave); null if the run ended before it",
    )
    # A swing-up's; left out of every other run.
    swing_up_time: float | None = _left_out(
        "swingup: the time of the first catch, s; null if never caught"
    )
    catches: int | None = _left_out("swingup: how many times the balancing law took over")
    losses: int | None = _left_out("swingup: how many times it lost the pole back to the swing")
    last_catch_time: float | None = _left_out(
        "swingup: the time of the last catch, s (settling_time comes after it)"
    )


def _measured(description: str) -> Any:
    """A column of what the controller saw: left out of a run without a rig."""
    return _left_out(f"with a rig: {description}")


class Trajectory(Strict):
    """Samples every output_period, column-wise. Row k holds the state at t_k and the force
    applied over [t_k, t_k + Ts). z1..z4 (8.73) use the nominal l; they are null where
    |θ| ≥ π/2, outside the transform's domain. u_min and u_max bound the force over every
    control period of the row's output bin [t_k, t_k + output_period), so a force that
    alternates each period shows as a band instead of being aliased. A run with a rig adds
    what its controller saw: the measured positions (counted and noisy) and the velocities
    it used (true or estimated)."""

    t: list[float] = Field(description="sample times t_k, every output_period from 0, s")
    x: list[float] = Field(description="cart position x, m")
    x_dot: list[float] = Field(description="cart velocity ẋ, m/s")
    theta: list[float] = Field(description="pole angle θ from upright, rad")
    theta_dot: list[float] = Field(description="pole angular velocity θ̇, rad/s")
    z1: list[float | None] = Field(description="z1 = x + l·ln(sec θ + tan θ) (8.73), m")
    z2: list[float | None] = Field(description="z2 = ẋ + l·θ̇·sec θ (8.73), m/s")
    z3: list[float | None] = Field(description="z3 = θ (8.73), rad")
    z4: list[float | None] = Field(description="z4 = θ̇ (8.73), rad/s")
    u: list[float] = Field(
        description="the force the cart got at t_k, N: the controller's, held over "
        "[t_k, t_k + Ts), after the rig's actuator and delay (a DC motor's falls with ẋ)"
    )
    g_hat: list[float] = Field(description="adaptive gain Ĝ (8.65) at t_k, N")
    u_min: list[float] = Field(description="least u over the row's output bin, N")
    u_max: list[float] = Field(description="greatest u over the row's output bin, N")
    # Only a run with a rig has these (they would repeat x … θ̇ otherwise).
    x_measured: list[float] | None = _measured("the cart position the controller saw, m")
    theta_measured: list[float] | None = _measured("the pole angle the controller saw, rad")
    x_dot_estimated: list[float] | None = _measured("the cart velocity it used, m/s")
    theta_dot_estimated: list[float] | None = _measured("the angular velocity it used, rad/s")

    mode: list[int] | None = _left_out("swingup: 0 swinging, 1 balancing, from t_k on")
    energy: list[float] | None = _left_out(
        "swingup: the pole's energy ½(J + m l²)θ̇² + m g l (cos θ − 1), J; 0 is "
        "upright at rest, the swing's target"
    )

    def columns(self) -> tuple[str, ...]:
        """The names of the columns it holds, in order."""
        measured = () if self.x_measured is None else MEASURED_COLUMNS
        return TRAJECTORY_COLUMNS + measured + (() if self.mode is None else SWING_COLUMNS)


class WheelTrajectory(Strict):
    """An inertia-wheel run's samples every output_period, column-wise, as
    :class:`Trajectory`'s; z1..z4 of its own normal form
    (:mod:`cartpole_ftc.systems.inertia_wheel.normal_form`), null where |θ| ≥ π/2."""

    t: list[float] = Field(description="sample times t_k, every output_period from 0, s")
    theta: list[float] = Field(description="pendulum angle θ from upright, rad")
    theta_dot: list[float] = Field(description="pendulum angular velocity θ̇, rad/s")
    phi: list[float] = Field(description="wheel angle φ relative to the pendulum, rad")
    phi_dot: list[float] = Field(description="wheel speed φ̇ relative to the pendulum, rad/s")
    z1: list[float | None] = Field(description="z1 = c·(d11 θ + I_w φ), c = J_p/(m̄ g), kg·m²·s²")
    z2: list[float | None] = Field(description="z2 = c·(d11 θ̇ + I_w φ̇), kg·m²·s")
    z3: list[float | None] = Field(description="z3 = J_p·sin θ, kg·m²")
    z4: list[float | None] = Field(description="z4 = J_p·cos θ·θ̇, kg·m²/s")
    u: list[float] = Field(description="the motor's torque at t_k, held over [t_k, t_k + Ts), N·m")
    g_hat: list[float] = Field(description="adaptive gain Ĝ (8.65) at t_k, N·m")
    u_min: list[float] = Field(description="least u over the row's output bin, N·m")
    u_max: list[float] = Field(description="greatest u over the row's output bin, N·m")

    def columns(self) -> tuple[str, ...]:
        """The names of the columns it holds, in order."""
        return WHEEL_COLUMNS


# How a run ended: settled; ran its course without settling; lost (the state, or the normal
# form's domain); stopped by the rig's track end or watchdog. A swing-up that ran its course
# without settling says why when the catch law was not balancing at the end: the swing never
# brought the pole to it, or it caught the pole and lost it, never catching it again.
Status = Literal["converged", "completed", "diverged", "tripped", "never_caught", "lost"]
STATUSES: tuple[str, ...] = get_args(Status)
SWING_STATUSES = ("never_caught", "lost")  # a swing-up's only


class SimulationResult(Strict):
    """The outcome of one run."""

    status: Status = Field(
        description="converged: settled within tolerance; completed: ran its course without "
        "settling; diverged: stopped early, the state or the controller lost; tripped: stopped "
        "by the rig's track end or watchdog; a swing-up's never_caught: the swing never "
        "brought the pole within the catch angle; lost: caught, then lost back to the swing "
        "and not caught again"
    )
    reason: str | None = Field(
        description="why the run diverged, tripped, was never caught or was lost, in words"
    )
    t_end: float = Field(description="time of the last sample, s")
    metrics: Metrics = Field(description="summary numbers of the run")
    trajectory: Trajectory | WheelTrajectory = Field(
        description="the samples, column-wise (a WheelTrajectory for the inertia wheel)"
    )
    request: AnyRequest = Field(description="the fully resolved request")
    version: str = Field(description="version of cartpole-ftc that computed this")
    goals: list[GoalResult] | None = _left_out(
        "how each of the request's goals fared, in order; left out without goals"
    )

"""The inputs' table and the request they describe, read from the schema: no widgets here.

Each input edits one field of :class:`~cartpole_ftc.schema.SimulationRequest`, named by
its dotted path (``controller.beta[0]``). Its range, its description and whether it is an
integer come from the schema itself, so the page and the API cannot disagree; the unit is
written here and a test checks it against the schema's description. The request a tab
sends is its preset plus the fields that differ from it, so ``{"preset": "scenario-1"}``
stays that short until a gain is changed. Each system has its own table (a
:class:`Form`): the cart–pole's, and the inertia wheel's with its plant, its initial state
{θ, θ̇, φ, φ̇}, its rig's torque and wheel-speed limits and its torque's units (N·m);
the controller's gains are the same inputs in both. :mod:`.controls` builds the inputs from
a table; :mod:`.tab_state` turns what they hold into the tab's request.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, get_args

from pydantic import BaseModel, ValidationError

from cartpole_ftc.merge import get_path, parse_path, set_path
from cartpole_ftc.results import resolve
from cartpole_ftc.rig.schema import Rig
from cartpole_ftc.schema import (
    Catch,
    Gains,
    NominalModel,
    SimulationRequest,
    Swing,
    request_class,
)
from cartpole_ftc.systems.inertia_wheel.presets import WHEEL_RIG
from cartpole_ftc.systems.inertia_wheel.schema import WheelModel, WheelRig


@dataclass(frozen=True)
class Bounds:
    """A field's range from the schema; ``None`` means unbounded on that side."""

    low: float | None
    high: float | None
    low_open: bool = False
    high_open: bool = False
    integer: bool = False

    def text(self) -> str:
        """The range in interval notation, e.g. ``(0, 1e6]``."""
        low = "−∞" if self.low is None else number_text(self.low)
        high = "∞" if self.high is None else number_text(self.high)
        return f"{'(' if self.low_open else '['}{low}, {high}{')' if self.high_open else ']'}"


# (kind field, kinds where an input is shown); several must all hold.
Condition = tuple[str, frozenset[str]]
When = Condition | tuple[Condition, ...] | None


@dataclass(frozen=True)
class Number:
    """A number input for one request field."""

    path: str
    symbol: str
    unit: str
    step: float
    when: When = None
    system: str = "cartpole"  # whose request's schema holds the field
    hint: str | None = None  # said in place of the schema's description (a wheel's units)

    @property
    def bounds(self) -> Bounds:
        """The field's range, read from the schema."""
        return schema_bounds(self.path, self.system)

    @property
    def description(self) -> str:
        """The schema's description of the field, or what is said in its place."""
        return self.hint or schema_description(self.path, self.system)

    @property
    def label(self) -> str:
        """Symbol, unit and range, e.g. ``M [kg] [0.001, 1e4]``."""
        unit = f" [{self.unit}]" if self.unit else ""
        return f"{self.symbol}{unit} {self.bounds.text()}"


@dataclass(frozen=True)
class Toggle:
    """A checkbox that makes a nullable field ``None`` (and disables its inputs)."""

    path: str
    label: str
    none_when: bool
    numbers: tuple[str, ...]
    hint: str

    @property
    def key(self) -> str:
        """The checkbox's key among the form's values (its path is a number's too)."""
        return f"ticked:{self.path}"


@dataclass(frozen=True)
class Choice:
    """A dropdown for a literal field; ``options`` maps what is shown to the value sent."""

    path: str
    label: str
    options: dict[str, str]
    hint: str
    when: When = None


@dataclass(frozen=True)
class Section:
    """A folder of inputs, shown only ``when`` its condition holds (always if None)."""

    title: str
    items: tuple[Number | Toggle | Choice, ...]
    expanded: bool = False
    when: When = None


def optional(path: str, label: str, number: Number, hint: str) -> tuple[Toggle, Number]:
    """A part of the request that is there when ticked (null when not), with one input."""
    return Toggle(path, label, none_when=False, numbers=(number.path,), hint=hint), number


API = ("controller.kind", frozenset({"api"}))
LQR = ("controller.kind", frozenset({"lqr"}))
SET_POINT = ("controller.kind", frozenset({"api", "lqr", "swingup"}))
SWINGUP = ("controller.kind", frozenset({"swingup"}))
CATCH_API = (SWINGUP, ("controller.catch.kind", frozenset({"api"})))
CATCH_LQR = (SWINGUP, ("controller.catch.kind", frozenset({"lqr"})))
LQR_WEIGHTS = (("x", "1/m²"), ("ẋ", "s²/m²"), ("θ", "1/rad²"), ("θ̇", "s²/rad²"))
ACTING = ("disturbance.kind", frozenset({"sine", "step", "noise"}))
SINE = ("disturbance.kind", frozenset({"sine"}))
NOISE = ("disturbance.kind", frozenset({"noise"}))
FORCE = ("rig.actuator.kind", frozenset({"force"}))
MOTOR = ("rig.actuator.kind", frozenset({"dc_motor"}))
FILTERED = ("rig.sensors.velocity.kind", frozenset({"filtered_difference"}))
SENSED = (
    "rig.sensors.cart_resolution",
    "rig.sensors.angle_resolution",
    "rig.sensors.noise.x",
    "rig.sensors.noise.theta",
    "rig.sensors.seed",
    "rig.sensors.velocity.cutoff",
    "rig.sensors.velocity.damping",
)

KIND_HINT = (
    "api: adding a power integrator with adaptive Ĝ (8.64)–(8.65); lqr: LQR on "
    "the nominal model linearised upright; none: no {input}"
)


def gain_inputs(part: str, named: str, api: When, lqr: When) -> tuple[Number, ...]:
    """The inputs of a balancing law's gains (:class:`~cartpole_ftc.schema.Gains`) under
    ``part`` (the controller, or a swing-up's catch), their symbols prefixed by ``named``:
    the api law's shown ``api``, the LQR's ``lqr``."""
    return (
        *(Number(f"{part}.beta[{i}]", f"{named}β{i + 1}", "", 0.01, api) for i in range(4)),
        Number(f"{part}.ell", f"{named}ℓ", "", 1, api),
        Number(f"{part}.gamma", f"{named}γ", "", 0.1, api),
        Number(f"{part}.g_hat0", f"{named}Ĝ(0)", "N", 0.1, api),
        Number(f"{part}.theta_max", f"{named}θ_max", "rad", 0.01, api),
        *(
            Number(f"{part}.q[{i}]", f"{named}Q{name}", unit, 0.1, lqr)
            for i, (name, unit) in enumerate(LQR_WEIGHTS)
        ),
        Number(f"{part}.r", f"{named}R", "1/N²", 0.001, lqr),
    )


# The law's gains, the same fields for every system: β, ℓ and γ.
GAINS = gain_inputs("controller", "", API, LQR)[:6]


def clip_toggle(what: str) -> Toggle:
    """The controller's own clip of its input, ``u_max``."""
    return Toggle(
        "controller.u_max",
        "Actuator limit",
        none_when=False,
        numbers=("controller.u_max",),
        hint=f"Clip the {what} to |u| ≤ u_max; unticked: no limit.",
    )


# The fields of each system's nominal model, which "Model = plant" mirrors from its plant.
CARTPOLE_MODEL = tuple(NominalModel.model_fields)
WHEEL_MODEL = tuple(WheelModel.model_fields)


def model_toggle(*fields: str) -> Toggle:
    """ "Model = plant": the controller's model, null while ticked, of these fields."""
    return Toggle(
        "model",
        "Model = plant",
        none_when=True,
        numbers=tuple(f"model.{name}" for name in fields),
        hint="Ticked: the controller knows the plant exactly. Unticked: it uses the "
        "nominal values below (model uncertainty).",
    )


def disturbance_section(where: str, unit: str, phase: str) -> Section:
    """The disturbance's inputs, acting ``where`` in the input's ``unit`` (the schema's N
    said only of the cart's); ``phase`` is the phase's symbol (not φ where φ is the wheel's
    angle)."""
    said = None if unit == "N" else f"amplitude A, {unit}"
    return Section(
        f"Disturbance {where}",
        (
            Choice(
                "disturbance.kind",
                "Disturbance",
                {"none": "none", "sine": "sine", "step": "step", "noise": "noise"},
                f"sine: A·sin(ωt + {phase}); step: A; noise: Gaussian with standard deviation "
                "A, held over each control period; it acts for t_start ≤ t < t_end.",
            ),
            Number("disturbance.amplitude", "A", unit, 0.1, ACTING, hint=said),
            Number("disturbance.frequency", "ω", "rad/s", 0.1, SINE),
            Number(
                "disturbance.phase",
                phase,
                "rad",
                0.1,
                SINE,
                hint=None if phase == "φ" else f"{phase} of the sine, rad",
            ),
            Number("disturbance.t_start", "t_start", "s", 0.5, ACTING),
            Toggle(
                "disturbance.t_end",
                "Until the end",
                none_when=True,
                numbers=("disturbance.t_end",),
                hint="Ticked: the disturbance acts until the end of the run.",
            ),
            Number("disturbance.t_end", "t_end", "s", 0.5, ACTING),
            Number("disturbance.seed", "seed", "", 1, NOISE),
        ),
    )


TIMING = Section(
    "Timing",
    (
        Number("duration", "duration", "s", 1.0),
        Number("control_period", "Ts", "s", 0.0001),
        Number("output_period", "sample every", "s", 0.001),
    ),
)


SECTIONS = (
    Section(
        "Controller",
        (
            Choice(
                "controller.kind",
                "Controller",
                {
                    "api — finite-time (chapter)": "api",
                    "lqr — linear baseline": "lqr",
                    "none — u = 0": "none",
                    "swingup — swing up, then catch": "swingup",
                },
                KIND_HINT.format(input="force")
                + "; swingup: energy swing-up, then the catch's own law (the Swing-up folder).",
            ),
            *gain_inputs("controller", "", API, LQR),
            Number("controller.x_ref", "x_ref", "m", 0.1, SET_POINT),
            clip_toggle("force"),
            Number("controller.u_max", "u_max", "N", 1.0),
        ),
        expanded=True,
    ),
    Section(
        "Swing-up: swing law and catch",
        (
            Number("controller.swing.energy_gain", "k_E", "m/s² per J per rad/s", 0.5, SWINGUP),
            Number("controller.swing.energy_margin", "E₀", "J", 0.01, SWINGUP),
            Number("controller.swing.energy_step", "E₀ step", "J", 0.01, SWINGUP),
            Number("controller.swing.accel_limit", "a_max", "m/s²", 0.5, SWINGUP),
            Number("controller.swing.cart_gain", "k_x", "1/s²", 0.5, SWINGUP),
            Number("controller.swing.cart_damping", "k_v", "1/s", 0.5, SWINGUP),
            Choice(
                "controller.catch.kind",
                "Catch",
                {"api — finite-time (chapter)": "api", "lqr — linear baseline": "lqr"},
                "The law that balances the pole once |θ| (wrapped) falls below the catch "
                "angle; it gives the pole back to the swing past the angle plus the "
                "hysteresis.",
                SWINGUP,
            ),
            Number("controller.catch.angle", "catch angle", "rad", 0.01, SWINGUP),
            Number("controller.catch.hysteresis", "hysteresis", "rad", 0.01, SWINGUP),
            *gain_inputs("controller.catch", "catch ", CATCH_API, CATCH_LQR),
        ),
        when=SWINGUP,
    ),
    Section(
        "Plant (true) and controller's model",
        (
            Number("plant.cart_mass", "M", "kg", 0.1),
            Number("plant.pole_mass", "m", "kg", 0.1),
            Number("plant.pole_length", "l", "m", 0.01),
            Number("plant.gravity", "g", "m/s²", 0.01),
            model_toggle(*CARTPOLE_MODEL),
            Number("model.cart_mass", "M̂", "kg", 0.1),
            Number("model.pole_mass", "m̂", "kg", 0.1),
            Number("model.pole_length", "l̂", "m", 0.01),
        ),
    ),
    Section(
        "Initial state",
        (
            Number("initial_state.x", "x(0)", "m", 0.1),
            Number("initial_state.x_dot", "ẋ(0)", "m/s", 0.1),
            Number("initial_state.theta", "θ(0)", "rad", 0.01),
            Number("initial_state.theta_dot", "θ̇(0)", "rad/s", 0.1),
        ),
    ),
    disturbance_section("on the cart", "N", "φ"),
    Section(
        "Rig: the lab bench",
        (
            *optional(
                "rig.track",
                "End stops",
                Number("rig.track.half_length", "track ±", "m", 0.01),
                "A track of finite length: the run trips when |x| passes the end stop. "
                "Unticked: an endless rail.",
            ),
            *optional(
                "rig.angle_limit",
                "Pole watchdog",
                Number("rig.angle_limit", "angle limit", "rad", 0.01),
                "The rig's watchdog: the run trips when |θ| passes the angle limit.",
            ),
            Toggle(
                "rig.actuator",
                "Actuator",
                none_when=False,
                numbers=(
                    "rig.actuator.limit",
                    "rig.actuator.voltage_limit",
                    "rig.actuator.force_per_volt",
                    "rig.actuator.back_emf",
                ),
                hint="What drives the cart: a force limit or a DC motor. Unticked: any force "
                "the controller asks for.",
            ),
            Choice(
                "rig.actuator.kind",
                "Actuator kind",
                {"force — a force limit": "force", "dc_motor — a voltage-driven motor": "dc_motor"},
                "force: |F| ≤ limit; dc_motor: F = force_per_volt·V − back_emf·ẋ with "
                "|V| ≤ voltage_limit, the amplifier using the measured velocity.",
            ),
            Number("rig.actuator.limit", "force limit", "N", 1.0, FORCE),
            Number("rig.actuator.voltage_limit", "voltage limit", "V", 0.5, MOTOR),
            Number("rig.actuator.force_per_volt", "force per volt", "N/V", 0.01, MOTOR),
            Number("rig.actuator.back_emf", "back-EMF", "N·s/m", 0.1, MOTOR),
            Toggle(
                "rig.sensors",
                "Sensors",
                none_when=False,
                numbers=SENSED,
                hint="The controller sees encoders' counts with noise, and estimated "
                "velocities. Unticked: it sees the true state.",
            ),
            *optional(
                "rig.sensors.cart_resolution",
                "Cart encoder",
                Number("rig.sensors.cart_resolution", "cart resolution", "m", 1e-6),
                "The cart's position is counted in steps of the resolution.",
            ),
            *optional(
                "rig.sensors.angle_resolution",
                "Pole encoder",
                Number("rig.sensors.angle_resolution", "angle resolution", "rad", 1e-4),
                "The pole's angle is counted in steps of the resolution.",
            ),
            Number("rig.sensors.noise.x", "noise on x", "m", 1e-5),
            Number("rig.sensors.noise.theta", "noise on θ", "rad", 1e-4),
            Number("rig.sensors.seed", "noise seed", "", 1),
            Choice(
                "rig.sensors.velocity.kind",
                "Velocities",
                {
                    "exact — the true ones": "exact",
                    "filtered_difference — estimated": "filtered_difference",
                },
                "exact: the controller gets the true ẋ and θ̇; filtered_difference: a "
                "second-order filtered difference of the measured positions.",
            ),
            Number("rig.sensors.velocity.cutoff", "filter cutoff", "Hz", 1.0, FILTERED),
            Number("rig.sensors.velocity.damping", "filter damping ζ", "", 0.05, FILTERED),
            Number("rig.delay", "delay", "periods", 1),
        ),
    ),
    TIMING,
)
# Shown in an input while its nullable field (or the part holding it) is None: for the rig,
# a teaching bench's numbers (Quanser's IP02, see the presets).
PLACEHOLDERS: dict[str, Any] = {
    "controller.u_max": 100.0,
    "rig.track.half_length": 0.5,
    "rig.angle_limit": 0.35,
    "rig.actuator.kind": "force",
    "rig.actuator.limit": 30.0,
    "rig.actuator.voltage_limit": 10.0,
    "rig.actuator.force_per_volt": 1.72,
    "rig.actuator.back_emf": 7.7,
    "rig.sensors.cart_resolution": 22.75e-6,
    "rig.sensors.angle_resolution": 2 * math.pi / 4096,
    "rig.sensors.noise.x": 0.0,
    "rig.sensors.noise.theta": 0.0,
    "rig.sensors.seed": 0,
    "rig.sensors.velocity.kind": "exact",
    "rig.sensors.velocity.cutoff": 10.0,
    "rig.sensors.velocity.damping": 0.9,
    "rig.delay": 0,
}

WHEEL = "inertia_wheel"
WHEEL_Q = "lqr: diagonal of Q for [θ, θ̇, φ, φ̇], in the inverse squares of their units"


def wheel_number(path: str, symbol: str, unit: str, step: float) -> Number:
    """An input for a field of the inertia wheel's own request parts."""
    return Number(path, symbol, unit, step, system=WHEEL)


WHEEL_SECTIONS = (
    Section(
        "Controller",
        (
            Choice(
                "controller.kind",
                "Controller",
                {
                    "api — finite-time (chapter)": "api",
                    "lqr — linear baseline": "lqr",
                    "none — τ = 0": "none",
                },
                KIND_HINT.format(input="torque") + " (the wheel has no swing-up).",
            ),
            *GAINS,
            Number(
                "controller.g_hat0",
                "Ĝ(0)",
                "N·m",
                0.01,
                API,
                hint="api: initial adaptive gain Ĝ(0), N·m (the wheel's input is a torque)",
            ),
            Number("controller.theta_max", "θ_max", "rad", 0.01, API),
            *(
                Number(f"controller.q[{i}]", f"Q{name}", unit, 0.1, LQR, hint=WHEEL_Q)
                for i, (name, unit) in enumerate(
                    [("θ", "1/rad²"), ("θ̇", "s²/rad²"), ("φ", "1/rad²"), ("φ̇", "s²/rad²")]
                )
            ),
            Number("controller.r", "R", "1/(N·m)²", 0.001, LQR, hint="lqr: weight R on the torque"),
            clip_toggle("torque"),
            Number(
                "controller.u_max",
                "u_max",
                "N·m",
                0.01,
                hint="actuator limit |τ| ≤ u_max, N·m; null for none",
            ),
        ),
        expanded=True,
    ),
    Section(
        "Plant (true) and controller's model",
        (
            wheel_number("plant.pendulum_inertia", "J_p", "kg·m²", 1e-4),
            wheel_number("plant.wheel_inertia", "I_w", "kg·m²", 1e-6),
            wheel_number("plant.mass_moment", "m̄", "kg·m", 1e-3),
            wheel_number("plant.gravity", "g", "m/s²", 0.01),
            model_toggle(*WHEEL_MODEL),
            wheel_number("model.pendulum_inertia", "Ĵ_p", "kg·m²", 1e-4),
            wheel_number("model.wheel_inertia", "Î_w", "kg·m²", 1e-6),
            wheel_number("model.mass_moment", "m̄̂", "kg·m", 1e-3),
        ),
    ),
    Section(
        "Initial state",
        (
            wheel_number("initial_state.theta", "θ(0)", "rad", 0.01),
            wheel_number("initial_state.theta_dot", "θ̇(0)", "rad/s", 0.1),
            wheel_number("initial_state.phi", "φ(0)", "rad", 0.1),
            wheel_number("initial_state.phi_dot", "φ̇(0)", "rad/s", 1.0),
        ),
    ),
    disturbance_section("on the wheel's motor", "N·m", "phase"),
    Section(
        "Rig: the lab bench",
        (
            *optional(
                "rig.torque_limit",
                "Torque limit",
                wheel_number("rig.torque_limit", "torque limit", "N·m", 0.01),
                "The motor gives at most this torque. Unticked: any torque.",
            ),
            *optional(
                "rig.wheel_speed_limit",
                "Wheel-speed limit",
                wheel_number("rig.wheel_speed_limit", "wheel-speed limit", "rad/s", 10.0),
                "The rig trips the run when |φ̇| passes the limit. Unticked: no limit.",
            ),
        ),
    ),
    TIMING,
)
# The chosen rig of the wheel's presets (see its presets' module).
WHEEL_PLACEHOLDERS: dict[str, Any] = {
    "controller.u_max": WHEEL_RIG["torque_limit"],
    "rig.torque_limit": WHEEL_RIG["torque_limit"],
    "rig.wheel_speed_limit": WHEEL_RIG["wheel_speed_limit"],
}


@dataclass(frozen=True)
class Form:
    """One system's inputs: its sections, the placeholders of its nullable fields, the
    model's fields that mirror the plant's while "Model = plant" is ticked, and its ideal
    bench (a rig with every part unticked, sent as ``rig: null``)."""

    system: str
    sections: tuple[Section, ...]
    placeholders: dict[str, Any]
    mirrored: tuple[str, ...]
    ideal_rig: dict[str, Any]

    @cached_property
    def numbers(self) -> dict[str, Number]:
        """Every number input by its path."""
        return {i.path: i for s in self.sections for i in s.items if isinstance(i, Number)}

    @cached_property
    def toggles(self) -> dict[str, Toggle]:
        """Every checkbox by its key."""
        return {i.key: i for s in self.sections for i in s.items if isinstance(i, Toggle)}

    @cached_property
    def choices(self) -> dict[str, Choice]:
        """Every dropdown by its path."""
        return {i.path: i for s in self.sections for i in s.items if isinstance(i, Choice)}

    @cached_property
    def nulled_first(self) -> list[Toggle]:
        """Nullable parts, innermost first, so that a part is emptied after what it holds."""
        return sorted(self.toggles.values(), key=lambda toggle: -toggle.path.count("."))


CARTPOLE_FORM = Form(
    "cartpole",
    SECTIONS,
    PLACEHOLDERS,
    CARTPOLE_MODEL,
    Rig().model_dump(),
)
WHEEL_FORM = Form(
    WHEEL,
    WHEEL_SECTIONS,
    WHEEL_PLACEHOLDERS,
    WHEEL_MODEL,
    WheelRig().model_dump(),
)
FORMS = {form.system: form for form in (CARTPOLE_FORM, WHEEL_FORM)}
# The cart–pole's, by the names the page's tests know them by.
NUMBERS = CARTPOLE_FORM.numbers
TOGGLES = CARTPOLE_FORM.toggles
CHOICES = CARTPOLE_FORM.choices
NULLED_FIRST = CARTPOLE_FORM.nulled_first
IDEAL_RIG = CARTPOLE_FORM.ideal_rig


def form_of(request: SimulationRequest) -> Form:
    """The inputs of a validated request's system."""
    return FORMS[request.system]


def number_text(value: float) -> str:
    """A bound in few characters: ``0.001``, ``1e4``, ``4294967295``."""
    if float(value).is_integer() and abs(value) < 1e10:
        if abs(value) >= 1e4 and math.log10(abs(value)).is_integer():
            return f"{'-' if value < 0 else ''}1e{int(math.log10(abs(value)))}"
        return str(int(value))
    return f"{value:g}".replace("e+0", "e").replace("e-0", "e-").replace("e+", "e")


def _field(path: str, system: str = "cartpole") -> tuple[Any, list[Any], str]:
    """(annotation, metadata, description) of the schema field at ``path`` in ``system``'s
    requests."""
    model: type[BaseModel] = request_class(system)
    annotation: Any = None
    metadata: list[Any] = []
    description = ""
    for part in parse_path(path):
        if isinstance(part, int):
            item = get_args(annotation)[0]
            annotation, info = get_args(item)
            metadata = info.metadata
            continue
        info = model.model_fields[part]
        annotation, metadata, description = info.annotation, info.metadata, info.description
        nested = [a for a in (annotation, *get_args(annotation)) if _is_model(a)]
        if nested:
            model = nested[0]
    return annotation, metadata, description or ""


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def schema_bounds(path: str, system: str = "cartpole") -> Bounds:
    """The range of the field at ``path`` (of ``system``'s requests), from its
    ``Field(ge=…, lt=…)`` constraints."""
    annotation, metadata, _ = _field(path, system)
    low = high = None
    low_open = high_open = False
    for rule in metadata:
        for name in ("ge", "gt", "le", "lt"):
            value = getattr(rule, name, None)
            if value is None:
                continue
            if name in ("ge", "gt"):
                low, low_open = float(value), name == "gt"
            else:
                high, high_open = float(value), name == "lt"
    options = get_args(annotation)
    integer = annotation is int or (int in options and float not in options)
    return Bounds(low, high, low_open, high_open, integer)


def schema_description(path: str, system: str = "cartpole") -> str:
    """The schema's description of the field at ``path`` (of ``system``'s requests)."""
    return _field(path, system)[2]


def form_values(request: SimulationRequest) -> dict[str, Any]:
    """What every input of the request's system shows for a resolved request (nullable
    fields: see its form's placeholders)."""
    form = form_of(request)
    tree = request.model_dump()
    if tree["model"] is None:
        tree["model"] = request.nominal.model_dump()
    if request.system == "cartpole":
        _swing_up_parts(tree)
    values: dict[str, Any] = {}
    for path in form.numbers:
        value = get_path(tree, path)
        if value is None:
            value = form.placeholders.get(path, request.duration)
        values[path] = value
    for path in form.choices:
        value = get_path(tree, path)
        values[path] = form.placeholders[path] if value is None else value
    for key, toggle in form.toggles.items():
        values[key] = (get_path(request.model_dump(), toggle.path) is None) == toggle.none_when
    return values


def _swing_up_parts(tree: dict[str, Any]) -> None:
    """Fill a request's absent swing and catch (another controller's) with what switching to
    swingup should start from: the swing law's defaults, and a catch by the controller's own
    law and gains (an api or lqr preset's, tuned for its plant), caught at the default angle."""
    controller = tree["controller"]
    if controller.get("swing") is None:
        controller["swing"] = Swing().model_dump()
    if controller.get("catch") is None:
        own = {key: controller[key] for key in Gains.model_fields}
        kind = controller["kind"] if controller["kind"] in ("api", "lqr") else "api"
        controller["catch"] = Catch.model_validate({**own, "kind": kind}).model_dump()


def full_request(base: SimulationRequest, values: dict[str, Any]) -> dict[str, Any]:
    """The whole request (no preset) that the inputs' ``values`` describe. A hidden input
    (another kind's) whose field ``base`` leaves null stays null: it only holds a
    placeholder. A rig whose every part is unticked is the ideal bench, ``rig: null``. A
    swing-up's swing and catch are whole, as :func:`_swing_up_parts` makes them."""
    form = form_of(base)
    tree = base.model_dump(exclude={"preset"})
    if tree["model"] is None:
        tree["model"] = base.nominal.model_dump()
    if values.get("controller.kind") == "swingup" and base.system == "cartpole":
        _swing_up_parts(tree)  # whole parts, for the inputs to fill
    for path, value in values.items():
        if (path in form.choices or path in form.numbers) and _applies(form, path, tree, values):
            _open_parts(tree, path)
            set_path(tree, path, value)
    for toggle in form.nulled_first:
        if values[toggle.key] == toggle.none_when:
            set_path(tree, toggle.path, None)
    if tree["rig"] == form.ideal_rig:
        tree["rig"] = None
    return tree


def _open_parts(tree: dict[str, Any], path: str) -> None:
    """Make the null parts along ``path`` (an ideal rig's ``sensors``) empty objects, so
    that the field can be set; an unticked part is nulled again afterwards."""
    node = tree
    for part in parse_path(path)[:-1]:
        if isinstance(part, str) and node.get(part) is None:
            node[part] = {}
        node = node[part]


def _applies(form: Form, path: str, tree: dict[str, Any], values: dict[str, Any]) -> bool:
    """Whether an input's value goes into the request: it is shown, or its field is there."""
    item = form.numbers.get(path) or form.choices[path]
    return shown(item.when, values) or get_path(tree, path) is not None


def overrides(full: dict[str, Any], base: dict[str, Any]) -> dict[str, Any]:
    """The parts of ``full`` that differ from ``base``; nested objects are compared field by
    field, lists and numbers as wholes."""
    changed: dict[str, Any] = {}
    for key, value in full.items():
        before = base.get(key)
        if isinstance(value, dict) and isinstance(before, dict):
            inner = overrides(value, before)
            if inner:
                changed[key] = inner
        elif value != before:
            changed[key] = copy.deepcopy(value)
    return changed


def preset_request(preset: str, values: dict[str, Any]) -> dict[str, Any]:
    """The request to send: ``{"preset": name}`` plus what the inputs changed."""
    base = resolve({"preset": preset})
    full = full_request(base, values)
    return {"preset": preset, **overrides(full, base.model_dump(exclude={"preset"}))}


def problems(error: ValidationError) -> list[tuple[str, str]]:
    """(dotted path, message) of every refusal, in the schema's own words."""
    found = []
    for item in error.errors():
        path = ""
        for part in item["loc"]:
            path += f"[{part}]" if isinstance(part, int) else f"{'.' if path else ''}{part}"
        found.append((path, item["msg"]))
    return found


def inputs_of(path: str, form: Form = CARTPOLE_FORM) -> list[str]:
    """The inputs of ``form`` that edit the field at ``path``: itself, or its items and
    sub-fields (a refusal of ``controller.q`` as a whole concerns all four weights)."""
    if path in form.numbers or path in form.choices:
        return [path]
    edited = (*form.numbers, *form.choices)
    return [p for p in edited if p.startswith((f"{path}[", f"{path}."))]


def describe(path: str, message: str, form: Form = CARTPOLE_FORM) -> str:
    """A refusal named after the inputs a user sees, e.g. ``β1 (controller.beta[0]): …``."""
    names = []
    for found in inputs_of(path, form):
        item = form.numbers.get(found) or form.choices[found]
        names.append(item.symbol if isinstance(item, Number) else item.label)
    return f"{', '.join(names) or path} ({path}): {message}"


def shown(when: When, values: dict[str, Any]) -> bool:
    """Whether an input applies under the chosen kinds (every condition, when several)."""
    if when is None:
        return True
    conditions = (when,) if isinstance(when[0], str) else when
    return all(values[field] in kinds for field, kinds in conditions)

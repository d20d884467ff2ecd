"""The request's ``rig``: the bench between the true plant and the controller.

A rig has a track of finite length and a watchdog on the pole's angle (either trips the run),
an actuator (a force limit, or a DC motor driven by a voltage amplifier), sensors (encoders
that count, noise, velocities estimated from positions) and a delay. Every part is optional;
``rig: null`` is the ideal bench of the chapter: an endless rail, any force, the true state.
SI units: m, rad, s, N, V; the filter's cutoff in Hz (as the lab files state it).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, Literal

from pydantic import Field, ModelWrapValidatorHandler, ValidationError, model_validator
from pydantic_core import InitErrorDetails

from cartpole_ftc.strict import Strict, field_error

MAX_DELAY = 1000  # control periods


class Track(Strict):
    """The rail's end stops: the run trips when |x| exceeds ``half_length``."""

    half_length: float = Field(
        gt=0, le=100, description="the cart may travel |x| ≤ half_length, m; beyond it, tripped"
    )


class Kinded(Strict):
    """A part whose ``kind`` decides which of its optional fields it needs (``FIELDS``).
    Another kind's fields are ignored, as the controller's are, so that a preset's part
    can change its kind by the kind alone."""

    FIELDS: ClassVar[dict[str, tuple[str, ...]]] = {}

    @model_validator(mode="wrap")
    @classmethod
    def _fields_of_its_kind(cls, data: Any, handler: ModelWrapValidatorHandler) -> Any:
        part = handler(data)
        errors = [
            field_error((name,), "missing_for_kind", f"{part.kind} needs {name}", None)
            for name in cls.FIELDS[part.kind]
            if getattr(part, name) is None
        ]
        if errors:
            raise ValidationError.from_exception_data(cls.__name__, errors)
        return part


class Actuator(Kinded):
    """What turns the controller's force into the force the cart gets.

    ``force``: the force itself, clipped to ±limit. ``dc_motor``: an amplifier turns the
    controller's force F into a voltage V = (F + back_emf·ẋ_m)/force_per_volt with the
    *measured* velocity ẋ_m, clipped to ±voltage_limit; the cart then gets
    force_per_volt·V − back_emf·ẋ, with the true ẋ at every instant.
    """

    FIELDS: ClassVar[dict[str, tuple[str, ...]]] = {
        "force": ("limit",),
        "dc_motor": ("voltage_limit", "force_per_volt", "back_emf"),
    }

    kind: Literal["force", "dc_motor"] = Field(
        description="force: a force limit; dc_motor: a voltage-driven motor"
    )
    limit: float | None = Field(None, gt=0, le=1e6, description="force: |F| ≤ limit, N")
    voltage_limit: float | None = Field(
        None, gt=0, le=1e4, description="dc_motor: the amplifier's |V| ≤ voltage_limit, V"
    )
    force_per_volt: float | None = Field(
        None, gt=0, le=1e4, description="dc_motor: force on the cart per volt at stall, N/V"
    )
    back_emf: float | None = Field(
        None, ge=0, le=1e6, description="dc_motor: the motor's back-EMF damping, N·s/m"
    )

    @property
    def force_limit(self) -> float:
        """The force at the actuator's limit, N: ``limit``, or a motor's stall force
        force_per_volt·voltage_limit (braking against its back-EMF, a moving cart may get
        more)."""
        if self.kind == "force":
            return float(self.limit)
        return self.force_per_volt * self.voltage_limit

    @property
    def back_emf_damping(self) -> float:
        """The motor's damping on the cart, N·s/m (0 for a pure force)."""
        return self.back_emf if self.kind == "dc_motor" and self.back_emf else 0.0


class Velocity(Kinded):
    """How the controller gets ẋ and θ̇: the true ones, or a filtered difference of the
    measured positions, H(s) = ω² s / (s² + 2ζω s + ω²) with ω = 2π·cutoff, discretised by
    the bilinear transform (see :mod:`cartpole_ftc.rig.sensors`)."""

    FIELDS: ClassVar[dict[str, tuple[str, ...]]] = {
        "exact": (),
        "filtered_difference": ("cutoff", "damping"),
    }

    kind: Literal["exact", "filtered_difference"] = Field(
        "exact", description="exact: the true velocities; filtered_difference: estimated"
    )
    cutoff: float | None = Field(
        None, ge=1e-3, le=1e5, description="filtered_difference: the filter's cutoff, Hz"
    )
    damping: float | None = Field(
        None, ge=1e-3, le=10, description="filtered_difference: the filter's damping ratio ζ"
    )


class SensorNoise(Strict):
    """Standard deviations of Gaussian noise added to the positions before they are counted."""

    x: float = Field(0.0, ge=0, le=1, description="on the cart position, m")
    theta: float = Field(0.0, ge=0, le=1, description="on the pole angle, rad")


class Sensors(Strict):
    """What the controller sees: positions counted by encoders (an exact multiple of the
    resolution, after the noise), velocities as ``velocity`` says."""

    # No finer than a nanometre or a nanoradian: a state of 1e6 is then still a finite count.
    cart_resolution: float | None = Field(
        None, ge=1e-9, le=0.1, description="cart encoder, m per count; null: not quantised"
    )
    angle_resolution: float | None = Field(
        None, ge=1e-9, le=0.1, description="pole encoder, rad per count; null: not quantised"
    )
    noise: SensorNoise = Field(default_factory=SensorNoise, description="noise, m and rad")
    seed: int = Field(
        0, ge=0, le=2**32 - 1, strict=True, description="seed of the sensor noise"
    )  # strict: true and false are not seeds
    velocity: Velocity = Field(default_factory=Velocity, description="how ẋ and θ̇ are obtained")


class Rig(Strict):
    """A real bench: every part optional (null: ideal)."""

    track: Track | None = Field(None, description="the rail's end stops; null: endless")
    angle_limit: float | None = Field(
        None,
        gt=0,
        le=math.pi,
        description="the watchdog: the run trips when |θ| exceeds this, rad; null: none",
    )
    actuator: Actuator | None = Field(None, description="force limit or DC motor; null: ideal")
    sensors: Sensors | None = Field(None, description="encoders, noise, velocity estimates")
    delay: int = Field(
        0,
        ge=0,
        le=MAX_DELAY,
        strict=True,
        description="whole control periods between sampling the sensors and applying u",
    )

    def errors_at(self, control_period: float) -> list[InitErrorDetails]:
        """Errors of a rig that the request's control period makes unusable (located from
        the rig)."""
        sensors = self.sensors
        if sensors is None or sensors.velocity.cutoff is None:
            return []
        nyquist = 0.5 / control_period
        if sensors.velocity.cutoff < nyquist:
            return []
        return [
            field_error(
                ("sensors", "velocity", "cutoff"),
                "above_nyquist",
                f"the cutoff must be below the Nyquist frequency 1/(2·control_period) = "
                f"{nyquist:g} Hz",
                sensors.velocity.cutoff,
            )
        ]

"""The inertia-wheel pendulum's parts of a request: its plant, the controller's model, its
initial state and its rig, and its trajectory's columns.

Default parameters: the Block–Åström–Spong reaction-wheel pendulum kit (Block, Åström &
Spong, "The Reaction Wheel Pendulum", 2007), as its numbers circulate in public files: total
inertia about the pivot 4.572e-3 kg·m², wheel 2.495e-5 kg·m², total mass 0.3014 kg with its
centre 0.12 m from the pivot. SI units: kg·m², kg·m, rad, rad/s, N·m.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from cartpole_ftc.columns import LAW_COLUMNS
from cartpole_ftc.strict import Strict

KIT_TOTAL_INERTIA = 4.572e-3  # kg·m² about the pivot, the wheel included
KIT_WHEEL_INERTIA = 2.495e-5  # kg·m² about its axle
KIT_MASS_MOMENT = 0.3014 * 0.12  # kg·m: 0.3014 kg at 0.12 m
# d11 = J_p + I_w in Spong's model, so the pendulum's own part is the total less the wheel's.
KIT_PENDULUM_INERTIA = KIT_TOTAL_INERTIA - KIT_WHEEL_INERTIA

COLUMNS = ("t", "theta", "theta_dot", "phi", "phi_dot", *LAW_COLUMNS)
# The settling error is max(|θ|, WHEEL_SPEED_WEIGHT·|φ̇|): the wheel must come to rest too. A
# wheel turning at 0.1 rad/s (about 1 rpm) weighs as much as a pendulum 1 mrad off upright.
WHEEL_SPEED_WEIGHT = 0.01  # s
SETTLING_ERROR = f"max(|θ|, {WHEEL_SPEED_WEIGHT:g} s·|φ̇|)"  # the formula, as texts write it

Inertia = Annotated[float, Field(ge=1e-7, le=10.0)]
MassMoment = Annotated[float, Field(ge=1e-5, le=100.0)]


class WheelPlant(Strict):
    """The true inertia-wheel pendulum (:mod:`cartpole_ftc.systems.inertia_wheel.plant`)."""

    pendulum_inertia: Inertia = Field(
        KIT_PENDULUM_INERTIA,
        description="J_p of the pendulum about the pivot, the wheel's mass at its axle "
        "included, its own spin not, kg·m²",
    )
    wheel_inertia: Inertia = Field(
        KIT_WHEEL_INERTIA, description="I_w of the wheel about its axle, kg·m²"
    )
    mass_moment: MassMoment = Field(
        KIT_MASS_MOMENT,
        description="m̄: total mass times the pivot-to-centre-of-mass distance, kg·m",
    )
    gravity: float = Field(9.81, ge=0, le=100, description="gravitational acceleration g, m/s²")


class WheelModel(Strict):
    """The controller's belief about the inertia-wheel pendulum (its normal form's)."""

    pendulum_inertia: Inertia = Field(
        KIT_PENDULUM_INERTIA, description="nominal J_p about the pivot, kg·m²"
    )
    wheel_inertia: Inertia = Field(KIT_WHEEL_INERTIA, description="nominal I_w, kg·m²")
    mass_moment: MassMoment = Field(KIT_MASS_MOMENT, description="nominal m̄, kg·m")


class WheelInitialState(Strict):
    """The inertia-wheel pendulum's state at t = 0."""

    theta: float = Field(0.3, ge=-100, le=100, description="pendulum angle from upright, rad")
    theta_dot: float = Field(0.0, ge=-1000, le=1000, description="pendulum angular velocity, rad/s")
    phi: float = Field(
        0.0, ge=-1e4, le=1e4, description="wheel angle relative to the pendulum, rad"
    )
    phi_dot: float = Field(
        0.0, ge=-1e4, le=1e4, description="wheel speed relative to the pendulum, rad/s"
    )


class WheelRig(Strict):
    """The inertia-wheel bench: the motor's torque limit and the wheel's speed limit."""

    torque_limit: float | None = Field(
        None, gt=0, le=100, description="the motor gives |τ| ≤ torque_limit, N·m; null: any"
    )
    wheel_speed_limit: float | None = Field(
        None,
        gt=0,
        le=1e5,
        description="the run trips when |φ̇| exceeds this, rad/s; null: no limit",
    )

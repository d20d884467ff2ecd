"""The inertia-wheel pendulum, as a system: the names of its pieces for
:mod:`cartpole_ftc.systems.registry`."""

from __future__ import annotations

from cartpole_ftc.schema import WheelRequest, WheelTrajectory
from cartpole_ftc.systems.inertia_wheel.loop import run
from cartpole_ftc.systems.inertia_wheel.lqr import linearise
from cartpole_ftc.systems.inertia_wheel.normal_form import input_gain, to_normal_form
from cartpole_ftc.systems.inertia_wheel.plant import accelerations, energy
from cartpole_ftc.systems.inertia_wheel.schema import (
    COLUMNS,
    WheelInitialState,
    WheelModel,
    WheelPlant,
)

NAME = "inertia_wheel"
TITLE = "inertia-wheel pendulum"
REQUEST = WheelRequest
TRAJECTORY = WheelTrajectory
MODEL = WheelModel
# The plant's parameters the tuner's cases put at their corners, and how reports name them.
UNCERTAIN = ("pendulum_inertia", "wheel_inertia", "mass_moment")
SYMBOLS = {
    "pendulum_inertia": ("J_p", "kg·m²"),
    "wheel_inertia": ("I_w", "kg·m²"),
    "mass_moment": ("m̄", "kg·m"),
}
# The units of the metrics whose meaning is the system's: the torque's, and the wheel speed's
# where the cart–pole's metrics keep x (see :mod:`~cartpole_ftc.systems.inertia_wheel.loop`).
UNITS = {
    "force": "N m",
    "energy": "(N m)^2 s",
    "iae_x": "rad (of the wheel, ∫|phi_dot| dt)",
    "excursion": "rad/s (the wheel's peak speed)",
    "steady_x": "phi_dot {:.3g} rad/s",
}
PROBE_STATES = ("theta", "theta_dot", "phi", "phi_dot")  # the gain check's, perturbed in turn
# The gain check's words: why the ideal chain's test says little, what the true plant has.
CHAIN_COUPLING = "gravity couples z3 into ż4"
TRUE_PLANT = "its own inertias and mass moment"

__all__ = [
    "CHAIN_COUPLING",
    "COLUMNS",
    "MODEL",
    "NAME",
    "PROBE_STATES",
    "REQUEST",
    "SYMBOLS",
    "TITLE",
    "TRAJECTORY",
    "TRUE_PLANT",
    "UNCERTAIN",
    "UNITS",
    "WheelInitialState",
    "WheelModel",
    "WheelPlant",
    "accelerations",
    "energy",
    "input_gain",
    "linearise",
    "run",
    "to_normal_form",
]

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

__all__ = [
    "COLUMNS",
    "NAME",
    "REQUEST",
    "TITLE",
    "TRAJECTORY",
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

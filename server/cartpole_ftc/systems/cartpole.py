"""The cart–pole of the chapter, as a system: the names of its existing pieces.

Its physics is :mod:`cartpole_ftc.plant` ((8.71)–(8.72)), its normal form
:mod:`cartpole_ftc.normal_form` ((8.73)), its linearisation and LQR
:mod:`cartpole_ftc.controllers.lqr`, its request's parts the cart–pole's classes of
:mod:`cartpole_ftc.schema`, its closed loop :mod:`cartpole_ftc.simulator` (with the rig's
track, sensors and motor, and the swing-up). They stay where they were: this module only
names them for :mod:`cartpole_ftc.systems.registry`.
"""

from __future__ import annotations

from cartpole_ftc.controllers.lqr import linearise
from cartpole_ftc.normal_form import to_normal_form
from cartpole_ftc.plant import accelerations, energy, pole_input_gain
from cartpole_ftc.schema import (
    TRAJECTORY_COLUMNS,
    InitialState,
    NominalModel,
    Plant,
    SimulationRequest,
    Trajectory,
)
from cartpole_ftc.simulator import run

NAME = "cartpole"
TITLE = "cart–pole"
COLUMNS = TRAJECTORY_COLUMNS
REQUEST = SimulationRequest
TRAJECTORY = Trajectory

__all__ = [
    "COLUMNS",
    "NAME",
    "REQUEST",
    "TITLE",
    "TRAJECTORY",
    "InitialState",
    "NominalModel",
    "Plant",
    "accelerations",
    "energy",
    "linearise",
    "pole_input_gain",
    "run",
    "to_normal_form",
]

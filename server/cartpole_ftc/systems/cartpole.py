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
MODEL = NominalModel
# The plant's parameters the tuner's cases put at their corners, and how reports name them.
UNCERTAIN = ("cart_mass", "pole_mass", "pole_length")
SYMBOLS = {"cart_mass": ("M", "kg"), "pole_mass": ("m", "kg"), "pole_length": ("l", "m")}
# The units of the metrics whose meaning is the system's (the force's, and x's: the cart's).
UNITS = {
    "force": "N",
    "energy": "N^2 s",
    "iae_x": "m s",
    "excursion": "m",
    "steady_x": "x {:.3g} m",
}
PROBE_STATES = ("x", "x_dot", "theta", "theta_dot")  # the gain check's, perturbed in turn
# The gain check's words: why the ideal chain's test says little, what the true plant has.
CHAIN_COUPLING = "gravity couples z3 into ż2 and ż4"
TRUE_PLANT = (
    "its pole's inertia and friction included; a DC motor's back-EMF cancelled by its amplifier"
)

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

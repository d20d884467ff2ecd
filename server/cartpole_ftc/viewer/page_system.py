"""What the page says differently for each system: the input's symbol and unit, the settling
error's formula, the quantity its metrics keep in place of the cart's position, and the
presets it opens with.

The cart–pole's input is a force u on the cart (N); the inertia wheel's a torque τ on the
wheel's motor (N·m), and where the cart–pole's metrics keep the cart's position x (m) the
wheel's keep the wheel's speed φ̇ (rad/s, see :mod:`cartpole_ftc.systems.inertia_wheel.loop`).
The page's texts, charts and tables read these words from here, never by testing a system's
name themselves.
"""

from __future__ import annotations

from dataclasses import dataclass

from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.systems.inertia_wheel.schema import SETTLING_ERROR


@dataclass(frozen=True)
class PageSystem:
    """One system's words on the page."""

    name: str  # the request's ``system``
    title: str  # as a heading says it
    force: str  # the input's symbol
    force_unit: str
    error: str  # the settling error's formula
    excursion: str  # the metric kept of x: its name, ``max |x|``
    excursion_unit: str
    iae_x: str  # the integral kept of |x − x_ref|: its name
    iae_x_unit: str
    default_preset: str  # what the page opens for the system
    lqr_preset: str  # the LQR baseline a reference is simulated with


CARTPOLE = PageSystem(
    name="cartpole",
    title="cart–pole",
    force="u",
    force_unit="N",
    error="max(|x − x_ref|, |θ|)",
    excursion="max |x|",
    excursion_unit="m",
    iae_x="∫|x − x_ref| dt",
    iae_x_unit="m·s",
    default_preset="scenario-1",
    lqr_preset="lqr-baseline",
)
INERTIA_WHEEL = PageSystem(
    name="inertia_wheel",
    title="inertia-wheel pendulum",
    force="τ",
    force_unit="N·m",
    error=SETTLING_ERROR,
    excursion="max |φ̇|",
    excursion_unit="rad/s",
    iae_x="∫|φ̇| dt",
    iae_x_unit="rad",
    default_preset="wheel-catch",
    lqr_preset="wheel-lqr",
)
PAGE_SYSTEMS = {system.name: system for system in (CARTPOLE, INERTIA_WHEEL)}


def page_system(request: SimulationRequest) -> PageSystem:
    """The words for a validated request's system."""
    return PAGE_SYSTEMS[request.system]


def run_system(run: Run) -> PageSystem:
    """The words for the system a run simulated, read from its columns (a wheel's have the
    wheel's speed φ̇, a cart–pole's the cart's x)."""
    return INERTIA_WHEEL if "phi_dot" in run.columns else CARTPOLE


def is_wheel(request: SimulationRequest) -> bool:
    """Whether a request simulates the inertia-wheel pendulum."""
    return request.system == INERTIA_WHEEL.name


def is_cartpole(request: SimulationRequest) -> bool:
    """Whether a request simulates the cart–pole."""
    return request.system == CARTPOLE.name

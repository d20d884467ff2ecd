"""Every system by its name, and the one entry point that runs a request on its own.

A system is a module that names its pieces (see :mod:`cartpole_ftc.systems`): ``NAME``,
``TITLE``, ``COLUMNS`` (its trajectory's), ``REQUEST``, ``TRAJECTORY`` and ``MODEL`` (its
schema's classes), ``run`` (its closed loop, a validated request in, a
:class:`~cartpole_ftc.simulator.Run` out), ``accelerations`` and ``energy`` (its physics),
``to_normal_form`` and ``linearise``; for the analyses, ``UNCERTAIN`` (the plant fields the
tuner's cases put at their corners), ``SYMBOLS`` (how reports name them), ``PROBE_STATES``
and the gain check's words ``CHAIN_COUPLING`` and ``TRUE_PLANT``.
"""

from __future__ import annotations

from types import ModuleType

from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.systems import cartpole
from cartpole_ftc.systems.inertia_wheel import system as inertia_wheel

SYSTEMS: dict[str, ModuleType] = {module.NAME: module for module in (cartpole, inertia_wheel)}


def system_of(request: SimulationRequest) -> ModuleType:
    """The system a validated request simulates."""
    return SYSTEMS[request.system]


def system_named(request: dict) -> ModuleType:
    """The system of a request as a plain dictionary (a resolved one's dump)."""
    return SYSTEMS[request.get("system", "cartpole")]


def run(
    request: SimulationRequest, tolerance: float | None = None, stop_when_settled: bool = False
) -> Run:
    """Simulate a validated request on its system's closed loop (see
    :func:`cartpole_ftc.simulator.run` for ``tolerance`` and ``stop_when_settled``)."""
    return system_of(request).run(request, tolerance, stop_when_settled)

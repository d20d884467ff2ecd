"""Whether an analysis panel's result (a map, a Monte Carlo) still describes the tab's
settings: no viser here.

A result is *fresh* while the tab's settings are those it was run with, or those of a run it
loaded itself (a map's cell, the worst case of a Monte Carlo); any other change of the
settings makes it *stale*, and the panel says so until it is run again. Settings are
compared resolved, so that a preset name and its values spelt out are the same settings.
"""

from __future__ import annotations

from typing import Any

from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest

STALE = (
    "⚠ **Stale**: the settings have changed since this {what} was run; run it again to see them."
)


def settings(request: SimulationRequest | dict[str, Any] | None) -> dict[str, Any] | None:
    """What is compared of a request: all of it resolved, but the preset's name."""
    if request is None:
        return None
    resolved = request if isinstance(request, SimulationRequest) else resolve(request)
    return resolved.model_dump(exclude={"preset"})


class Freshness:
    """Which settings a panel's result belongs to."""

    def __init__(self) -> None:
        self.asked: dict[str, Any] | None = None  # the request of the job under way
        self.ran_with: dict[str, Any] | None = None  # the settings of the result shown
        self.loaded: dict[str, Any] | None = None  # a run the panel put into the controls

    def started(self, request: dict[str, Any]) -> None:
        """A job is asked for over ``request`` (the tab's settings; the job's own checks
        refuse it if it is invalid, so it is not resolved here)."""
        self.asked = request

    def finished(self) -> None:
        """The job's result is shown: it belongs to the settings it was started with."""
        self.ran_with, self.loaded = settings(self.asked), None

    def load(self, request: dict[str, Any]) -> None:
        """The panel loads ``request`` (one of its result's runs) into the controls."""
        self.loaded = settings(request)

    def stale(self, current: SimulationRequest | dict[str, Any] | None) -> bool:
        """Whether a result is shown and the ``current`` settings are neither its own nor
        a run it loaded (invalid settings, None, are stale too)."""
        if self.ran_with is None:
            return False
        now = settings(current)
        return now is None or now not in (self.ran_with, self.loaded)

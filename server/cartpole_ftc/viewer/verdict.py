"""The gain check's verdict line under the gains: the cart–pole's linear limit in one line.

It is redrawn with each preview (after every edit), from the closed-form polynomial of
:mod:`cartpole_ftc.analysis.gains` (microseconds), and says either "stable, slowest mode …
(τ = … s)" or "unstable, …" with the unstable roots; with a model unlike the plant it gives
the true plant's loop too. It applies to the ``api`` law only and is hidden otherwise.
"""

from __future__ import annotations

from viser import GuiApi

from cartpole_ftc.analysis.gains import linear_limit, plant_differs, verdict
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.viewer.controls import Controls

ABOVE, BELOW = "controller.beta[3]", "controller.ell"  # the line sits between β4 and ℓ


def verdict_line(request: SimulationRequest) -> str:
    """The markdown of the line for a valid ``api`` request."""
    nominal = linear_limit(request, "nominal model")
    true = linear_limit(request, "true plant") if plant_differs(request) else None
    return f"<small>Gain check — {verdict(nominal, true)}</small>"


class VerdictLine:
    """The line, placed in the controller's folder right under the last gain."""

    def __init__(self, gui: GuiApi, controls: Controls) -> None:
        above, below = controls.handles[ABOVE], controls.handles[BELOW]
        with controls.folders["Controller"]:
            self.handle = gui.add_markdown("", order=(above.order + below.order) / 2)

    def show(self, request: SimulationRequest) -> None:
        """Redraw for a validated request (hidden unless its controller is ``api``)."""
        applies = request.controller.kind == "api"
        if applies:
            line = verdict_line(request)
            if line != self.handle.content:  # unchanged lines are not sent again
                self.handle.content = line
        if applies != self.handle.visible:
            self.handle.visible = applies

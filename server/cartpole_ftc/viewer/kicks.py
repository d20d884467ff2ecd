"""Kicks from the page: a short force pulse on the cart at the playback time.

**Kick ←** and **Kick →** (and the keys ← →) add ``{"time": t, "force": ∓F, "duration":
D}`` to the request's ``kicks`` at the current playback time t (:func:`~cartpole_ftc.viewer.
tab_state.with_kick`); the session re-simulates the run with it at once and playback goes on
from t, so the student sees the controller recover. The kicked request is the tab's request
from then on: export, Copy link and the REST API all reproduce it exactly. F (N) and D (s)
are inputs, 100 N for 0.1 s at first: on scenario 1, settled, that tilts the pole by about
0.12 rad and adds about 0.19 N to Ĝ, which shows on its chart (20 N added 0.004 N).
"""

from __future__ import annotations

from collections.abc import Callable

from viser import GuiApi

from cartpole_ftc.schema import MAX_KICK_DURATION, MAX_KICK_FORCE
from cartpole_ftc.systems.inertia_wheel.presets import KICK as WHEEL_KICKED
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.page_system import INERTIA_WHEEL, PAGE_SYSTEMS
from cartpole_ftc.viewer.tab_state import TabState

DEFAULT_FORCE = 100.0  # N
DEFAULT_DURATION = 0.1  # s
LEFT, RIGHT = "Kick ←", "Kick →"  # the keys are page.js's
GROUP = "Kick the cart (← →)"  # the buttons' group
FORCE, LENGTH, CLEAR = "kick force (N)", "kick length (s)", "Clear kicks"
# The inertia wheel's: a torque on its motor, the size and length of wheel-kicked's.
WHEEL_GROUP, WHEEL_FORCE = "Kick the wheel's motor (← →)", "kick torque (N·m)"
WHEEL_KICK = (WHEEL_KICKED["force"], WHEEL_KICKED["duration"])  # N·m, s


def kicks_line(kicks: list[dict[str, float]], unit: str = "N") -> str:
    """``2 kicks: −20 N at 3.20 s, +20 N at 5.00 s`` (at most four listed; a wheel's in
    N·m)."""
    if not kicks:
        return ""
    listed = ", ".join(f"{k['force']:+g} {unit} at {k['time']:.2f} s" for k in kicks[:4])
    more = f", … {len(kicks) - 4} more" if len(kicks) > 4 else ""
    noun = "kick" if len(kicks) == 1 else "kicks"
    return f"<small>{len(kicks)} {noun} in this run: {listed}{more}.</small>"


class KickPanel:
    """The Kick buttons, the pulse's size and the list of kicks with Clear kicks."""

    def __init__(
        self, gui: GuiApi, kicked: Callable[[int], None], cleared: Callable[[], None]
    ) -> None:
        self.buttons = gui.add_button_group(GROUP, (LEFT, RIGHT))
        self.force = gui.add_number(
            FORCE,
            DEFAULT_FORCE,
            min=0.0,
            max=MAX_KICK_FORCE,
            step=1.0,
            hint=f"size of the pulse, 0 to {MAX_KICK_FORCE:g} N",
        )
        self.duration = gui.add_number(
            LENGTH,
            DEFAULT_DURATION,
            min=0.001,
            max=MAX_KICK_DURATION,
            step=0.01,
            hint=f"how long the pulse pushes, up to {MAX_KICK_DURATION:g} s",
        )
        self.listing = gui.add_markdown("")
        self.clear = gui.add_button(CLEAR, visible=False)
        self.system = "cartpole"  # whose kicks the inputs are sized for
        self.buttons.on_click(
            from_user(lambda event: kicked(-1 if event.target.value == LEFT else 1))
        )
        self.clear.on_click(from_user(lambda _: cleared()))

    def size(self) -> tuple[float, float]:
        """(force N, duration s) of the next kick."""
        return float(self.force.value), float(self.duration.value)

    def show(self, kicks: list[dict[str, float]], unit: str = "N") -> None:
        """List the request's kicks."""
        self.listing.content = kicks_line(kicks, unit)
        self.clear.visible = bool(kicks)

    def settings_changed(self, state: TabState) -> None:
        """List the kicks of the tab's request; for another system, size them for it (a
        torque on the wheel's motor in N·m, a force on the cart in N)."""
        if state.system != self.system:
            self.system = state.system
            wheel = state.system == INERTIA_WHEEL.name
            self.buttons.label = WHEEL_GROUP if wheel else GROUP
            self.force.label = WHEEL_FORCE if wheel else FORCE
            unit = PAGE_SYSTEMS[state.system].force_unit
            self.force.hint = f"size of the pulse, 0 to {MAX_KICK_FORCE:g} {unit}"
            self.force.step = 0.01 if wheel else 1.0
            self.force.precision = 2 if wheel else 0  # digits shown: viser's, from the step
            size = WHEEL_KICK if wheel else (DEFAULT_FORCE, DEFAULT_DURATION)
            self.force.value, self.duration.value = size
        self.show(state.kicks, PAGE_SYSTEMS[self.system].force_unit)

    def close(self) -> None:
        """Nothing runs for the kicks."""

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
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.tab_state import TabState

DEFAULT_FORCE = 100.0  # N
DEFAULT_DURATION = 0.1  # s
LEFT, RIGHT = "Kick ←", "Kick →"
GROUP = "Kick the cart (← →)"  # the buttons' group; the keys are page.js's
FORCE, LENGTH, CLEAR = "kick force (N)", "kick length (s)", "Clear kicks"


def kicks_line(kicks: list[dict[str, float]]) -> str:
    """``2 kicks: −20 N at 3.20 s, +20 N at 5.00 s`` (at most four listed)."""
    if not kicks:
        return ""
    listed = ", ".join(f"{k['force']:+g} N at {k['time']:.2f} s" for k in kicks[:4])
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
        self.buttons.on_click(
            from_user(lambda event: kicked(-1 if event.target.value == LEFT else 1))
        )
        self.clear.on_click(from_user(lambda _: cleared()))

    def size(self) -> tuple[float, float]:
        """(force N, duration s) of the next kick."""
        return float(self.force.value), float(self.duration.value)

    def show(self, kicks: list[dict[str, float]]) -> None:
        """List the request's kicks."""
        self.listing.content = kicks_line(kicks)
        self.clear.visible = bool(kicks)

    def settings_changed(self, state: TabState) -> None:
        """List the kicks of the tab's request."""
        self.show(state.kicks)

    def close(self) -> None:
        """Nothing runs for the kicks."""

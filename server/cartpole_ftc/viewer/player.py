"""The playback inputs of one tab: Run, Pause/Resume, Reset, speed and the time slider.

They only report what the user did; :class:`~cartpole_ftc.viewer.session.Session` decides.
Speeds are simulated seconds per wall second; the slider is simulated time in s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from viser import GuiApi, GuiEvent, Icon

from cartpole_ftc.viewer import writes
from cartpole_ftc.viewer.clock import SPEEDS
from cartpole_ftc.viewer.events import from_user


def speed_label(speed: float) -> str:
    """``0.25×``, ``1×``, ``8×``."""
    return f"{speed:g}×"


SPEED_BY_LABEL = {speed_label(speed): speed for speed in SPEEDS}


@dataclass(frozen=True)
class Actions:
    """What the player calls back; each runs on one of viser's worker threads."""

    run: Callable[[], None]
    pause: Callable[[], None]
    reset: Callable[[], None]
    speed: Callable[[float], None]
    seek: Callable[[float], None]


class Player:
    """The handles; ``time`` follows playback and moves it when dragged."""

    def __init__(self, gui: GuiApi, actions: Actions) -> None:
        self.run = gui.add_button(
            "Run", color="green", icon=Icon.PLAYER_PLAY, hint="Simulate these settings and play"
        )
        self.transport = gui.add_button_group("Playback", ("Pause", "Reset"))
        self.speed = gui.add_dropdown(
            "Speed", tuple(SPEED_BY_LABEL), initial_value=speed_label(1.0), hint="playback speed"
        )
        self.time = gui.add_slider(
            "t [s]", min=0.0, max=1.0, step=0.01, initial_value=0.0, hint="scrub through the run"
        )
        self.sought = 0.0  # s: where the user last moved the time slider
        self.run.on_click(from_user(lambda _: actions.run()))
        self.transport.on_click(from_user(lambda event: self._transport(event, actions)))
        self.speed.on_update(from_user(lambda _: actions.speed(SPEED_BY_LABEL[self.speed.value])))
        self.time.on_update(self._remember_sought)
        self.time.on_update(from_user(lambda _: actions.seek(self.sought)))

    async def _remember_sought(self, event: GuiEvent) -> None:
        """Read the slider as the user left it, when the move arrives: playback moves the
        same slider, so by the time the tab's lane handles the move it may show another
        time, and the move would be lost. And send it back at once: a playback update sent
        before the move reaches the browser after it, and where the seek then lands on the
        same time (the run's end) viser sees no change and the browser keeps the older
        time; the echo comes after every such update."""
        if event.client is not None:
            self.sought = self.time.value
            writes.resend(self.time)

    @staticmethod
    def _transport(event: GuiEvent, actions: Actions) -> None:
        if event.target.value == "Reset":
            actions.reset()
        else:
            actions.pause()

    def show_paused(self, paused: bool) -> None:
        """Label the pause button for what it will do next."""
        self.transport.options = ("Resume" if paused else "Pause", "Reset")

    def set_range(self, end: float, step: float, t: float = 0.0) -> None:
        """Let the slider span a run of ``end`` s sampled every ``step`` s, standing at ``t``."""
        self.time.step = step
        self.time.max = max(end, step)
        self.time.value = min(t, self.time.max)

    def set_enabled(self, enabled: bool) -> None:
        """Run is disabled while an input is invalid."""
        self.run.disabled = not enabled

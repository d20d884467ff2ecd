"""The playback clock of one tab: simulated time driven by wall time, speed, pause and scrub.

Times are in seconds of simulated time; ``speed`` is simulated seconds per wall second
(0.25× … 8×). The clock knows nothing of the run it plays except its last sample time.
"""

from __future__ import annotations

from dataclasses import dataclass

SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
SHORT_RUN = 1.0  # s: a run that ends sooner is played in slow motion
SHORT_RUN_WALL = 4.0  # s of wall time a short run takes to play at least


def playback_speed(chosen: float, end: float) -> float:
    """The speed to play a run ending at ``end`` s: the ``chosen`` one, or slow enough that
    a run shorter than SHORT_RUN (a divergence in a few frames) lasts SHORT_RUN_WALL."""
    if 0.0 < end < SHORT_RUN:
        return min(chosen, end / SHORT_RUN_WALL)
    return chosen


@dataclass
class Clock:
    """Where playback stands: time ``t`` in [0, ``end``], running or not."""

    end: float = 0.0
    t: float = 0.0
    speed: float = 1.0
    playing: bool = False

    @property
    def finished(self) -> bool:
        """True once the whole run has been shown."""
        return self.end > 0.0 and self.t >= self.end

    def start(self, end: float) -> None:
        """Play a run that ends at ``end`` s from its beginning."""
        self.end = max(0.0, end)
        self.t = 0.0
        self.playing = True

    def load(self, end: float) -> None:
        """A run that ends at ``end`` s is shown at t = 0, not playing; the slider spans it."""
        self.end = max(0.0, end)
        self.t = 0.0
        self.playing = False

    def stop(self) -> None:
        """Back to t = 0, not playing (the Reset button)."""
        self.t = 0.0
        self.playing = False

    def toggle_pause(self) -> None:
        """Pause a playing clock; resume a paused one that has not finished."""
        self.playing = not self.playing and not self.finished and self.end > 0.0

    def seek(self, t: float) -> None:
        """Jump to simulated time ``t`` s, clamped to the run (the time slider)."""
        self.t = min(max(0.0, t), self.end)
        if self.finished:
            self.playing = False

    def advance(self, wall_seconds: float) -> bool:
        """Move on by ``wall_seconds`` of wall time; True when this step reached the end."""
        if not self.playing:
            return False
        self.t = min(self.end, self.t + self.speed * max(0.0, wall_seconds))
        if self.t >= self.end:
            self.playing = False
            return True
        return False

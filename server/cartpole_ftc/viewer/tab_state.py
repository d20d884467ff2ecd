"""The state of one browser tab, apart from the widgets that draw it (no viser here).

What a tab holds: its request (a preset, what the inputs changed, the kicks) and that
request's validation; its runs (the *preview* of the current settings, the *recording*
loaded for playback, the *reference*); where playback stands (the clock, in simulated
seconds, and the chosen speed); what its widgets have not shown yet (``dirty``, the run the
charts are set up for, the frames until a kick's paperwork); and the simulations under way
(one preview at a time, later edits coalesced into one more; a Run's). The
:class:`~cartpole_ftc.viewer.session.Session` changes it holding :attr:`TabState.lock` and
draws it; tests drive it without a browser.
"""

from __future__ import annotations

import copy
import threading
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Any

from pydantic import ValidationError

from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.viewer.clock import Clock, playback_speed
from cartpole_ftc.viewer.form import preset_request, problems
from cartpole_ftc.viewer.page_system import page_system
from cartpole_ftc.viewer.recording import Pose, Recording

DEFAULT_PRESET = "scenario-1"
PAPERWORK_AFTER = 2  # frames a kicked run plays before the texts around it change

Problems = list[tuple[str, str]]  # (dotted path, message) of each refusal


@dataclass
class Stats:
    """What a tab has sent during its last run: frame and chart times (s, perf_counter),
    and the bytes of chart data in each chart update."""

    frames: list[float] = field(default_factory=list)
    charts: list[float] = field(default_factory=list)
    chart_bytes: list[int] = field(default_factory=list)
    chart_seconds: list[float] = field(default_factory=list)  # server time per update
    run_clicked: float = 0.0
    first_frame: float | None = None  # s from the Run click's arrival to the first frame
    kick_clicked: float = 0.0
    kicked_from: Recording | None = None  # the run a kick replaced
    first_kicked_pose: float | None = None  # s from a kick's arrival to its first new pose

    def rate(self, times: list[float]) -> float:
        """Mean rate (Hz) of the events at ``times``."""
        if len(times) < 2 or times[-1] <= times[0]:
            return 0.0
        return (len(times) - 1) / (times[-1] - times[0])

    def kick_seen(self, pose: Pose, now: float) -> None:
        """Time the first pose of a kicked run that differs from the run it replaced."""
        before = self.kicked_from
        if before is None or self.first_kicked_pose is not None:
            return
        old = before.pose(min(pose.t, before.end))
        if abs(old.x - pose.x) > 1e-12 or abs(old.theta - pose.theta) > 1e-12:
            self.first_kicked_pose = now - self.kick_clicked


def kick(t: float, direction: int, force: float, duration: float) -> dict[str, float]:
    """One kick at ``t`` s pushing towards −x (``direction`` −1) or +x (+1) with ``force`` N
    for ``duration`` s."""
    return {"time": round(t, 6), "force": direction * abs(force), "duration": duration}


def with_kick(request: dict[str, Any], added: dict[str, float]) -> dict[str, Any]:
    """A copy of ``request`` whose ``kicks`` also hold ``added``, in time order."""
    kicked = copy.deepcopy(request)
    kicked["kicks"] = sorted([*kicked.get("kicks", []), added], key=lambda k: k["time"])
    return kicked


class TabState:
    """One tab's settings, runs and playback; changed holding ``lock`` (re-entrant), which
    the session holds too while it draws them."""

    def __init__(self, preset: str = DEFAULT_PRESET) -> None:
        self.lock = threading.RLock()
        self.stopped = threading.Event()  # the tab has gone
        self.preset = preset
        self.system = PRESETS[preset].system  # whose inputs the tab shows
        self.kicks: list[dict[str, float]] = []
        self.edited: dict[str, Any] = {"preset": preset}  # what the inputs say, valid or not
        self.request: dict[str, Any] = dict(self.edited)  # the latest valid one
        self.resolved: SimulationRequest | None = resolve(self.request)  # None while invalid
        self.recording: Recording | None = None  # the run playback shows
        self.preview: Recording | None = None  # the simulation of the latest valid settings
        self.reference: Recording | None = None
        self.clock = Clock()
        self.speed = 1.0  # the chosen playback speed
        self.stats = Stats()
        self.dirty = False  # a change waits to be drawn
        self.charted: Recording | None = None  # the run the charts are set up for
        self.show_measured = False  # draw what the rig's sensors gave over the true x and θ
        self.paperwork_frames: int | None = None  # frames until a kick's paperwork is due
        self.previewing: Future[Recording] | None = None  # the preview being simulated
        self.preview_again = False  # the settings changed while it was
        self.running: Future[Recording] | None = None  # a Run's simulation, if it needs one

    # The settings ------------------------------------------------------------------------

    def current(self) -> dict[str, Any] | None:
        """The tab's request, or None while an input is invalid."""
        with self.lock:
            return None if self.resolved is None else dict(self.request)

    @property
    def modified(self) -> bool:
        """Whether the inputs or kicks differ from the preset."""
        return len(self.edited) > 1

    def choose(self, preset: str) -> SimulationRequest:
        """A preset was picked: no kicks, no run loaded; its values, for the inputs. A
        preset of another system switches the tab to it: the reference (a run of the other
        system) goes too."""
        self.preset, self.kicks, self.recording = preset, [], None
        chosen = resolve({"preset": preset})
        self._switch(chosen.system)
        return chosen

    def _switch(self, system: str) -> None:
        """Show ``system``'s inputs from now on; a reference of another system goes."""
        if system != self.system:
            self.system, self.reference, self.preview = system, None, None

    def open(self, request: dict[str, Any]) -> SimulationRequest:
        """A whole request (from the page's address, a map's cell): its preset and kicks are
        the tab's, and its system (a request without a preset of its system's: that
        system's default preset); what the inputs are to show (a request the schema
        refuses: its preset)."""
        preset = request.get("preset")
        known = preset if preset in PRESETS else DEFAULT_PRESET
        try:
            shown = resolve(request)
        except (ValueError, TypeError):  # pydantic's ValidationError is a ValueError
            shown = resolve({"preset": known})
        if PRESETS[known].system != shown.system:
            known = page_system(shown).default_preset
        self.preset = known
        self._switch(shown.system)
        self.kicks = [kick.model_dump() for kick in shown.kicks]
        return shown

    def edit(self, values: dict[str, Any]) -> Problems:
        """The inputs hold ``values`` (by request path): the request is the preset, what
        they change and the kicks; the refusals if the schema refuses it (none: it is the
        tab's request from now on)."""
        request = preset_request(self.preset, values)
        if self.kicks:
            request["kicks"] = self.kicks
        self.edited = request
        try:
            resolved = resolve(request)
        except ValidationError as error:
            self.resolved = None
            return problems(error)
        self.request, self.resolved = request, resolved
        return []

    def kicked(self, force: float, duration: float, direction: int) -> dict[str, Any] | None:
        """The request with one more kick, of ``force`` N for ``duration`` s towards −x
        (``direction`` −1) or +x (+1) at the playback time; None when there is nothing to
        kick (no run loaded, invalid settings, playback at the end)."""
        recording, t = self.recording, self.clock.t
        if self.resolved is None or recording is None or t >= self.resolved.duration:
            return None
        return with_kick(self.request, kick(t, direction, force, duration))

    def take_kick(self, request: dict[str, Any], resolved: SimulationRequest, run: Recording):
        """The kicked request is the tab's, and its run plays on from the playback time."""
        t = self.clock.t
        self.kicks = request["kicks"]
        self.edited, self.request, self.resolved = request, request, resolved
        self.recording = run
        self.clock.end = run.end
        self.clock.speed = playback_speed(self.speed, run.end)
        self.clock.playing = t < run.end
        self.paperwork_frames = PAPERWORK_AFTER

    # Playback ----------------------------------------------------------------------------

    def load(self, recording: Recording) -> None:
        """Show ``recording`` at t = 0, not playing."""
        self.recording = recording
        self.clock.load(recording.end)

    def play(self, recording: Recording) -> None:
        """Play ``recording`` from t = 0 at the chosen speed (slower for a short run)."""
        self.load(recording)
        self.clock.start(recording.end)
        self.clock.speed = playback_speed(self.speed, recording.end)

    def to_run(self) -> Recording | SimulationRequest | None:
        """What Run plays: the preview if it simulated these settings, else the settings to
        simulate (None while they are invalid)."""
        if self.resolved is None:
            return None
        preview = self.preview
        if preview is not None and preview.request == self.resolved:
            return preview
        return self.resolved

    def set_speed(self, speed: float) -> None:
        """Playback speed in simulated seconds per wall second."""
        self.speed = speed
        self.clock.speed = playback_speed(speed, self.clock.end)

    def shown_run(self) -> Run | None:
        """The loaded run once playback has shown all of it, else None."""
        recording = self.recording
        return recording.run if recording is not None and self.clock.finished else None

    def paperwork_due(self) -> bool:
        """Count a frame since a kick: True once PAPERWORK_AFTER have gone (once)."""
        if self.paperwork_frames is None:
            return False
        self.paperwork_frames -= 1
        if self.paperwork_frames >= 0:
            return False
        self.paperwork_frames = None
        return True

    # Previews ----------------------------------------------------------------------------

    def preview_wanted(self) -> SimulationRequest | None:
        """The settings to simulate for the preview now; None if none is wanted (the tab
        has gone, the settings are invalid, the preview shown is of these very settings)
        or one is under way (then one more follows, if the settings differ by then)."""
        if self.stopped.is_set() or self.resolved is None:
            return None
        if self.previewing is not None:
            self.preview_again = True
            return None
        self.preview_again = False
        if self.preview is not None and self.preview.request == self.resolved:
            return None  # an edit that came back to the settings shown, or a repeated one
        return self.resolved

    def preview_ended(self) -> bool:
        """The preview's simulation has ended; whether another is wanted."""
        self.previewing = None
        return self.preview_again

    def previewed(self, recording: Recording) -> bool:
        """Keep a preview; whether it is also to be shown in the 3D view (playback stands
        at 0, so the view shows where the new settings start)."""
        self.preview = recording
        if not self.clock.playing and self.clock.t == 0.0:
            self.load(recording)
            return True
        return False

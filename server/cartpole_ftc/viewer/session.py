"""One browser tab: its inputs, its request, its run, its playback; private to its client.

Everything is built on the tab's own ``client.gui`` and ``client.scene``, so two tabs never
see each other's cart, charts or status. A tab owns no thread:

* its frames are drawn by the server's one
  :class:`~cartpole_ftc.viewer.frames.FrameScheduler`, up to ~60 per second: the pose of
  the cart and pole inside ``client.atomic()``; at 12 Hz the live charts, the time slider
  and the status line. It is drawn only while something moves or a change waits to be shown;
* its simulations — the preview after each edit (the whole run for the new settings, in
  milliseconds) and a Run whose settings have no preview yet — run on the service's shared
  workers (``submit``). One preview at a time: edits made while it works are coalesced
  into one more simulation of the latest settings.

Nothing is drawn or simulated for it once the tab disconnects.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Any

from pydantic import ValidationError
from viser import ClientHandle

from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.service.background import JobService
from cartpole_ftc.simulator import Run
from cartpole_ftc.viewer import outcome
from cartpole_ftc.viewer.address import Address, requested
from cartpole_ftc.viewer.clock import Clock, playback_speed
from cartpole_ftc.viewer.controls import Controls
from cartpole_ftc.viewer.convergence import ConvergenceView
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.exports import Exports
from cartpole_ftc.viewer.form import describe, preset_request, problems
from cartpole_ftc.viewer.frames import FrameScheduler
from cartpole_ftc.viewer.ghost import Ghost
from cartpole_ftc.viewer.kicks import KickPanel, kick, with_kick
from cartpole_ftc.viewer.map_panel import MapPanel
from cartpole_ftc.viewer.player import Actions, Player
from cartpole_ftc.viewer.plots import CHARTS, PREVIEW, ChartSet
from cartpole_ftc.viewer.recording import Pose, Recording
from cartpole_ftc.viewer.reference import ReferencePanel, describe_run, lqr_request
from cartpole_ftc.viewer.robustness_panel import RobustnessPanel
from cartpole_ftc.viewer.scene import DESKTOP_CAMERA, CartPoleScene, camera_pose
from cartpole_ftc.viewer.tune_panel import TunePanel, tuned_request
from cartpole_ftc.viewer.verdict import VerdictLine

LOG = logging.getLogger(__name__)
CHART_PERIOD = 1.0 / 12.0  # s: charts, slider and status at 12 Hz
CHARTS_EVERY = 5  # frames per chart update at least
SLOWEST_CHARTS = 1.0  # s: charts update at least this often, however full the class
PAPERWORK_AFTER = 2  # frames a kicked run plays before the texts around it change
DEFAULT_PRESET = "scenario-1"
CONTROLS_WIDTH = 340  # px
CHARTS_WIDTH = 400  # px
BUSY = "The server is busy: press Run again in a moment."

Submit = Callable[..., "Future[Recording]"]  # submit(fn, *args) on the shared workers


@dataclass
class Stats:
    """What a tab has sent during its last run: frame and chart times (s), and the bytes of
    chart data in each chart update."""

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


def chart_interval(frame_period: float, rate: float) -> float:
    """Seconds until a playing tab's next chart update. At the full frame rate ``rate``
    (Hz), every CHARTS_EVERY frames (12 Hz at 60 Hz). When many tabs play and the shared
    budget stretches every tab's ``frame_period`` (s) by a load factor, charts stretch by
    its square: a chart update costs a few poses, and the motion is what must stay smooth,
    so the charts give way first (about once a second with 50 tabs on 2 cores)."""
    load = max(1.0, frame_period * rate)
    return min(SLOWEST_CHARTS, max(CHART_PERIOD, CHARTS_EVERY * frame_period * load))


class Session:
    """The state of one tab; drawn by ``frames``, simulated by ``submit``."""

    def __init__(
        self,
        client: ClientHandle,
        origin: str,
        frames: FrameScheduler,
        submit: Submit,
        address: str = "",
        css_width: int = 0,
        jobs: JobService | None = None,
    ) -> None:
        self.client = client
        self.frames = frames
        self.submit = submit
        self.address_given = address  # the page's address when the tab opened
        self.css_width = css_width  # px; 0 when the browser did not say
        self.jobs = jobs  # the app's background jobs, for the Map, Robustness and Tune panels
        self.panels: list[MapPanel | RobustnessPanel | TunePanel] = []  # they run jobs
        self.lock = threading.RLock()
        self.clock = Clock()
        self.stats = Stats()
        self.preset = DEFAULT_PRESET
        self.request: dict[str, Any] = {"preset": self.preset}
        self.resolved: SimulationRequest | None = resolve(self.request)
        self.recording: Recording | None = None
        self.preview: Recording | None = None
        self.dirty = False
        # What a kick changes besides the scene (texts, export, link, preview), done once the
        # kicked run's first frames are out: the browser shows the new motion first.
        self.paperwork: Callable[[], None] | None = None
        self.paperwork_frames = 0
        self.kicks: list[dict[str, float]] = []
        self.reference: Recording | None = None
        self.speed = 1.0  # the chosen playback speed
        self.charted: Recording | None = None  # the run the charts are set up for
        self.chart_due = 0.0  # perf_counter time of the next chart update
        self.stopped = threading.Event()
        self.previewing: Future[Recording] | None = None  # the preview being simulated
        self.preview_again = False  # settings changed while it was
        self.running: Future[Recording] | None = None  # a Run's simulation, if it needs one
        self._build(origin)

    def _build(self, origin: str) -> None:
        gui = self.client.gui
        gui.main_panel.dock_left()
        gui.main_panel.set_width(CONTROLS_WIDTH)
        self.preset_menu = gui.add_dropdown(
            "Preset", tuple(PRESETS), initial_value=self.preset, hint="a named starting point"
        )
        self.preset_menu.on_update(from_user(lambda _: self.pick(self.preset_menu.value)))
        self.title = gui.add_markdown(self._preset_title())
        with gui.add_folder("About this preset", expand_by_default=False):
            self.description = gui.add_markdown(PRESETS[self.preset].description)
        self.player = Player(
            gui, Actions(self.run, self.pause, self.reset, self.set_speed, self.seek)
        )
        self.kick_panel = KickPanel(gui, self.kick, self.clear_kicks)
        self.status = gui.add_markdown(outcome.READY)
        self.metrics = gui.add_markdown("")
        self.reference_panel = ReferencePanel(
            gui, self.keep_reference, self.clear_reference, self.compare_lqr
        )
        self.notice = gui.add_markdown("", visible=False)
        self.preview_text = gui.add_markdown("Preview: …")
        self.preview_chart = ChartSet(gui, (PREVIEW,), height=120)
        self.controls = Controls(gui, self.resolved, self.edited)
        self.verdict = VerdictLine(gui, self.controls)
        if self.jobs is not None:
            tab = self.client.client_id
            self.tuner = TunePanel(gui, self.jobs, tab, self.current, self.use_gains)
            self.panels.append(self.tuner)
        with gui.add_folder("Export, link and REST API", expand_by_default=False):
            self.address = Address(gui, origin)
            self.exports = Exports(gui, self.client, origin)
        panel = gui.add_panel()
        with panel.add_tab("Live plots"):
            self.charts = ChartSet(gui, CHARTS)
            gui.add_markdown(
                "Arrows in the 3D view: orange, the control force u; purple, the "
                "disturbance d while it acts. Read the charts: [About](/about)."
            )
            self.legend = gui.add_markdown("")
        with panel.add_tab("Convergence"):
            self.convergence = ConvergenceView(gui)
        if self.jobs is not None:
            self._add_analysis_tabs(panel)
        panel.dock_right()
        panel.set_width(CHARTS_WIDTH)
        self.scene = CartPoleScene(self.client.scene)
        self.ghost = Ghost(self.client.scene)
        self.exports.update(self.request, self.resolved)

    def _add_analysis_tabs(self, panel: Any) -> None:
        assert self.jobs is not None
        gui, tab, jobs = self.client.gui, self.client.client_id, self.jobs
        with panel.add_tab("Map"):
            self.map_panel = MapPanel(gui, self.client.scene, jobs, tab, self.current, self.play)
        with panel.add_tab("Robustness"):
            self.robustness = RobustnessPanel(gui, jobs, tab, self.current, self.play)
        self.panels += [self.map_panel, self.robustness]

    def _preset_title(self, modified: bool = False) -> str:
        title = f"**{PRESETS[self.preset].title}**"
        return title + (f" — *modified from `{self.preset}`*" if modified else "")

    # Lifecycle ---------------------------------------------------------------------------

    def start(self) -> None:
        """Show the default preset and ask for its preview."""
        camera = self.client.camera
        position, look_at = camera_pose(self.css_width or camera.image_width)
        if position != DESKTOP_CAMERA[0]:
            camera.position = position
            camera.look_at = look_at
        self.open_address(requested(self.address_given))
        self.reset()
        self._want_preview()

    def close(self) -> None:
        """The tab has gone: nothing is drawn, simulated or written for it afterwards."""
        self.stopped.set()
        self.frames.discard(self)
        for panel in self.panels:
            panel.close()
        with self.lock:
            pending = [f for f in (self.previewing, self.running) if f is not None]
        for future in pending:
            future.cancel()  # not started yet: dropped from the workers' queue

    # What the user does ------------------------------------------------------------------

    def open_address(self, request: dict[str, Any] | None) -> None:
        """Show the settings the page's address named (a preset, or a whole request with
        its kicks); a request the schema refuses opens its preset instead."""
        if request is None:
            self.edited()
            return
        preset = request.get("preset")
        self.preset = preset if preset in PRESETS else DEFAULT_PRESET
        self.preset_menu.value = self.preset
        self.description.content = PRESETS[self.preset].description
        try:
            shown = resolve(request)
        except (ValueError, TypeError):  # pydantic's ValidationError is a ValueError
            shown = resolve({"preset": self.preset})
        self.controls.apply(shown)
        self.kicks = [kick.model_dump() for kick in shown.kicks]
        self.edited()

    def pick(self, name: str) -> None:
        """A preset was chosen: every input takes its values, kicks go, playback resets."""
        with self.lock:
            self.preset = name
            self.kicks = []
            self.controls.apply(resolve({"preset": name}))
            self.description.content = PRESETS[name].description
            self.recording = None
            self.edited()
            self.reset()

    def current(self) -> dict[str, Any] | None:
        """The tab's request, or None while an input is invalid."""
        with self.lock:
            return None if self.resolved is None else dict(self.request)

    def play(self, request: dict[str, Any]) -> None:
        """Load a full request (a map's cell, a worst case) into the inputs and run it."""
        with self.lock:
            self.open_address(request)
            self.recording = None
        self.run()

    def edited(self) -> None:
        """An input changed: validate the request, mark refusals, ask for a preview."""
        with self.lock:
            request = preset_request(self.preset, self.controls.values())
            if self.kicks:
                request["kicks"] = self.kicks
            self.title.content = self._preset_title(len(request) > 1)
            self.kick_panel.show(self.kicks)
            self.address.show(request)
            try:
                resolved = resolve(request)
            except ValidationError as error:
                found = problems(error)
                self.controls.mark({path for path, _ in found})
                self.notice.content = outcome.invalid([describe(p, m) for p, m in found])
                self.notice.visible = True
                self.resolved = None
                self.player.set_enabled(False)
                self.exports.update(None, None)
                return
            self.controls.mark(set())
            self.notice.visible = False
            self.request, self.resolved = request, resolved
            self.player.set_enabled(True)
            self.exports.update(request, resolved)
        self._want_preview()

    def use_gains(self, fields: dict[str, Any]) -> None:
        """Tuned controller fields go into the inputs, as if typed."""
        with self.lock:
            self.controls.apply(tuned_request(self.resolved or resolve(self.request), fields))
        self.edited()

    def run(self) -> None:
        """Run: play the current settings from 0, simulated on a worker unless their
        preview has simulated them already."""
        with self.lock:
            if self.resolved is None:
                return
            self.stats = Stats(run_clicked=time.perf_counter())
            preview = self.preview
            if preview is not None and preview.request == self.resolved:
                self._play(preview)  # the preview already simulated these settings
                return
            if self.running is not None:
                self.running.cancel()  # an earlier Run's settings are not wanted any more
            try:
                self.running = future = self.submit(Recording.of, self.resolved)
            except Exception:  # the workers refuse more work from this client for now
                self.notice.content, self.notice.visible = BUSY, True
                return
        future.add_done_callback(self._ran)

    def _ran(self, future: Future[Recording]) -> None:
        """A Run's simulation has ended (on a worker): play it if it is still wanted."""
        if future.cancelled() or self.stopped.is_set():
            return
        with self.lock:
            if future is not self.running:
                return  # a newer Run or edit replaced it
            self.running = None
            try:
                recording = future.result()
            except Exception:
                LOG.exception("a run of tab %s failed", self.client.client_id)
                self.notice.content, self.notice.visible = BUSY, True
                return
            self._play(recording)  # the settings of the click, as when it ran at once

    def _play(self, recording: Recording) -> None:
        """Load ``recording`` and play it from 0 (holding the lock)."""
        self._load(recording)
        self.clock.start(recording.end)
        self.clock.speed = playback_speed(self.speed, recording.end)
        self.player.show_paused(False)
        self.metrics.content = ""
        self._redraw()

    def kick(self, direction: int) -> None:
        """Kick ← (−1) or → (+1) at the playback time: re-simulate the run with the pulse
        and play on from there."""
        with self.lock:
            recording, t = self.recording, self.clock.t
            if self.resolved is None or recording is None or t >= self.resolved.duration:
                return
            self.stats.kick_clicked = time.perf_counter()
            self.stats.kicked_from, self.stats.first_kicked_pose = recording, None
            force, duration = self.kick_panel.size()
            request = with_kick(self.request, kick(t, direction, force, duration))
            try:
                resolved = resolve(request)
            except ValidationError as error:
                self.notice.content = outcome.invalid([describe(p, m) for p, m in problems(error)])
                self.notice.visible = True
                return
        kicked = self._simulate(resolved)
        with self.lock:
            if kicked is None or self.recording is not recording:
                return  # refused, or another run was loaded meanwhile
            self.kicks = request["kicks"]
            self.request, self.resolved = request, resolved
            self._load(kicked, keep_time=True)
            self.clock.end = kicked.end
            self.clock.speed = playback_speed(self.speed, kicked.end)
            self.clock.playing = t < kicked.end
            self.paperwork, self.paperwork_frames = self._kick_paperwork, PAPERWORK_AFTER
            self._redraw()

    def _kick_paperwork(self) -> None:
        """The rest of a kick, once its run plays: controls, texts, export, link, preview."""
        self.player.show_paused(not self.clock.playing)
        self.metrics.content = ""
        self.kick_panel.show(self.kicks)
        self.title.content = self._preset_title(True)
        self.address.show(self.request)
        self.exports.update(self.request, self.resolved)
        self._want_preview()

    def _simulate(self, resolved: SimulationRequest) -> Recording | None:
        """Simulate on the shared workers and wait (on this tab's lane, holding no lock);
        None, with a notice, if the workers refuse this client's work for now."""
        try:
            return self.submit(Recording.of, resolved).result()
        except Exception:
            with self.lock:
                self.notice.content, self.notice.visible = BUSY, True
            return None

    def clear_kicks(self) -> None:
        """Drop the request's kicks (the next Run plays the settings without them)."""
        with self.lock:
            self.kicks = []
        self.edited()

    def keep_reference(self) -> None:
        """Pin the loaded run (or, before any Run, these settings' run) as the reference."""
        with self.lock:
            recording = self.recording or self.preview
            if recording is not None:
                self._set_reference(recording)

    def compare_lqr(self) -> None:
        """Simulate these settings under LQR and make that run the reference."""
        with self.lock:
            resolved = self.resolved
        if resolved is None:
            return
        reference = self._simulate(resolve(lqr_request(resolved)))
        if reference is not None:
            self._set_reference(reference)

    def clear_reference(self) -> None:
        """No reference any more."""
        self._set_reference(None)

    def _set_reference(self, reference: Recording | None) -> None:
        with self.lock:
            self.reference = reference
            if reference is not None:
                self.ghost.set_pole_length(reference.request.plant.pole_length)
            self.charted = None  # the charts reload with (or without) the overlay
            shown = self.recording.run if self.recording and self.clock.finished else None
            self._compare(shown)
            self._redraw()

    def pause(self) -> None:
        """Pause or resume playback."""
        with self.lock:
            self.clock.toggle_pause()
            self.player.show_paused(not self.clock.playing and not self.clock.finished)
            self._redraw()

    def reset(self) -> None:
        """Back to t = 0 of the loaded run, or to the initial state of the settings."""
        with self.lock:
            self.clock.stop()
            self.player.show_paused(False)
            if self.recording is None and self.resolved is not None:
                self._load(Recording.of(self.resolved))  # where these settings start
            self.status.content = outcome.READY
            self.metrics.content = ""
            self._redraw()

    def set_speed(self, speed: float) -> None:
        """Playback speed in simulated seconds per wall second."""
        with self.lock:
            self.speed = speed
            self.clock.speed = playback_speed(speed, self.clock.end)

    def seek(self, t: float) -> None:
        """The time slider moved to ``t`` s."""
        with self.lock:
            if self.recording is None:
                return
            self.clock.seek(t)
            self._redraw()

    # Drawing -----------------------------------------------------------------------------

    def _redraw(self) -> None:
        """Show the current state at once (and keep drawing while it plays)."""
        self.dirty = True
        if not self.stopped.is_set():
            self.frames.wake(self)

    def frame(self, wall_seconds: float) -> bool:
        """One frame (called by the scheduler); True while there is more to draw."""
        if self.stopped.is_set():
            return False
        if not self.lock.acquire(blocking=False):
            return True  # busy with an event of its own: drawn at its next turn
        try:
            self._frame(wall_seconds)
            return self.clock.playing or self.dirty or self.paperwork is not None
        finally:
            self.lock.release()

    def _load(self, recording: Recording, keep_time: bool = False) -> None:
        """Put a run in the 3D view at t = 0 (or, for a kicked run, where playback stands);
        the charts follow with the next chart update, so that the first pose of a run
        reaches the browser first. The slider spans the new run at once."""
        self.recording = recording
        if not keep_time:
            self.clock.load(recording.end)
        with self.client.atomic():
            self.scene.load(recording)
            if keep_time:
                self.scene.show(recording.pose(self.clock.t))
        self.chart_due = time.perf_counter() + CHART_PERIOD

    def _chart_run(self, recording: Recording) -> None:
        """Point the charts, the slider and the arrow legend at a new run."""
        self.charted = recording
        with self.client.atomic():
            self.charts.load(recording, self.reference)
            self.convergence.load(recording, self.reference)
        self._compare(None)
        self.player.set_range(recording.end, recording.request.output_period, self.clock.t)
        self.legend.content = (
            f"Arrow scale: u, 1 m ≙ {self.scene.force_scale:g} N; "
            f"d, 1 m ≙ {self.scene.disturbance_scale:g} N."
        )

    def _frame(self, wall_seconds: float) -> None:
        """Advance the clock and draw what changed."""
        with self.lock:
            recording = self.recording
            ended = self.clock.advance(wall_seconds)
            self._paperwork_due()
            if recording is None or not (self.clock.playing or ended or self.dirty):
                return
            dirty, self.dirty = self.dirty, False
            t = self.clock.t
            pose = recording.pose(t)
            reference = self.reference
            now = time.perf_counter()
            with self.client.atomic():  # one websocket message for the whole frame
                self.scene.show(pose)
                self.ghost.show(reference.pose(min(t, reference.end)) if reference else None)
                self._failure_cue(recording, pose)
                if ended or now >= self.chart_due or (dirty and not self.clock.playing):
                    self.chart_due = now + chart_interval(self.frames.period(), self.frames.rate)
                    self._charts(recording, t, now)
            # Sent now rather than at the end of viser's 1/60 s message window: a click's
            # first pose reaches the browser up to a window sooner; a frame is one message
            # either way.
            self.client.flush()
            if not self.stats.frames and self.stats.run_clicked:
                self.stats.first_frame = now - self.stats.run_clicked
            self._kick_seen(pose, now)
            self.stats.frames.append(now)

    def _paperwork_due(self) -> None:
        """Count the frames since a kick; do its paperwork once PAPERWORK_AFTER have gone."""
        if self.paperwork is None:
            return
        self.paperwork_frames -= 1
        if self.paperwork_frames < 0:
            paperwork, self.paperwork = self.paperwork, None
            paperwork()

    def _compare(self, run: Run | None) -> None:
        """The reference table: the reference alone, or beside ``run`` once it has played."""
        reference = self.reference
        named = "" if reference is None else describe_run(reference.request)
        self.reference_panel.show(run, reference.run if reference else None, named)

    def _failure_cue(self, recording: Recording, pose: Pose) -> None:
        """At the end of a diverged run, the pole turns red and a marker shows where."""
        run = recording.run
        if run.status == "diverged" and self.clock.finished:
            self.scene.show_failure(pose, f"diverged at t = {run.stop_time:.3g} s")
        else:
            self.scene.show_failure(None)

    def _kick_seen(self, pose: Pose, now: float) -> None:
        """Time the first pose of a kicked run that differs from the run it replaced."""
        before = self.stats.kicked_from
        if before is None or self.stats.first_kicked_pose is not None:
            return
        old = before.pose(min(pose.t, before.end))
        if abs(old.x - pose.x) > 1e-12 or abs(old.theta - pose.theta) > 1e-12:
            self.stats.first_kicked_pose = now - self.stats.kick_clicked

    def _charts(self, recording: Recording, t: float, now: float) -> None:
        if self.charted is not recording:
            self._chart_run(recording)
        started = time.perf_counter()
        with self.client.atomic():
            sent = self.charts.show(recording, t) + self.convergence.show(recording, t)
        self.stats.chart_seconds.append(time.perf_counter() - started)
        self.stats.chart_bytes.append(sent)
        self.stats.charts.append(now)
        self.player.time.value = round(t, 6)
        if self.clock.finished:
            self.status.content = outcome.final_outcome(recording.run)
            self.metrics.content = outcome.metrics_line(recording.run)
            self.player.show_paused(False)
            self._compare(recording.run)
        elif self.clock.playing or self.clock.t > 0:
            slow = self.clock.speed if self.clock.speed < self.speed else None
            self.status.content = outcome.playing(t, recording.end, not self.clock.playing, slow)

    # Previews ----------------------------------------------------------------------------

    def _want_preview(self) -> None:
        """Simulate the current settings for the preview, once the one in progress (if any)
        has ended: edits meanwhile collapse into one simulation of the latest settings."""
        with self.lock:
            if self.stopped.is_set() or self.resolved is None:
                return
            if self.previewing is not None:
                self.preview_again = True
                return
            self.preview_again = False
            try:
                self.previewing = future = self.submit(Recording.of, self.resolved)
            except Exception:  # refused for now: the next edit asks again
                self.preview_text.content = "Preview: the server is busy; edit to retry."
                return
        future.add_done_callback(self._previewed)

    def _previewed(self, future: Future[Recording]) -> None:
        """A preview's simulation has ended (on a worker): show it, then the next one."""
        with self.lock:
            self.previewing = None
            again = self.preview_again
        if future.cancelled() or self.stopped.is_set():
            return
        try:
            self._preview(future.result())
        except Exception:  # the next edit asks again
            LOG.exception("a preview of tab %s failed", self.client.client_id)
        if again:
            self._want_preview()

    def _preview(self, recording: Recording) -> None:
        """Show a simulation of the settings in the preview chart."""
        with self.lock:
            if self.stopped.is_set():
                return
            self.verdict.show(recording.request)
            self.preview = recording
            self.preview_chart.load(recording)
            self.preview_chart.show(recording, recording.end)
            self.preview_text.content = outcome.preview_line(recording.run)
            if not self.clock.playing and self.clock.t == 0.0:
                self._load(recording)  # the 3D view shows where the new settings start
                self._redraw()

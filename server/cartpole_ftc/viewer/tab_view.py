"""What follows playback in one tab, drawn frame by frame from its
:class:`~cartpole_ftc.viewer.tab_state.TabState`: the cart–pole and the reference's ghost in
3D (or the inertia-wheel pendulum, for a run of it: the scene of the loaded run's system is
shown, the other hidden, and the camera frames it), the live charts and the convergence
view, the time slider and the outcome lines.

The server's one :class:`~cartpole_ftc.viewer.frames.FrameScheduler` draws a playing tab up
to ~60 times a second (through its session): the pose of the cart and pole inside
``client.atomic()``, one websocket message per frame; at 12 Hz, fewer when a full class
stretches the frames, the live charts, the slider and the status line. A run just loaded
shows its first pose at once and its charts at the next chart update, so that the pose of a
click reaches the browser first.
"""

from __future__ import annotations

import time
from typing import Any

from viser import ClientHandle, GuiApi

from cartpole_ftc.simulator import Run
from cartpole_ftc.viewer import outcome, swing_up
from cartpole_ftc.viewer.convergence import ConvergenceView
from cartpole_ftc.viewer.frames import FrameScheduler
from cartpole_ftc.viewer.ghost import Ghost
from cartpole_ftc.viewer.page_system import is_cartpole
from cartpole_ftc.viewer.player import Player
from cartpole_ftc.viewer.plots import CHARTS, ChartSet
from cartpole_ftc.viewer.recording import Pose, Recording
from cartpole_ftc.viewer.reference import ReferencePanel, describe_run
from cartpole_ftc.viewer.scene import CartPoleScene, camera_pose, stop_hit
from cartpole_ftc.viewer.tab_state import TabState
from cartpole_ftc.viewer.wheel_scene import WHEEL_DESKTOP_CAMERA, WHEEL_PHONE_CAMERA, WheelScene

CHART_PERIOD = 1.0 / 12.0  # s: charts, slider and status at 12 Hz
CHARTS_EVERY = 5  # frames per chart update at least
SLOWEST_CHARTS = 1.0  # s: charts update at least this often, however full the class


def chart_interval(frame_period: float, rate: float) -> float:
    """Seconds until a playing tab's next chart update. At the full frame rate ``rate``
    (Hz), every CHARTS_EVERY frames (12 Hz at 60 Hz). When many tabs play and the shared
    budget stretches every tab's ``frame_period`` (s) by a load factor, charts stretch by
    its square: a chart update costs a few poses, and the motion is what must stay smooth,
    so the charts give way first (about once a second with 50 tabs on 2 cores)."""
    load = max(1.0, frame_period * rate)
    return min(SLOWEST_CHARTS, max(CHART_PERIOD, CHARTS_EVERY * frame_period * load))


class TabView:
    """The widgets that follow one tab's playback; the player, the outcome lines and the
    reference table are the session's, drawn here too."""

    def __init__(
        self,
        client: ClientHandle,
        state: TabState,
        frames: FrameScheduler,
        player: Player,
        reference_panel: ReferencePanel,
        lines: tuple[Any, Any],
        css_width: int = 0,
    ) -> None:
        self.client, self.state, self.frames = client, state, frames
        self.player, self.reference_panel = player, reference_panel
        self.status, self.metrics = lines  # the outcome and metrics markdown
        self.css_width = css_width  # px; 0 when the browser did not say
        self.scenes: dict[str, CartPoleScene | WheelScene] = {
            "cartpole": CartPoleScene(client.scene),
            "inertia_wheel": WheelScene(client.scene),
        }
        self.system = "cartpole"  # the system whose scene is shown
        self.ghost = Ghost(client.scene)
        self.chart_due = 0.0  # perf_counter time of the next chart update

    @property
    def scene(self) -> CartPoleScene | WheelScene:
        """The scene of the system shown."""
        return self.scenes[self.system]

    def _show_system(self, system: str) -> None:
        """Show ``system``'s scene (hide the other's) and frame it with the camera."""
        if system == self.system:
            return
        self.system = system
        for name, scene in self.scenes.items():
            scene.set_visible(name == system)
        self.arrows.visible = system == "cartpole"
        camera = self.client.camera
        cameras = () if system == "cartpole" else (WHEEL_DESKTOP_CAMERA, WHEEL_PHONE_CAMERA)
        camera.position, camera.look_at = camera_pose(
            self.css_width or camera.image_width, *cameras
        )

    def add_charts(self, gui: GuiApi, panel: Any) -> None:
        """The Live plots and Convergence tabs of the right-hand ``panel``."""
        with panel.add_tab("Live plots"):
            self.measured = gui.add_checkbox(
                "Draw what the sensors measured",
                False,
                disabled=True,
                hint="On a rig with sensors: the encoders' x and θ (counted, with their "
                "noise), thin and dark, over the true ones. The controller sees only these.",
            )
            self.charts = ChartSet(gui, CHARTS)
            self.arrows = gui.add_markdown(
                "Arrows in the 3D view: orange, the control force u; purple, the "
                "disturbance d while it acts. Read the charts: [About](/about)."
            )
            self.legend = gui.add_markdown("")
        with panel.add_tab("Convergence"):
            self.convergence = ConvergenceView(gui)

    def loaded(self, recording: Recording, keep_time: bool = False) -> None:
        """A run was just loaded: show it at t = 0 (or, for a kicked run, where playback
        stands); its charts follow with the next chart update."""
        with self.client.atomic():
            self._show_system(recording.request.system)
            self.scene.load(recording)
            if keep_time:
                self.scene.show(recording.pose(self.state.clock.t))
        self.chart_due = time.perf_counter() + CHART_PERIOD

    def set_reference(self, reference: Recording | None) -> None:
        """The reference changed: the ghost's pole, the table, and charts reloaded with (or
        without) its overlay."""
        if reference is not None and is_cartpole(reference.request):
            self.ghost.set_pole_length(reference.request.plant.pole_length)
        self.state.charted = None
        self.compare(self.state.shown_run())

    def set_measured(self, shown: bool) -> None:
        """Draw (or stop drawing) the measured states: the charts are set up again."""
        self.state.show_measured = shown
        self.state.charted = None

    def compare(self, run: Run | None) -> None:
        """The reference table: the reference alone, or beside ``run`` once it has played."""
        reference = self.state.reference
        named = "" if reference is None else describe_run(reference.request)
        self.reference_panel.show(run, reference.run if reference else None, named)

    def draw(self, ended: bool) -> None:
        """Draw the frame of the clock's time (``ended``: this step reached the run's end),
        if anything changed; called by the session holding the state's lock."""
        state, clock = self.state, self.state.clock
        recording = state.recording
        if recording is None or not (clock.playing or ended or state.dirty):
            return
        dirty, state.dirty = state.dirty, False
        t = clock.t
        pose = recording.pose(t)
        reference = state.reference
        now = time.perf_counter()
        try:
            with self.client.atomic():  # one websocket message for the whole frame
                self.scene.show(pose)
                ghosted = reference is not None and is_cartpole(reference.request)
                self.ghost.show(reference.pose(min(t, reference.end)) if ghosted else None)
                self._failure_cue(recording, pose)
                if ended or now >= self.chart_due or (dirty and not clock.playing):
                    self.chart_due = now + chart_interval(self.frames.period(), self.frames.rate)
                    self._charts(recording, t, now)
        except Exception:
            # The step that reached the end happens once: a frame that failed is drawn
            # again at the next turn, or the run's outcome would never be shown.
            state.dirty = True
            raise
        # Sent now rather than at the end of viser's 1/60 s message window: a click's first
        # pose reaches the browser up to a window sooner; a frame is one message either way.
        self.client.flush()
        stats = state.stats
        if not stats.frames and stats.run_clicked:
            stats.first_frame = now - stats.run_clicked
        stats.kick_seen(pose, now)
        stats.frames.append(now)

    def _failure_cue(self, recording: Recording, pose: Pose) -> None:
        """At the end of a diverged run, the pole turns red and a marker shows where; at the
        end of a tripped one, the end stop the cart hit turns red (or, for the watchdog, the
        pole)."""
        run, finished = recording.run, self.state.clock.finished
        hit = stop_hit(recording) if finished and is_cartpole(recording.request) else 0
        self.scene.show_hit(hit)
        watchdog = run.status == "tripped" and not hit
        if finished and (run.status == "diverged" or watchdog):
            self.scene.show_failure(pose, f"{run.status} at t = {run.stop_time:.3g} s")
        else:
            self.scene.show_failure(None)

    def _chart_run(self, recording: Recording) -> None:
        """Point the charts, the slider and the arrow legend at a new run."""
        state = self.state
        state.charted = recording
        with self.client.atomic():
            self.charts.load(recording, state.reference, state.show_measured)
            self.convergence.load(recording, state.reference)
        self.measured.disabled = not recording.sensed
        self.compare(None)
        self.player.set_range(recording.end, recording.request.output_period, state.clock.t)
        self.legend.content = self.scene.legend()

    def _charts(self, recording: Recording, t: float, now: float) -> None:
        """The charts, the slider and the status at ``t`` s (the outcome once finished)."""
        state, clock = self.state, self.state.clock
        if state.charted is not recording:
            self._chart_run(recording)
        started = time.perf_counter()
        with self.client.atomic():
            sent = self.charts.show(recording, t) + self.convergence.show(recording, t)
        stats = state.stats
        stats.chart_seconds.append(time.perf_counter() - started)
        stats.chart_bytes.append(sent)
        stats.charts.append(now)
        self.player.time.value = round(t, 6)
        if clock.finished:
            self.status.content = outcome.final_outcome(recording.run, recording.request)
            goals = outcome.goals_line(recording.run, recording.request.goals)
            self.metrics.content = "\n\n".join(
                line for line in (goals, outcome.metrics_line(recording.run)) if line
            )
            self.player.show_paused(False)
            self.compare(recording.run)
        elif clock.playing or clock.t > 0:
            slow = clock.speed if clock.speed < state.speed else None
            mode = swing_up.playing_mode(recording.run, t)
            self.status.content = outcome.playing(t, recording.end, not clock.playing, slow, mode)

"""One browser tab's widgets: they draw its :class:`~cartpole_ftc.viewer.tab_state.TabState`
and turn what the user does into changes of it; private to its client.

Everything is built on the tab's own ``client.gui`` and ``client.scene``, so two tabs never
see each other's cart, charts or status. The panels beside the controls (kicks, reference,
link, exports, Map, Robustness, Tune) are told alike when the settings change and when the
tab closes (:class:`~cartpole_ftc.viewer.panel.Panel`). A tab owns no thread:

* its frames are drawn by the server's one
  :class:`~cartpole_ftc.viewer.frames.FrameScheduler`, up to ~60 per second, by its
  :class:`~cartpole_ftc.viewer.tab_view.TabView`, only while something moves or a change
  waits to be shown;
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
from typing import Any

from pydantic import ValidationError
from viser import ClientHandle

from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer import outcome
from cartpole_ftc.viewer.address import Address, requested
from cartpole_ftc.viewer.controls import Controls
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.exports import Exports
from cartpole_ftc.viewer.form import describe, problems
from cartpole_ftc.viewer.frames import FrameScheduler
from cartpole_ftc.viewer.kicks import KickPanel
from cartpole_ftc.viewer.map_panel import MapPanel
from cartpole_ftc.viewer.panel import Panel
from cartpole_ftc.viewer.phone import add_plots_button, on_phone
from cartpole_ftc.viewer.player import Actions, Player
from cartpole_ftc.viewer.plots import PREVIEWS, ChartSet
from cartpole_ftc.viewer.recording import Recording
from cartpole_ftc.viewer.reference import ReferencePanel, lqr_request
from cartpole_ftc.viewer.robustness_panel import RobustnessPanel
from cartpole_ftc.viewer.scene import DESKTOP_CAMERA, camera_pose
from cartpole_ftc.viewer.studies_panel import StudiesPanel
from cartpole_ftc.viewer.tab_state import Problems, Stats, TabState
from cartpole_ftc.viewer.tab_view import TabView
from cartpole_ftc.viewer.tune_panel import TunePanel, tuned_request
from cartpole_ftc.viewer.verdict import VerdictLine

LOG = logging.getLogger(__name__)
CONTROLS_WIDTH = 340  # px
CHARTS_WIDTH = 400  # px
BUSY = "The server is busy: press Run again in a moment."

Submit = Callable[..., "Future[Recording]"]  # submit(fn, *args) on the shared workers


class Session:
    """The widgets of one tab over its ``state``; drawn by ``frames``, simulated by ``submit``."""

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
        self.state = TabState()
        self.panels: list[Panel] = []  # told of new settings and of the tab's end
        self._build(origin)

    # What tests and benchmarks read of the state.
    @property
    def stats(self) -> Stats:
        """What the tab has sent during its last run."""
        return self.state.stats

    @property
    def resolved(self) -> SimulationRequest | None:
        """The tab's validated request; None while an input is invalid."""
        return self.state.resolved

    @property
    def preview(self) -> Recording | None:
        """The simulation of the latest valid settings."""
        return self.state.preview

    @property
    def stopped(self) -> threading.Event:
        """Set once the tab has gone."""
        return self.state.stopped

    def _build(self, origin: str) -> None:
        gui = self.client.gui
        gui.main_panel.dock_left()
        gui.main_panel.set_width(CONTROLS_WIDTH)
        preset = self.state.preset
        self.preset_menu = gui.add_dropdown(
            "Preset",
            tuple(PRESETS),
            initial_value=preset,
            hint="a named starting point; the wheel-… presets are the inertia-wheel pendulum's",
        )
        self.preset_menu.on_update(from_user(lambda _: self.pick(self.preset_menu.value)))
        self.title = gui.add_markdown(self._preset_title())
        if on_phone(self.css_width):
            add_plots_button(gui)
        with gui.add_folder("About this preset", expand_by_default=False):
            self.description = gui.add_markdown(PRESETS[preset].description)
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
        self.preview_chart = ChartSet(gui, PREVIEWS, height=120)
        assert self.state.resolved is not None  # a preset's request is valid
        self.controls = Controls(gui, self.state.resolved, self.edited)
        self.verdict = VerdictLine(gui, self.controls)
        self.panels = [self.kick_panel, self.reference_panel]
        if self.jobs is not None:
            tab = self.client.client_id
            self.tuner = TunePanel(gui, self.jobs, tab, self.state.current, self.use_gains)
            self.panels.append(self.tuner)
        with gui.add_folder("Export, link and REST API", expand_by_default=False):
            self.address = Address(gui, origin)
            self.exports = Exports(gui, self.client, origin)
        self.panels += [self.address, self.exports]
        self.view = TabView(
            self.client,
            self.state,
            self.frames,
            self.player,
            self.reference_panel,
            (self.status, self.metrics),
            self.css_width,
        )
        panel = gui.add_panel()
        self.view.add_charts(gui, panel)
        measured = self.view.measured
        measured.on_update(from_user(lambda _: self.show_measured(measured.value)))
        if self.jobs is not None:
            self._add_analysis_tabs(panel, self.jobs)
        panel.dock_right()
        panel.set_width(CHARTS_WIDTH)
        self.exports.settings_changed(self.state)

    def _add_analysis_tabs(self, panel: Any, jobs: JobService) -> None:
        gui, tab, current = self.client.gui, self.client.client_id, self.state.current
        with panel.add_tab("Map"):
            self.map_panel = MapPanel(gui, jobs, tab, current, self.play)
        with panel.add_tab("Robustness"):
            self.robustness = RobustnessPanel(gui, jobs, tab, current, self.play)
        with panel.add_tab("Studies"):
            self.studies = StudiesPanel(gui, jobs, tab)
        self.panels += [self.map_panel, self.robustness, self.studies]

    def _system_shown(self, shown: SimulationRequest) -> None:
        """Inputs for the system of ``shown`` (the request they are to show): if it is not
        theirs, the other system's inputs are built in their place, and the reference goes
        (the state dropped it: a run of the other system)."""
        if shown.system == self.controls.form.system:
            return
        orders = self.controls.orders()
        self.controls.remove()  # the verdict line with its folder
        self.controls = Controls(self.client.gui, shown, self.edited, orders)
        self.verdict = VerdictLine(self.client.gui, self.controls)
        self.view.set_reference(None)

    def _preset_title(self, modified: bool = False) -> str:
        preset = self.state.preset
        title = f"**{PRESETS[preset].title}**"
        return title + (f" — *modified from `{preset}`*" if modified else "")

    # Lifecycle ---------------------------------------------------------------------------

    def start(self) -> None:
        """Show the page's address (or the default preset) and ask for its preview."""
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
        state = self.state
        state.stopped.set()
        self.frames.discard(self)
        for panel in self.panels:
            panel.close()
        with state.lock:
            pending = [f for f in (state.previewing, state.running) if f is not None]
        for future in pending:
            future.cancel()  # not started yet: dropped from the workers' queue

    # What the user does ------------------------------------------------------------------

    def open_address(self, request: dict[str, Any] | None) -> None:
        """Show the settings the page's address named (a preset, or a whole request with
        its kicks); a request the schema refuses opens its preset instead."""
        if request is not None:
            with self.state.lock:
                shown = self.state.open(request)
                self._system_shown(shown)
                self.preset_menu.value = self.state.preset
                self.description.content = PRESETS[self.state.preset].description
                self.controls.apply(shown)
        self.edited()

    def pick(self, name: str) -> None:
        """A preset was chosen: every input takes its values, kicks go, playback resets."""
        with self.state.lock:
            chosen = self.state.choose(name)
            self._system_shown(chosen)
            self.controls.apply(chosen)
            self.description.content = PRESETS[name].description
            self.edited()
            self.reset()

    def play(self, request: dict[str, Any]) -> None:
        """Load a full request (a map's cell, a worst case) into the inputs and run it."""
        with self.state.lock:
            self.open_address(request)
            self.state.recording = None
        self.run()

    def edited(self) -> None:
        """An input changed: validate the request, mark refusals, ask for a preview."""
        state = self.state
        with state.lock:
            found = state.edit(self.controls.values())
            self._settings_changed()
            self.controls.mark({path for path, _ in found})
            if found:
                self._notice(found)
            else:
                self.notice.visible = False
            self.player.set_enabled(not found)
        if not found:
            self._want_preview()

    def _settings_changed(self) -> None:
        """Redraw what follows the settings: the heading and every panel."""
        self.title.content = self._preset_title(self.state.modified)
        for panel in self.panels:
            panel.settings_changed(self.state)

    def _notice(self, found: Problems) -> None:
        form = self.controls.form
        self.notice.content = outcome.invalid([describe(path, rule, form) for path, rule in found])
        self.notice.visible = True

    def use_gains(self, fields: dict[str, Any]) -> None:
        """Tuned controller fields go into the inputs, as if typed."""
        state = self.state
        with state.lock:
            self.controls.apply(tuned_request(state.resolved or resolve(state.request), fields))
        self.edited()

    def run(self) -> None:
        """Run: play the current settings from 0, simulated on a worker unless their
        preview has simulated them already."""
        state = self.state
        with state.lock:
            wanted = state.to_run()
            if wanted is None:
                return
            state.stats = Stats(run_clicked=time.perf_counter())
            if isinstance(wanted, Recording):
                self._play(wanted)  # the preview already simulated these settings
                return
            if state.running is not None:
                state.running.cancel()  # an earlier Run's settings are not wanted any more
            try:
                state.running = future = self.submit(Recording.of, wanted)
            except Exception:  # the workers refuse more work from this client for now
                self.notice.content, self.notice.visible = BUSY, True
                return
        future.add_done_callback(self._ran)

    def _ran(self, future: Future[Recording]) -> None:
        """A Run's simulation has ended (on a worker): play it if it is still wanted."""
        state = self.state
        if future.cancelled() or state.stopped.is_set():
            return
        with state.lock:
            if future is not state.running:
                return  # a newer Run or edit replaced it
            state.running = None
            try:
                recording = future.result()
            except Exception:
                LOG.exception("a run of tab %s failed", self.client.client_id)
                self.notice.content, self.notice.visible = BUSY, True
                return
            self._play(recording)  # the settings of the click, as when it ran at once

    def _play(self, recording: Recording) -> None:
        """Play ``recording`` from 0 (holding the lock)."""
        self.state.play(recording)
        self.view.loaded(recording)
        self.player.show_paused(False)
        self.metrics.content = ""
        self._redraw()

    def kick(self, direction: int) -> None:
        """Kick ← (−1) or → (+1) at the playback time: re-simulate the run with the pulse
        and play on from there."""
        state = self.state
        with state.lock:
            request = state.kicked(*self.kick_panel.size(), direction)
            if request is None:
                return
            recording = state.recording
            stats = state.stats
            stats.kick_clicked = time.perf_counter()
            stats.kicked_from, stats.first_kicked_pose = recording, None
            try:
                resolved = resolve(request)
            except ValidationError as error:
                self._notice(problems(error))
                return
        kicked = self._simulate(resolved)
        with state.lock:
            if kicked is None or state.recording is not recording:
                return  # refused, or another run was loaded meanwhile
            state.take_kick(request, resolved, kicked)
            self.view.loaded(kicked, keep_time=True)
            self._redraw()

    def _kick_paperwork(self) -> None:
        """The rest of a kick, once its run plays: controls, texts, panels, preview."""
        self.player.show_paused(not self.state.clock.playing)
        self.metrics.content = ""
        self._settings_changed()
        self._want_preview()

    def _simulate(self, resolved: SimulationRequest) -> Recording | None:
        """Simulate on the shared workers and wait (on this tab's lane, holding no lock);
        None, with a notice, if the workers refuse this client's work for now."""
        try:
            return self.submit(Recording.of, resolved).result()
        except Exception:
            with self.state.lock:
                self.notice.content, self.notice.visible = BUSY, True
            return None

    def clear_kicks(self) -> None:
        """Drop the request's kicks (the next Run plays the settings without them)."""
        with self.state.lock:
            self.state.kicks = []
        self.edited()

    def keep_reference(self) -> None:
        """Pin the loaded run (or, before any Run, these settings' run) as the reference."""
        with self.state.lock:
            recording = self.state.recording or self.state.preview
            if recording is not None:
                self._set_reference(recording)

    def compare_lqr(self) -> None:
        """Simulate these settings under LQR and make that run the reference."""
        resolved = self.state.resolved
        if resolved is None:
            return
        reference = self._simulate(resolve(lqr_request(resolved)))
        if reference is not None:
            self._set_reference(reference)

    def clear_reference(self) -> None:
        """No reference any more."""
        self._set_reference(None)

    def _set_reference(self, reference: Recording | None) -> None:
        with self.state.lock:
            self.state.reference = reference
            self.view.set_reference(reference)
            self._redraw()

    def show_measured(self, shown: bool) -> None:
        """The switch for the measured states was flipped: redraw the charts."""
        with self.state.lock:
            self.view.set_measured(shown)
            self._redraw()

    def pause(self) -> None:
        """Pause or resume playback."""
        clock = self.state.clock
        with self.state.lock:
            clock.toggle_pause()
            self.player.show_paused(not clock.playing and not clock.finished)
            self._redraw()

    def reset(self) -> None:
        """Back to t = 0 of the loaded run, or to the initial state of the settings."""
        state = self.state
        with state.lock:
            state.clock.stop()
            self.player.show_paused(False)
            if state.recording is None and state.resolved is not None:
                where = Recording.of(state.resolved)  # where these settings start
                state.load(where)
                self.view.loaded(where)
            self.status.content = outcome.READY
            self.metrics.content = ""
            self._redraw()

    def set_speed(self, speed: float) -> None:
        """Playback speed in simulated seconds per wall second."""
        with self.state.lock:
            self.state.set_speed(speed)

    def seek(self, t: float) -> None:
        """The time slider moved to ``t`` s."""
        with self.state.lock:
            if self.state.recording is None:
                return
            self.state.clock.seek(t)
            self._redraw()

    # Drawing -----------------------------------------------------------------------------

    def _redraw(self) -> None:
        """Show the current state at once (and keep drawing while it plays)."""
        self.state.dirty = True
        if not self.state.stopped.is_set():
            self.frames.wake(self)

    def frame(self, wall_seconds: float) -> bool:
        """One frame (called by the scheduler); True while there is more to draw."""
        state = self.state
        if state.stopped.is_set():
            return False
        if not state.lock.acquire(blocking=False):
            return True  # busy with an event of its own: drawn at its next turn
        try:
            ended = state.clock.advance(wall_seconds)
            if state.paperwork_due():
                self._kick_paperwork()
            self.view.draw(ended)
            return state.clock.playing or state.dirty or state.paperwork_frames is not None
        finally:
            state.lock.release()

    # Previews ----------------------------------------------------------------------------

    def _want_preview(self) -> None:
        """Simulate the current settings for the preview, once the one in progress (if any)
        has ended: edits meanwhile collapse into one simulation of the latest settings."""
        state = self.state
        with state.lock:
            wanted = state.preview_wanted()
            if wanted is None:
                return
            try:
                state.previewing = future = self.submit(Recording.of, wanted)
            except Exception:  # refused for now: the next edit asks again
                self.preview_text.content = "Preview: the server is busy; edit to retry."
                return
        future.add_done_callback(self._previewed)

    def _previewed(self, future: Future[Recording]) -> None:
        """A preview's simulation has ended (on a worker): show it, then the next one."""
        with self.state.lock:
            again = self.state.preview_ended()
        if future.cancelled() or self.state.stopped.is_set():
            return
        try:
            self._preview(future.result())
        except Exception:  # the next edit asks again
            LOG.exception("a preview of tab %s failed", self.client.client_id)
        if again:
            self._want_preview()

    def _preview(self, recording: Recording) -> None:
        """Show a simulation of the settings in the preview chart."""
        state = self.state
        with state.lock:
            if state.stopped.is_set():
                return
            self.verdict.show(recording.request)
            shown = state.previewed(recording)
            self.preview_chart.load(recording)
            self.preview_chart.show(recording, recording.end)
            self.preview_text.content = outcome.preview_line(recording.run)
            if shown:  # the 3D view shows where the new settings start
                self.view.loaded(recording)
                self._redraw()

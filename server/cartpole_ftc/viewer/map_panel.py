"""The Map panel of a tab: a region-of-attraction map as a figure in the right panel.

Pick two fields, their ranges and the resolution; **Run map** runs the map as a background
job with a progress bar and **Cancel**. The finished map is a chart of its cells
(:mod:`.map_figure`): the axes name the fields in words with their units, and its legend
names every colour with its count. Choose a cell with the two sliders (it is ringed in the
figure and described below it) and **Play this cell** loads its request into the controls
and plays it. Once the settings change (other than by playing a cell) the map says it is
stale. Nothing of the map is drawn in the 3D view.

Its first axes are the starts of the tab's controller: the cart's position against the
pole's angle (:data:`BALANCING_AXES`), or for a swing-up the pole's angle about hanging
against its rate (:data:`SWING_UP_AXES`); while the axes are still one of these, a change of
controller between swing-up and not swaps them for the other.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from pydantic import ValidationError
from viser import GuiApi

from cartpole_ftc.analysis.map import MapResult, MapSpec
from cartpole_ftc.merge import get_path
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.jobcontrol import JobControl, unavailable_for
from cartpole_ftc.viewer.map_figure import (
    FIELD_WORDS,
    cell_classes,
    field_words,
    figure_data,
    figure_layout,
    figure_series,
    middle,
    nearest_cell,
)
from cartpole_ftc.viewer.outcome import counted
from cartpole_ftc.viewer.staleness import STALE, Freshness
from cartpole_ftc.viewer.tab_state import TabState

FIELDS = {words: path for path, words in FIELD_WORDS.items()}  # the menus' entries
COLOUR_BY = {"settling time": "settling_time", "peak force": "peak_force", "status": "status"}
FIGURE_TITLE = "Map: how the run from each cell ended"
FIGURE_HEIGHT = 340  # px
RANGE_STEP = 0.01  # of the axes' ends: the inputs show as many decimals as their step has
# The first axes (path, from, to): the starts a balancing law may be given, x (m) × θ (rad)
# within the normal form's domain; a swing-up's from about hanging, θ (rad) within a radian
# of π × θ̇ (rad/s) within 3: at π, a push giving the IP02's pole up to a tenth of the energy
# it needs to reach upright (it would need 9.5 rad/s), so the swing still has work to do.
Axes = tuple[tuple[str, float, float], tuple[str, float, float]]
BALANCING_AXES: Axes = (("initial_state.x", -3.0, 3.0), ("initial_state.theta", -1.4, 1.4))
SWING_UP_AXES: Axes = (
    ("initial_state.theta", round(math.pi - 1.0, 4), round(math.pi + 1.0, 4)),
    ("initial_state.theta_dot", -3.0, 3.0),
)


class MapPanel:
    """The Map tab of one tab's page; ``base()`` gives the tab's current request (None if
    invalid) and ``play(request)`` loads a request into the controls and runs it."""

    def __init__(
        self,
        gui: GuiApi,
        jobs: JobService,
        tab: int,
        base: Callable[[], dict[str, Any] | None],
        play: Callable[[dict[str, Any]], None],
    ) -> None:
        self.base = base
        self.play = play
        self.result: MapResult | None = None
        self.chosen: int | None = None  # the cell ringed in the figure
        self.played: int | None = None  # the last cell played
        self.freshness = Freshness()
        gui.add_markdown("Where do these settings converge? Sweep two fields.")
        (first, low1, high1), (second, low2, high2) = first_axes(_resolved(base()))
        self.first = gui.add_dropdown("Across", tuple(FIELDS), initial_value=field_words(first))
        self.first_from = gui.add_number("Across from", low1, step=RANGE_STEP)
        self.first_to = gui.add_number("Across to", high1, step=RANGE_STEP)
        self.second = gui.add_dropdown("Up", tuple(FIELDS), initial_value=field_words(second))
        self.second_from = gui.add_number("Up from", low2, step=RANGE_STEP)
        self.second_to = gui.add_number("Up to", high2, step=RANGE_STEP)
        self.steps = gui.add_number("Cells per axis", 21, min=2, max=100, step=1)
        self.colour_by = gui.add_dropdown("Colour by", tuple(COLOUR_BY))
        self.job = JobControl(gui, jobs, tab, "Run map", self.spec, self.show, what="Map")
        self.stale_note = gui.add_markdown(STALE.format(what="map"), visible=False)
        self.figure = gui.add_uplot(
            (np.zeros(1), np.full(1, np.nan)),
            ({"label": "across"}, {"label": "no map yet", "scale": "y"}),
            title=FIGURE_TITLE,
            scales={"x": {"time": False}},
            height=FIGURE_HEIGHT,
            aspect=1.0,
            visible=False,
        )
        self.legend = gui.add_markdown("")
        self.across = gui.add_slider("Cell across", min=1, max=2, step=1, initial_value=1)
        self.up = gui.add_slider("Cell up", min=1, max=2, step=1, initial_value=1)
        self.cell_text = gui.add_markdown("")
        self.play_button = gui.add_button("Play this cell", disabled=True)
        self.play_button.on_click(from_user(lambda _: self.pick(self.chosen)))
        for slider in (self.across, self.up):
            slider.on_update(from_user(lambda _: self._choose_from_sliders()))
        for menu in (self.first, self.second):
            menu.on_update(from_user(lambda event: self._default_range(event.target)))

    def spec(self) -> MapSpec:
        """The map the inputs describe, over the tab's current request."""
        base = self.base()
        if base is None:
            raise ValueError("the settings are invalid; fix the marked inputs first")
        self.freshness.started(base)
        steps = int(self.steps.value)
        axes = [
            {"path": FIELDS[menu.value], "from": low.value, "to": high.value, "steps": steps}
            for menu, low, high in self._inputs()
        ]
        return MapSpec.model_validate(
            {"base": base, "axes": axes, "color_by": COLOUR_BY[self.colour_by.value]}
        )

    def show(self, text: str) -> None:
        """Draw a finished map as the figure, with its legend and the middle cell chosen."""
        result = MapResult.model_validate_json(text)
        self.result = result
        self.freshness.finished()
        self.classes = cell_classes(result)
        self._reseries(figure_series(result, self.classes))
        self.figure.scales, self.figure.axes = figure_layout(result)
        self.figure.visible = True
        a, b = result.axes
        self.across.max, self.up.max = a.steps, b.steps
        self.across.value, self.up.value = middle(a.steps), middle(b.steps)
        self._choose(nearest_cell(result, middle(a.steps), middle(b.steps)))
        counts = counted(result.counts)
        self.legend.content = (
            f"**Legend**: the chart's, one entry per colour with its cells. Cells: {counts}. "
            "Choose a cell with the sliders; it is ringed in black."
        )
        self._mark_stale(self.base())

    def _reseries(self, series: tuple[dict[str, Any], ...]) -> None:
        """New series for a new map. uPlot must never hold fewer data columns than series:
        the columns grow before the series, and shrink after them."""
        placeholder = tuple(np.zeros(1) for _ in series)
        if len(series) > len(self.figure.series):
            self.figure.data = placeholder
            self.figure.series = series
        else:
            self.figure.series = series
            self.figure.data = placeholder

    def _choose_from_sliders(self) -> None:
        if self.result is not None:
            self._choose(nearest_cell(self.result, int(self.across.value), int(self.up.value)))

    def _choose(self, index: int) -> None:
        """Ring cell ``index`` in the figure and describe it."""
        result = self.result
        assert result is not None
        self.chosen = index
        self.figure.data = figure_data(result, self.classes, index)
        cell = result.cells[index]
        a, b = result.axes
        settling = "never" if cell.settling_time is None else f"{cell.settling_time:.3f} s"
        status = cell.status.replace("_", " ")
        self.cell_text.content = (
            f"Cell: {a.path} = {cell.values[0]:.4g}, {b.path} = {cell.values[1]:.4g} — "
            f"{status}, settling {settling}, peak |u| {cell.peak_force:.4g} N."
        )
        self.play_button.disabled = False

    def pick(self, index: int | None) -> None:
        """Play cell ``index``'s run (it becomes the chosen cell)."""
        if self.result is None or index is None or not 0 <= index < len(self.result.cells):
            return
        n1 = self.result.axes[1].steps
        self.across.value, self.up.value = index // n1 + 1, index % n1 + 1
        self._choose(index)
        self.played = index
        request = self.result.cell_request(index)
        self.freshness.load(request)
        self.play(request)

    def settings_changed(self, state: TabState) -> None:
        """Say whether the map shown is still of these settings; the first axes follow the
        controller (see the module docstring)."""
        self._mark_stale(state.resolved)
        self.job.offer(unavailable_for(state.system, "map"))
        wanted = first_axes(state.resolved)
        if state.resolved is not None and self.axes() in (BALANCING_AXES, SWING_UP_AXES):
            self._set_axes(wanted)

    def axes(self) -> Axes:
        """The two axes the inputs hold, as (path, from, to)."""
        first, second = (
            (FIELDS[menu.value], float(low.value), float(high.value))
            for menu, low, high in self._inputs()
        )
        return first, second

    def _inputs(self) -> tuple[tuple[Any, Any, Any], tuple[Any, Any, Any]]:
        return (
            (self.first, self.first_from, self.first_to),
            (self.second, self.second_from, self.second_to),
        )

    def _set_axes(self, axes: Axes) -> None:
        for (menu, low, high), (path, start, stop) in zip(self._inputs(), axes, strict=True):
            menu.value, low.value, high.value = field_words(path), start, stop

    def _mark_stale(self, current: Any) -> None:
        self.stale_note.visible = self.freshness.stale(current)

    def close(self) -> None:
        """The tab has gone: stop its job."""
        self.job.close()

    def _default_range(self, menu: Any) -> None:
        """A field was picked: start from ±20 % of its current value (or ±1 if it is 0)."""
        base = self.base() or {}
        value = get_path(resolve(base).model_dump(), FIELDS[menu.value]) or 0.0
        span = abs(value) * 0.2 or 1.0
        _, low, high = self._inputs()[0 if menu is self.first else 1]
        low.value, high.value = round(value - span, 4), round(value + span, 4)


def first_axes(request: SimulationRequest | None) -> Axes:
    """The first axes for a request's controller: a swing-up's, or a balancing law's."""
    swinging = request is not None and request.controller.kind == "swingup"
    return SWING_UP_AXES if swinging else BALANCING_AXES


def _resolved(request: dict[str, Any] | None) -> SimulationRequest | None:
    """The tab's request resolved; None if there is none or the schema refuses it (the map
    says so when it is run)."""
    try:
        return None if request is None else resolve(request)
    except ValidationError:
        return None

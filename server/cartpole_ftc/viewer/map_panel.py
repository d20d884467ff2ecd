"""The Map panel of a tab: a region-of-attraction map as a figure in the right panel.

Pick two fields, their ranges and the resolution; **Run map** runs the map as a background
job with a progress bar and **Cancel**. The finished map is a chart of its cells
(:mod:`.map_figure`): the axes name the fields in words with their units, and its legend
names every colour with its count. Choose a cell with the two sliders (it is ringed in the
figure and described below it) and **Play this cell** loads its request into the controls
and plays it. Once the settings change (other than by playing a cell) the map says it is
stale. Nothing of the map is drawn in the 3D view.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from viser import GuiApi

from cartpole_ftc.analysis.map import MapResult, MapSpec
from cartpole_ftc.merge import get_path
from cartpole_ftc.results import resolve
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.jobcontrol import JobControl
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
        first, second = field_words("initial_state.x"), field_words("initial_state.theta")
        self.first = gui.add_dropdown("Across", tuple(FIELDS), initial_value=first)
        self.first_from = gui.add_number("Across from", -3.0, step=0.1)
        self.first_to = gui.add_number("Across to", 3.0, step=0.1)
        self.second = gui.add_dropdown("Up", tuple(FIELDS), initial_value=second)
        self.second_from = gui.add_number("Up from", -1.4, step=0.1)
        self.second_to = gui.add_number("Up to", 1.4, step=0.1)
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
            for menu, low, high in (
                (self.first, self.first_from, self.first_to),
                (self.second, self.second_from, self.second_to),
            )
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
        self.cell_text.content = (
            f"Cell: {a.path} = {cell.values[0]:.4g}, {b.path} = {cell.values[1]:.4g} — "
            f"{cell.status}, settling {settling}, peak |u| {cell.peak_force:.4g} N."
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
        """Say whether the map shown is still of these settings."""
        self._mark_stale(state.resolved)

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
        low, high = (
            (self.first_from, self.first_to)
            if menu is self.first
            else (self.second_from, self.second_to)
        )
        low.value, high.value = round(value - span, 4), round(value + span, 4)

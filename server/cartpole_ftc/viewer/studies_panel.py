"""The Studies tab of a tab's page: a named study run as a job and drawn as curves.

Pick a study (:mod:`~cartpole_ftc.analysis.studies`): its sentence and theory are shown,
**Run study** runs its sweep as a background job (the Map's and Robustness's job control),
and the result is a line chart of the chosen quantity against the swept field, one line per
series and the theory's curve dashed beside them. The decade ratio has its γ = 0 toggle:
the pure law, or the law as the presets ship it. A study runs on its own base, not on the
tab's settings, so nothing here goes stale when they change.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from viser import GuiApi

from cartpole_ftc.analysis.studies import STUDIES, Study
from cartpole_ftc.analysis.sweep import MAX_SERIES, SweepResult, SweepSpec, point_value
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.jobcontrol import JobControl
from cartpole_ftc.viewer.tab_state import TabState

FIRST = "decade-ratio"
RUN, SHOW, PURE = "Run study", "Show", "Pure law (γ = 0)"  # the labels the guide names
TOGGLED = "decade-ratio"  # the study with the pure-law toggle
COLOURS = ("#3462b2", "#c0392b", "#2e8b57", "#8e44ad")
THEORY_COLOUR = "#555555"
LINES = MAX_SERIES + 1  # every series, and the theory: the chart keeps this many lines
LABELS = {
    "decade_ratio": "decade ratio",
    "metrics.settling_time": "settling time (s)",
    "metrics.peak_force": "peak force (N)",
    "metrics.chatter": "chatter, RMS of u_k − u_(k−1) (N)",
    "metrics.steady_rms.x": "steady RMS of x (m)",
    "metrics.steady_rms.theta": "steady RMS of θ (rad)",
}


def curves(result: SweepResult, quantity: str) -> tuple[np.ndarray, list[tuple[str, np.ndarray]]]:
    """The axis values and, per series, the quantity at each (NaN where a run gives none),
    then the theory's curve if it predicts this quantity."""
    x = np.array(result.axis.values())
    lines = []
    for name in result.series:
        points = [p for p in result.points if p.series == name]
        values = [point_value(p, quantity) for p in points]
        lines.append((name, np.array([math.nan if v is None else v for v in values])))
    theory = result.theory
    if theory is not None and theory.metric == quantity:
        values = [math.nan if v is None else v for v in theory.values]
        lines.append(("theory", np.array(values)))
    return x, lines


def chart_series(names: list[str]) -> tuple[dict[str, Any], ...]:
    """uPlot's series: x, then one line per name (the theory dashed), padded to LINES."""
    series: list[dict[str, Any]] = [{"label": "x"}]
    for k, name in enumerate(names):
        theory = name == "theory"
        line = {"label": name, "stroke": THEORY_COLOUR if theory else COLOURS[k % len(COLOURS)]}
        series.append({**line, "width": 2, **({"dash": [6, 4]} if theory else {})})
    series += [{"label": "", "show": False}] * (LINES - len(names))
    return tuple(series)


def log_scale(values: np.ndarray) -> bool:
    """Whether values (NaN ignored) are positive and span more than two decades."""
    present = values[np.isfinite(values)]
    return bool(present.size) and present.min() > 0 and present.max() > 100 * present.min()


class StudiesPanel:
    """The Studies tab of one tab's page (``tab``: its viser client id)."""

    def __init__(self, gui: GuiApi, jobs: JobService, tab: int) -> None:
        self.result: SweepResult | None = None
        gui.add_markdown("What does one setting trade? Each study sweeps one and draws curves.")
        self.choice = gui.add_dropdown("Study", tuple(STUDIES), initial_value=FIRST)
        self.pure = gui.add_checkbox(PURE, True, hint="off: γ = 1, as shipped")
        self.about = gui.add_markdown("")
        self.job = JobControl(gui, jobs, tab, RUN, self.spec, self.show, what="Study")
        self.quantity = gui.add_dropdown(SHOW, STUDIES[FIRST].shows)
        self.chart = gui.add_uplot(
            (np.zeros(1),) * (LINES + 1),
            chart_series([]),
            title="Study: run one to draw it",
            scales={"x": {"time": False}},
            height=240,
            aspect=1.4,
        )
        self.choice.on_update(from_user(lambda _: self.chosen()))
        self.quantity.on_update(from_user(lambda _: self.draw()))
        self.chosen()

    @property
    def study(self) -> Study:
        """The study picked."""
        return STUDIES[self.choice.value]

    def chosen(self) -> None:
        """A study was picked: its words, its toggle and its quantities."""
        study = self.study
        theory = f"\n\n*Theory:* {study.theory}" if study.theory else ""
        self.about.content = f"**{study.title}**\n\n{study.sentence}{theory}"
        self.pure.visible = study.name == TOGGLED
        self.quantity.options = study.shows
        self.quantity.value = study.shows[0]

    def spec(self) -> SweepSpec:
        """The picked study's sweep, the toggle applied."""
        study = self.study
        if study.name == TOGGLED and not self.pure.value:
            return study.spec({"controller.gamma": 1.0})
        return study.spec()

    def show(self, text: str) -> None:
        """Keep a finished study and draw it."""
        self.result = SweepResult.model_validate_json(text)
        study = STUDIES.get(self.result.study or "")
        if study is not None and self.quantity.value not in study.shows:
            self.quantity.options = study.shows
            self.quantity.value = study.shows[0]
        self.draw()

    def draw(self) -> None:
        """The chosen quantity of the kept result, one line per series."""
        result = self.result
        if result is None:
            return
        quantity = self.quantity.value
        x, lines = curves(result, quantity)
        values = np.concatenate([y for _, y in lines])
        padding = [np.full(len(x), math.nan)] * (LINES - len(lines))
        x_scale = {"time": False, **({"distr": 3} if result.axis.scale == "log" else {})}
        y_scale = {"distr": 3} if log_scale(values) else {}
        label = LABELS.get(quantity, quantity)
        self.chart.series = chart_series([name for name, _ in lines])
        self.chart.scales = {"x": x_scale, "y": y_scale}
        self.chart.axes = ({"label": result.axis.path}, {"label": label})
        self.chart.title = f"Study: {label} against {result.axis.path}"
        self.chart.data = (x, *(y for _, y in lines), *padding)

    def settings_changed(self, state: TabState) -> None:
        """Nothing to redraw: a study runs on its own base, not on the tab's settings."""

    def close(self) -> None:
        """The tab has gone: stop its job."""
        self.job.close()

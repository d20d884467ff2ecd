"""The convergence view: the error on a log10 axis and the time it takes per decade.

The chapter's claim is about how the error vanishes, which a linear axis hides: on a log
axis an exponential law (LQR) falls along a straight line, one decade every ≈ 1.9 s, while
a finite-time law bends downwards, each decade faster than the one before, until the
sampled loop holds it at a floor set by the control period and the sign term (method.md
§6). The chart shows e = max(|x − x_ref|, |θ|) (m and rad, the error the settling time is
defined on) and ‖z − z_ref‖ with z_ref = (x_ref, 0, 0, 0) (8.73) from 10 down to 1e-12,
zeros drawn at the floor; the settling tolerance as a line and the settling instant as a
vertical stroke. The table beside it comes from the core's ``metrics.error_decades``,
computed at the control rate rather than from the plotted samples.

The time axis shows the settling region at first: from 0 to a quarter past the instant the
error entered its last decade (or settled, if later), where the table's decades happen; a
40 s run whose error reaches its floor at 5 s would otherwise squeeze them into its first
eighth. **Whole run** shows all of it. A second time axis along the top marks the instant
the error last left each decade, labelled with its level (1e-2, 1e-3, …), so the chart and
the table can be read against each other.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from viser import GuiApi, uplot

from cartpole_ftc.analysis.decades import measured_ratio, predicted_ratio
from cartpole_ftc.results import metrics_of
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.viewer import ticks
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.page_system import run_system
from cartpole_ftc.viewer.plots import LOG, Chart, ChartSet, Line, time_scale
from cartpole_ftc.viewer.recording import Recording

HOW_TO_READ = (
    "<small>Read it on the log axis: **shrinking** times per decade mean finite-time "
    "convergence, **constant** times an exponential one (LQR); a **floor** is where the "
    "sampled loop (Ts) and the sign term stop it. [More](/about#finite-time)</small>"
)


def state_error(recording: Recording) -> np.ndarray:
    """The error the settling time is measured on at every sample, clamped for the log
    axis: the cart–pole's max(|x − x_ref|, |θ|) (a swing-up's θ wrapped to (−π, π]), the
    inertia wheel's max(|θ|, 0.01 s·|φ̇|) (:meth:`~cartpole_ftc.simulator.Run.errors`)."""
    return ticks.log_clamped(recording.run.errors(recording.request.controller.x_ref))


def error_name(recording: Recording) -> str:
    """The error's formula in the legend, the run's system's."""
    return run_system(recording.run).error


def normal_form_error(recording: Recording) -> np.ndarray:
    """‖z − z_ref‖ at every sample (SI units mixed, as z is), clamped; NaN where |θ| ≥ π/2."""
    x_ref = recording.request.controller.x_ref
    z = np.column_stack([recording.column(f"z{i}") for i in range(1, 5)])
    z[:, 0] -= x_ref
    return ticks.log_clamped(np.sqrt((z**2).sum(axis=1)))


def tolerance_line(recording: Recording) -> np.ndarray:
    """The settling tolerance at every sample."""
    return np.full(len(recording.t), recording.run.settling_tolerance)


def settling_stroke(recording: Recording) -> np.ndarray:
    """A vertical stroke at the settling time, floor to top over one sample; NaN elsewhere
    (all NaN when the run never settled)."""
    stroke = np.full(len(recording.t), np.nan)
    settled = recording.run.settling_time
    if settled is not None and len(recording.t) > 1:
        row = min(int(np.searchsorted(recording.t, settled)), len(recording.t) - 2)
        stroke[row], stroke[row + 1] = ticks.LOG_FLOOR, ticks.LOG_TOP
    return stroke


CONVERGENCE = Chart(
    "Convergence: error on a log axis",
    (
        Line(
            "error",
            "max(|x − x_ref|, |θ|)",
            "#1c7ed6",
            "e",
            derive=state_error,
            name=error_name,
        ),
        Line("z_error", "‖z − z_ref‖", "#ae3ec9", "e", derive=normal_form_error, width=1.0),
        Line("tolerance", "tolerance", "#2f9e44", "e", derive=tolerance_line, referenced=False),
        Line("settled", "settled", "#e03131", "e", derive=settling_stroke, referenced=False),
    ),
    (("e", "error"),),
    fit=LOG,
)


WHOLE_RUN = "Whole run"  # the checkbox that shows the run's whole time axis
ZOOM_MARGIN = 1.25  # the settling region ends this far past the error's last decade
MIN_MARK_GAP = 0.08  # share of the time axis between two labelled decade marks, at least
MARK_FONT = "10px system-ui, sans-serif"  # smaller than the ticks': the marks crowd
MARK_AXIS_SIZE = 22  # px: the top axis's labels


def settling_end(run: Run) -> float:
    """The end (s) of a run's settling region: a quarter past the later of the instants it
    last left its lowest decade and settled, within the run."""
    reached = [time for _, time in run.error_decades if time is not None]
    last = max([*reached, run.settling_time or 0.0])
    end = float(run.samples[-1, 0])
    return min(end, max(ZOOM_MARGIN * last, min(end, 1.0)))


def decade_marks(run: Run, end: float) -> tuple[tuple[float, ...], tuple[str, ...]]:
    """(times, labels) of the instants the error last left each level, for the top axis:
    within [0, end] s, later than 0 (a level it started below has no mark), and spaced by
    MIN_MARK_GAP of the axis at least (of two closer ones, the first is labelled)."""
    marks: list[tuple[float, str]] = []
    for level, time in run.error_decades:
        if time is None or not 0 < time <= end:
            continue
        if not marks or time - marks[-1][0] >= MIN_MARK_GAP * end:
            marks.append((time, level_text(level)))
    return tuple(t for t, _ in marks), tuple(label for _, label in marks)


def marks_axis(run: Run, end: float) -> uplot.Axis:
    """The top time axis: a tick and a level label where the error left each decade."""
    times, labels = decade_marks(run, end)
    return {
        "scale": "x",
        "side": 0,
        "splits": times,
        "values": labels,
        "size": MARK_AXIS_SIZE,
        "font": MARK_FONT,
        "grid": {"show": True, "stroke": "#ffc9c9", "width": 1, "dash": (3.0, 3.0)},
        "ticks": {"show": True, "size": 4},
    }


def decade_times(run: Run) -> list[tuple[str, float | None]]:
    """(span, seconds) per decade from ``run.error_decades``: how long the error took from
    the start to its first level, then from each level to the next; None where the error
    never fell below the lower level."""
    levels = list(run.error_decades)
    if not levels:
        return []
    rows: list[tuple[str, float | None]] = [(f"start → {level_text(levels[0][0])}", levels[0][1])]
    for (upper, above), (lower, below) in itertools.pairwise(levels):
        span = None if above is None or below is None else below - above
        rows.append((f"{level_text(upper)} → {level_text(lower)}", span))
    return rows


def level_text(level: float) -> str:
    """``1e-3`` for 0.001."""
    return f"1e{round(math.log10(level))}"


def seconds(value: float | None) -> str:
    """``2.73 s`` or ``—`` (not reached)."""
    return "—" if value is None else f"{value:.2f} s"


def decade_table(run: Run, reference: Run | None = None) -> str:
    """The time per decade as a markdown table; a column for the reference if there is one."""
    mine = decade_times(run)
    head = "| error falls | this run |" + (" reference |" if reference else "")
    rule = "|---|---:|" + ("---:|" if reference else "")
    lines = [head, rule]
    theirs = dict(decade_times(reference)) if reference else {}
    for span, value in mine:
        row = f"| {span} | {seconds(value)} |"
        if reference is not None:
            row += f" {seconds(theirs.get(span))} |"
        lines.append(row)
    return "\n".join(lines)


def ratio_line(run: Run, request: SimulationRequest) -> str:
    """The measured ratio of consecutive decade times beside the one the law's homogeneity
    predicts for its ℓ (:mod:`~cartpole_ftc.analysis.decades`)."""
    measured = measured_ratio(metrics_of(run))
    said = "not measured (fewer than two decades)" if measured is None else f"{measured:.2f}"
    line = f"Ratio of consecutive decades, 1e-2 → 1e-7: **{said}**"
    if request.controller.kind != "api":
        return line + " (1 for an exponential law)."
    ell = request.controller.ell
    return (
        f"{line}; the law's homogeneity predicts {predicted_ratio(ell):.2f} for ℓ = {ell} "
        "with γ = 0 (with γ > 0 the sign term holds a floor and the decades grow)."
    )


class ConvergenceView:
    """The chart, the sentence that says how to read it, the table per decade, and the
    switch between the settling region and the whole run."""

    def __init__(self, gui: GuiApi) -> None:
        self.charts = ChartSet(gui, (CONVERGENCE,), height=190)
        self.whole = gui.add_checkbox(
            WHOLE_RUN, False, hint="the whole run's time axis, not only where it settles"
        )
        self.whole.on_update(from_user(lambda _: self._fit_time()))
        gui.add_markdown(HOW_TO_READ)
        self.table = gui.add_markdown("")
        self.loaded: tuple[Recording, Recording | None] | None = None

    def load(self, recording: Recording, reference: Recording | None) -> None:
        """Fit to a run and its reference; the table shows the whole run at once."""
        self.charts.load(recording, reference)
        self.loaded = (recording, reference)
        self._fit_time()
        table = decade_table(recording.run, reference.run if reference else None)
        self.table.content = f"{table}\n\n{ratio_line(recording.run, recording.request)}"

    def shown_end(self) -> float:
        """The end of the time axis (s): the whole run, or its settling region (and the
        reference's)."""
        assert self.loaded is not None
        recording, reference = self.loaded
        if self.whole.value:
            return recording.end
        ends = [settling_end(r.run) for r in (recording, reference) if r is not None]
        return min(recording.end, max(ends))

    def _fit_time(self) -> None:
        """The time axis over the settling region or the whole run, with the decade marks."""
        if self.loaded is None:
            return
        recording = self.loaded[0]
        end = self.shown_end()
        handle = self.charts.handles[0]
        handle.scales = {**handle.scales, **time_scale(end)}
        kept = tuple(axis for axis in handle.axes if axis.get("side") != 0)
        handle.axes = (*kept, marks_axis(recording.run, end))

    def show(self, recording: Recording, t: float) -> int:
        """Draw up to ``t`` s; the bytes of data sent."""
        return self.charts.show(recording, t)

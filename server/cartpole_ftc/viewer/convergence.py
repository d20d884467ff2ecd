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
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from viser import GuiApi

from cartpole_ftc.analysis.decades import measured_ratio, predicted_ratio
from cartpole_ftc.results import metrics_of
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.viewer import ticks
from cartpole_ftc.viewer.plots import LOG, Chart, ChartSet, Line
from cartpole_ftc.viewer.recording import Recording

HOW_TO_READ = (
    "<small>Read it on the log axis: **shrinking** times per decade mean finite-time "
    "convergence, **constant** times an exponential one (LQR); a **floor** is where the "
    "sampled loop (Ts) and the sign term stop it. [More](/about#finite-time)</small>"
)


def state_error(recording: Recording) -> np.ndarray:
    """e = max(|x − x_ref|, |θ|) at every sample, m and rad, clamped for the log axis."""
    x_ref = recording.request.controller.x_ref
    error = np.maximum(np.abs(recording.column("x") - x_ref), np.abs(recording.column("theta")))
    return ticks.log_clamped(error)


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
        Line("error", "max(|x − x_ref|, |θ|)", "#1c7ed6", "e", derive=state_error),
        Line("z_error", "‖z − z_ref‖", "#ae3ec9", "e", derive=normal_form_error, width=1.0),
        Line("tolerance", "tolerance", "#2f9e44", "e", derive=tolerance_line, referenced=False),
        Line("settled", "settled", "#e03131", "e", derive=settling_stroke, referenced=False),
    ),
    (("e", "error"),),
    fit=LOG,
)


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
    """The chart, the sentence that says how to read it, and the table per decade."""

    def __init__(self, gui: GuiApi) -> None:
        self.charts = ChartSet(gui, (CONVERGENCE,), height=190)
        gui.add_markdown(HOW_TO_READ)
        self.table = gui.add_markdown("")

    def load(self, recording: Recording, reference: Recording | None) -> None:
        """Fit to a run and its reference; the table shows the whole run at once."""
        self.charts.load(recording, reference)
        table = decade_table(recording.run, reference.run if reference else None)
        self.table.content = f"{table}\n\n{ratio_line(recording.run, recording.request)}"

    def show(self, recording: Recording, t: float) -> int:
        """Draw up to ``t`` s; the bytes of data sent."""
        return self.charts.show(recording, t)

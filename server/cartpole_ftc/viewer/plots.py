"""Live uPlot charts of one tab: x and θ, z1..z4, u and d, Ĝ; and the preview of x and θ.

The live charts grow with playback: each update sends the samples up to the playback time,
decimated by min/max buckets to at most ``MAX_POINTS`` points per chart, so every peak of
a chattering force survives. Bucket edges are fixed for a whole run, so a chart does not
shimmer as it grows. Time is in s; every axis names its unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from viser import GuiApi, GuiUplotHandle, uplot

from cartpole_ftc.viewer.recording import Recording

MAX_POINTS = 1200
CHART_HEIGHT = 150  # px


@dataclass(frozen=True)
class Line:
    """One plotted series: a column of the recording (``d`` is the disturbance)."""

    column: str
    label: str
    color: str
    scale: str


@dataclass(frozen=True)
class Chart:
    """A chart: its title, its lines and the label of each y scale, in order."""

    title: str
    lines: tuple[Line, ...]
    axes: tuple[tuple[str, str], ...]  # (scale, axis label)


X_THETA = Chart(
    "Cart position x and pole angle θ",
    (
        Line("x", "x (m)", "#1c7ed6", "m"),
        Line("theta", "θ (rad)", "#e8590c", "rad"),
    ),
    (("m", "x (m)"), ("rad", "θ (rad)")),
)
CHARTS = (
    X_THETA,
    Chart(
        "Normal form z1…z4 (8.73)",
        (
            Line("z1", "z1 (m)", "#1c7ed6", "z"),
            Line("z2", "z2 (m/s)", "#37b24d", "z"),
            Line("z3", "z3 (rad)", "#e8590c", "z"),
            Line("z4", "z4 (rad/s)", "#ae3ec9", "z"),
        ),
        (("z", "z (SI)"),),
    ),
    Chart(
        "Force on the cart: control u and disturbance d",
        (
            Line("u", "u (N)", "#f08c00", "N"),
            Line("d", "d (N)", "#7048e8", "N"),
        ),
        (("N", "u, d (N)"),),
    ),
    Chart(
        "Adaptive gain Ĝ (8.65)",
        (Line("g_hat", "Ĝ (N)", "#2f9e44", "N"),),
        (("N", "Ĝ (N)"),),
    ),
)
PREVIEW = Chart(
    "Preview: x and θ of the whole run for these settings",
    (
        Line("x", "x (m)", "#74c0fc", "m"),
        Line("theta", "θ (rad)", "#ffa94d", "rad"),
    ),
    (("m", "x (m)"), ("rad", "θ (rad)")),
)


def bucket_width(total_rows: int, series: int, max_points: int = MAX_POINTS) -> int:
    """Rows per min/max bucket so that a whole run of ``total_rows`` fits ``max_points``.

    Each bucket keeps at most 2·``series`` rows (every series' min and max) and the first and
    last rows are always kept.
    """
    if total_rows <= max_points:
        return 1
    per_bucket = 2 * series
    buckets = max(1, (max_points - 2) // per_bucket)
    return math.ceil(total_rows / buckets)


def decimate(values: np.ndarray, width: int) -> np.ndarray:
    """Indices of the rows to plot: each series' min and max in every ``width`` rows.

    ``values`` has shape (rows, series) and may hold NaN (z outside |θ| < π/2); a bucket
    whose values are all NaN keeps its first row. Indices are sorted and unique, and always
    include the first and the last row.
    """
    rows = values.shape[0]
    if width <= 1 or rows <= 2:
        return np.arange(rows)
    buckets = math.ceil(rows / width)
    padded = np.full((buckets * width, values.shape[1]), np.nan)
    padded[:rows] = values
    keep = np.concatenate([extremes(padded, width).ravel(), [0, rows - 1]])
    return np.unique(np.minimum(keep, rows - 1))


def extremes(values: np.ndarray, width: int) -> np.ndarray:
    """Row indices of each series' min and max in every bucket of ``width`` rows of
    ``values`` (rows a multiple of ``width``), shape (buckets, 2·series), sorted per bucket;
    an all-NaN bucket gives its first row."""
    buckets = values.shape[0] // width
    blocks = values.reshape(buckets, width, values.shape[1])
    starts = np.arange(buckets)[:, None] * width
    low = np.where(np.isnan(blocks), np.inf, blocks).argmin(axis=1) + starts
    high = np.where(np.isnan(blocks), -np.inf, blocks).argmax(axis=1) + starts
    return np.sort(np.concatenate([low, high], axis=1), axis=1)


class Prefixes:
    """:func:`decimate` of every prefix ``values[:rows]`` of one run, each in time
    proportional to the points kept, not to ``rows``: the extremes of the run's complete
    buckets are found once, and only the bucket that is still filling is searched again."""

    def __init__(self, values: np.ndarray, width: int) -> None:
        self.values = values
        self.width = width
        complete = values.shape[0] // width if width > 1 else 0
        self.complete = extremes(values[: complete * width], width).ravel() if complete else None

    def keep(self, rows: int) -> np.ndarray:
        """The same indices as ``decimate(values[:rows], width)``."""
        if self.width <= 1 or rows <= 2 or self.complete is None:
            return decimate(self.values[:rows], self.width)
        done = rows // self.width
        parts = [self.complete[: done * 2 * self.values.shape[1]], [0, rows - 1]]
        if rows > done * self.width:
            filling = self.values[done * self.width : rows]
            parts.append(extremes(filling, len(filling)).ravel() + done * self.width)
        return np.unique(np.concatenate(parts))


def chart_values(recording: Recording, chart: Chart) -> np.ndarray:
    """The columns a chart shows, shape (rows, lines)."""
    return np.column_stack(
        [
            recording.disturbance if line.column == "d" else recording.column(line.column)
            for line in chart.lines
        ]
    )


def chart_data(recording: Recording, chart: Chart, rows: int, width: int) -> tuple[np.ndarray, ...]:
    """(t, series…) of the first ``rows`` samples, decimated with bucket ``width``."""
    values = chart_values(recording, chart)[:rows]
    keep = decimate(values, width)
    return (recording.t[keep], *values[keep].T)


def prefix_data(recording: Recording, prefixes: Prefixes, rows: int) -> tuple[np.ndarray, ...]:
    """:func:`chart_data` from a run's :class:`Prefixes`: the same arrays."""
    keep = prefixes.keep(rows)
    return (recording.t[keep], *prefixes.values[keep].T)


def time_scale(end: float) -> dict[str, uplot.Scale]:
    """The x scale fixed to the whole run [0, end] s, so curves grow left to right."""
    return {"x": {"time": False, "range": (0.0, max(end, 1e-6))}}


def add_chart(gui: GuiApi, chart: Chart, height: int = CHART_HEIGHT) -> GuiUplotHandle:
    """A uPlot chart for ``chart`` with a single point at t = 0 until data arrives."""
    empty = tuple(np.zeros(1) for _ in range(len(chart.lines) + 1))
    series: list[uplot.Series] = [{"label": "t (s)"}]
    series += [
        {"label": line.label, "stroke": line.color, "width": 1.5, "scale": line.scale}
        for line in chart.lines
    ]
    axes: list[uplot.Axis] = [{"label": "t (s)", "labelSize": 16, "size": 34}]
    axes += [
        {
            "scale": scale,
            "label": label,
            "side": 3 if i == 0 else 1,
            "grid": {"show": i == 0},
            "space": 18,
            "labelSize": 18,
        }
        for i, (scale, label) in enumerate(chart.axes)
    ]
    return gui.add_uplot(
        empty,
        tuple(series),
        title=chart.title,
        scales=time_scale(1.0),
        axes=tuple(axes),
        height=height,
        aspect=2.0,
    )


class ChartSet:
    """Charts that show a recording up to a time; one tab's live plots or its preview."""

    def __init__(self, gui: GuiApi, charts: tuple[Chart, ...], height: int = CHART_HEIGHT):
        self.charts = charts
        self.handles = [add_chart(gui, chart, height) for chart in charts]
        self.widths = [1] * len(charts)
        self.prefixes: list[Prefixes] = []

    def load(self, recording: Recording) -> None:
        """Prepare for a new recording: its time axis, its bucket widths, its extremes."""
        total = len(recording.t)
        self.widths = [bucket_width(total, len(chart.lines)) for chart in self.charts]
        self.prefixes = [
            Prefixes(chart_values(recording, chart), width)
            for chart, width in zip(self.charts, self.widths, strict=True)
        ]
        for handle in self.handles:
            handle.scales = time_scale(recording.end)

    def show(self, recording: Recording, t: float) -> int:
        """Show the samples up to ``t`` s; returns the bytes of data sent (8 per value)."""
        rows = recording.rows_until(t)
        sent = 0
        for handle, prefixes in zip(self.handles, self.prefixes, strict=True):
            data = prefix_data(recording, prefixes, rows)
            handle.data = data
            sent += sum(column.nbytes for column in data)
        return sent

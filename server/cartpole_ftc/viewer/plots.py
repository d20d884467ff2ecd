"""Live uPlot charts of one tab: x and θ, z1..z4, u, d, Ĝ; the preview of x and θ. An
inertia wheel's run has its own set instead (the cart's hidden): θ, the wheel's speed φ̇
against the rig's wheel-speed limit (a band between dashed red lines), its z1..z4, the
torque τ (N·m) against the torque limit, d and Ĝ in N·m; its preview shows θ and φ̇.

The live charts grow with playback: each update sends the samples up to the playback time,
decimated by min/max buckets to at most ``MAX_POINTS`` points per chart, so every peak
survives. Bucket edges are fixed for a whole run, so a chart does not shimmer as it grows.
u is drawn as its envelope over each output bin (the core's ``u_min`` and ``u_max``), so a
force that alternates every control period shows as a band, not as an aliased constant.
Every y axis is fixed for the run by :mod:`cartpole_ftc.viewer.ticks`. While the tab has a
reference run, each line gets a dashed grey twin that draws the reference on the same axes.
The u chart also shows the actuator's limit as a faint band between two dashed red lines:
the rig's force limit, or for a DC motor the force its voltage limit gives at rest
(force_per_volt · voltage_limit: back-EMF takes from it once the cart moves), or else the
controller's own clip u_max; its legend entry says which. On a rig with sensors, the x/θ
chart can also draw what the controller measured (the encoders' counts with their noise),
thin, over the true x and θ. Time is in s; every axis names its unit.

A swing-up's run (and only it) draws θ wrapped to (−π, π], broken where it wraps, and adds
two charts hidden for every other run: a strip of its modes (swinging, balancing) and the
pole's energy against the upright energy (0 J) and the swing's target; its z samples are
null while it swings, and a null is a gap in every chart: decimation keeps the first null
of each gap, so no line is drawn across one (:mod:`cartpole_ftc.viewer.swing_up`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from viser import GuiApi, GuiUplotHandle, uplot

from cartpole_ftc.controllers.swingup import BALANCING, SWINGING
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.viewer import swing_up, ticks, writes
from cartpole_ftc.viewer.page_system import is_cartpole, is_wheel
from cartpole_ftc.viewer.recording import Recording

DEFAULT_REQUEST = SimulationRequest()
MAX_POINTS = 1200
CHART_HEIGHT = 150  # px
PADDING = (12, 6, 0, 0)  # px top, right, bottom, left: room for the top tick's label
STRIP_PADDING = (4, 6, 0, 10)  # px: without a y axis, room for the time axis' first label
REFERENCE_COLOUR = "#868e96"
REFERENCE_DASH = (6.0, 4.0)
REFERENCE_LABEL = "reference"  # the overlay's legend entries begin with it; the ghost's label
LINEAR, SYMMETRIC, LOG, STRIP = "linear", "symmetric", "log", "strip"
STRIP_HEIGHT = 96  # px: the mode strip's chart, legend and time axis
ENVELOPE_FILL = "#f08c0033"
LIMIT_COLOUR, LIMIT_FILL, LIMIT_DASH = "#e03131", "#e0313112", (3.0, 3.0)


@dataclass(frozen=True)
class Line:
    """One plotted series: a column of the recording, or a value ``derive``d from it."""

    column: str
    label: str
    color: str
    scale: str
    derive: Callable[[Recording], np.ndarray] | None = None
    width: float = 1.5
    points: bool = False  # draw markers, not a line (a single marked instant)
    referenced: bool = True  # overlaid by the reference's own values
    dash: tuple[float, ...] | None = None
    name: Callable[[Recording], str] | None = None  # the label for a run, if it depends on it
    measured: bool = False  # what the sensors gave: drawn when asked for and the run has them
    fill: str | None = None  # the colour filled down to the axis' floor under the line

    def label_for(self, recording: Recording | None) -> str:
        """The legend's entry for this line while ``recording`` is shown."""
        if self.name is None or recording is None:
            return self.label
        return self.name(recording)

    def values(self, recording: Recording) -> np.ndarray:
        """The series over every sample of ``recording``."""
        if self.measured and not recording.sensed:
            return np.full(len(recording.t), np.nan)
        if self.derive is not None:
            return self.derive(recording)
        if self.column == "d":
            return recording.disturbance
        return recording.column(self.column)


@dataclass(frozen=True)
class Chart:
    """A chart: its title, lines, y scales as (scale, axis label), how its axes are fitted
    (LINEAR: to the data; SYMMETRIC: about a shared zero; LOG: decades; STRIP: [0, 1] with
    no ticks), its bands (pairs of line indices whose area between is filled), the runs it
    is shown for (``applies``; None: every run) and its height (px; None: the set's)."""

    title: str
    lines: tuple[Line, ...]
    axes: tuple[tuple[str, str], ...]
    fit: str = LINEAR
    bands: tuple[tuple[int, int, str], ...] = field(default=())  # (line, line, fill colour)
    applies: Callable[[SimulationRequest], bool] | None = None
    height: int | None = None

    def shown_for(self, recording: Recording) -> bool:
        """Whether this chart is drawn while ``recording`` is shown."""
        return self.applies is None or self.applies(recording.request)

    @property
    def shown_for_default(self) -> bool:
        """Whether it is drawn for the default request (the cart–pole's), before any run
        is loaded."""
        return self.applies is None or self.applies(DEFAULT_REQUEST)


def _external(recording: Recording) -> np.ndarray:
    return recording.disturbance


def settled_change(recording: Recording) -> np.ndarray:
    """Ĝ − Ĝ(t_s) in mN from the settling time t_s on (NaN before it, and throughout a run
    that never settled): on its own axis, the 8e-5 N that a 1 N disturbance adds to Ĝ
    after a transient of 0.2 N shows."""
    change = np.full(len(recording.t), np.nan)
    settled = recording.run.settling_time
    if settled is None:
        return change
    g_hat = recording.column("g_hat")
    start = min(int(np.searchsorted(recording.t, settled)), len(recording.t) - 1)
    change[start:] = (g_hat[start:] - g_hat[start]) * 1e3
    return change


Limit = Callable[[SimulationRequest], "tuple[float, str] | None"]
Applies = Callable[[SimulationRequest], bool]


def force_limit(request: SimulationRequest) -> tuple[float, str] | None:
    """The largest force the cart can get (N) and what sets it: the rig's force limit, its
    DC motor's voltage limit at rest, or the controller's clip u_max; None for no limit."""
    rig = request.rig
    actuator = rig.actuator if rig is not None else None
    if actuator is not None and actuator.kind == "force":
        assert actuator.limit is not None  # the schema requires it of this kind
        return actuator.limit, "the rig's force limit"
    if actuator is not None:
        assert actuator.voltage_limit is not None and actuator.force_per_volt is not None
        at_rest = actuator.force_per_volt * actuator.voltage_limit
        return at_rest, f"the motor at rest, {actuator.voltage_limit:g} V"
    return _clip(request)


def torque_limit(request: SimulationRequest) -> tuple[float, str] | None:
    """The largest torque the inertia wheel's motor gives (N·m) and what sets it: the least
    of the rig's torque limit and the controller's clip u_max (the loop clips to both);
    None for no limit."""
    rig_limit = request.rig.torque_limit if request.rig is not None else None
    clip = _clip(request)
    if rig_limit is not None and (clip is None or rig_limit <= clip[0]):
        return rig_limit, "the rig's torque limit"
    return clip


def _clip(request: SimulationRequest) -> tuple[float, str] | None:
    u_max = request.controller.u_max
    return None if u_max is None else (u_max, "the controller's clip u_max")


def wheel_speed_limit(request: SimulationRequest) -> tuple[float, str] | None:
    """The wheel speed (rad/s) past which the inertia wheel's rig trips the run; None."""
    limit = request.rig.wheel_speed_limit if request.rig is not None else None
    return None if limit is None else (limit, "the rig's wheel-speed limit: the run trips")


def _limit(sign: float, found: Limit = force_limit) -> Callable[[Recording], np.ndarray]:
    def values(recording: Recording) -> np.ndarray:
        limit = found(recording.request)
        return np.full(len(recording.t), np.nan if limit is None else sign * limit[0])

    return values


def _limit_name(
    sign: str, found: Limit = force_limit, unit: str = "N"
) -> Callable[[Recording], str]:
    def name(recording: Recording) -> str:
        limit = found(recording.request)
        if limit is None:
            return f"{sign}limit: none"
        what = f" ({limit[1]})" if sign == "+" else ""
        return f"{sign}limit {limit[0]:.4g} {unit}{what}"

    return name


def limit_lines(scale: str, unit: str, found: Limit) -> tuple[Line, Line]:
    """The dashed red ±limit lines of a chart whose band between them is the limit's."""
    return tuple(  # type: ignore[return-value]
        Line(
            f"limit_{'high' if sign > 0 else 'low'}",
            f"{mark}limit ({unit})",
            LIMIT_COLOUR,
            scale,
            derive=_limit(sign, found),
            width=1.0,
            referenced=False,
            dash=LIMIT_DASH,
            name=_limit_name(mark, found, unit),
        )
        for sign, mark in ((1.0, "+"), (-1.0, "−"))
    )


def drawn_angle(name: str) -> Callable[[Recording], np.ndarray]:
    """The θ column ``name`` as a chart draws it: a swing-up's wrapped to (−π, π] and
    broken where it wraps, any other run's as recorded."""

    def values(recording: Recording) -> np.ndarray:
        theta = recording.column(name)
        if swing_up.is_swing_up(recording.request):
            return swing_up.wrapped_with_breaks(theta)
        return theta

    return values


def angle_name(label: str) -> Callable[[Recording], str]:
    """θ's legend entry ``label`` (``θ (rad)``), saying ``wrapped`` for a swing-up."""

    def name(recording: Recording) -> str:
        if not swing_up.is_swing_up(recording.request):
            return label
        return label.replace(" (rad)", " wrapped to (−π, π] (rad)")

    return name


def _energy(recording: Recording) -> np.ndarray:
    """The pole's energy, J (NaN throughout for a run that is not a swing-up: a
    reference's)."""
    if not swing_up.is_swing_up(recording.request):
        return np.full(len(recording.t), np.nan)
    return recording.column("energy")


def _upright(recording: Recording) -> np.ndarray:
    return np.zeros(len(recording.t))


def _target(recording: Recording) -> np.ndarray:
    """The swing law's target E_0, J, above the upright energy: where it starts, when it climbs
    (``energy_step``), as the label says."""
    swing = recording.request.controller.swing
    return np.full(len(recording.t), np.nan if swing is None else swing.energy_margin)


def _target_name(recording: Recording) -> str:
    swing = recording.request.controller.swing
    if swing is None:
        return "swing target E₀ (J)"
    if swing.energy_step > 0:  # the line is its start; it climbs at each turn short
        return f"swing target E₀ from {swing.energy_margin:g} J, +{swing.energy_step:g} J a turn"
    return f"swing target E₀ ({swing.energy_margin:g} J)"


def _strip(mode: int) -> Callable[[Recording], np.ndarray]:
    """The strip of one mode (NaN throughout for a run that is not a swing-up)."""

    def values(recording: Recording) -> np.ndarray:
        if not swing_up.is_swing_up(recording.request):
            return np.full(len(recording.t), np.nan)
        return swing_up.mode_strip(recording.run, mode)

    return values


def _strip_line(mode: int, colour: str) -> Line:
    """The mode strip's line of ``mode``: its fill is the strip (no stroke, which would
    draw the zeros too), ``colour`` (#rrggbb) at 40 %."""
    name = swing_up.mode_name(mode)
    return Line(
        name,
        f"{name} (mode {mode})",
        colour,
        "mode",
        derive=_strip(mode),
        width=0.0,
        referenced=False,
        fill=colour + "66",
    )


X_THETA = Chart(
    "Cart position x and pole angle θ",
    (
        Line("x", "x (m)", "#1c7ed6", "m"),
        Line(
            "theta",
            "θ (rad)",
            "#e8590c",
            "rad",
            derive=drawn_angle("theta"),
            name=angle_name("θ (rad)"),
        ),
        Line(
            "x_measured",
            "x measured (m)",
            "#0b3d91",
            "m",
            width=1.0,
            referenced=False,
            measured=True,
        ),
        Line(
            "theta_measured",
            "θ measured (rad)",
            "#862e0b",
            "rad",
            derive=drawn_angle("theta_measured"),
            width=1.0,
            referenced=False,
            measured=True,
            name=angle_name("θ measured (rad)"),
        ),
    ),
    (("m", "x (m)"), ("rad", "θ (rad)")),
    fit=SYMMETRIC,
    applies=is_cartpole,
)
MODES = Chart(
    "Swing-up mode: swinging, then balancing once caught",
    (_strip_line(SWINGING, "#f08c00"), _strip_line(BALANCING, "#2f9e44")),
    (("mode", "mode (0, 1)"),),
    fit=STRIP,
    applies=swing_up.is_swing_up,
    height=STRIP_HEIGHT,
)
ENERGY = Chart(
    "Pole energy E against the upright energy (0 J)",
    (
        Line("energy", "E (J)", "#1971c2", "J", derive=_energy),
        Line(
            "upright",
            "upright at rest (0 J)",
            "#495057",
            "J",
            derive=_upright,
            width=1.0,
            referenced=False,
            dash=LIMIT_DASH,
        ),
        Line(
            "target",
            "swing target E₀ (J)",
            "#2f9e44",
            "J",
            derive=_target,
            width=1.0,
            referenced=False,
            dash=LIMIT_DASH,
            name=_target_name,
        ),
    ),
    (("J", "E (J)"),),
    applies=swing_up.is_swing_up,
)


def normal_form_chart(title: str, units: tuple[str, ...], applies: Applies) -> Chart:
    """z1…z4 on one axis, each labelled with its unit (a system's own)."""
    colours = ("#1c7ed6", "#37b24d", "#e8590c", "#ae3ec9")
    lines = tuple(
        Line(f"z{i}", f"z{i} ({unit})", colour, "z")
        for i, (unit, colour) in enumerate(zip(units, colours, strict=True), start=1)
    )
    return Chart(title, lines, (("z", "z (SI)"),), applies=applies)


def envelope_chart(title: str, symbol: str, unit: str, found: Limit, applies: Applies) -> Chart:
    """The input's envelope over each sample bin, between its ±limit band."""
    return Chart(
        f"{title}: least and greatest in each sample bin",
        (
            Line("u_max", f"{symbol} max ({unit})", "#f08c00", unit, width=1.0),
            Line("u_min", f"{symbol} min ({unit})", "#e67700", unit, width=1.0),
            *limit_lines(unit, unit, found),
        ),
        ((unit, f"{symbol} ({unit})"),),
        bands=((0, 1, ENVELOPE_FILL), (2, 3, LIMIT_FILL)),
        applies=applies,
    )


def disturbance_chart(where: str, unit: str, applies: Applies) -> Chart:
    """The disturbance and kicks, in the input's ``unit``, acting ``where``."""
    return Chart(
        f"Disturbance and kicks d {where}",
        (Line("d", f"d ({unit})", "#7048e8", unit, derive=_external),),
        ((unit, f"d ({unit})"),),
        applies=applies,
    )


def adaptive_gain_chart(unit: str, applies: Applies) -> Chart:
    """Ĝ in the input's ``unit`` and, on its own axis, its change once settled (milli-)."""
    milli = f"m{unit}"
    return Chart(
        "Adaptive gain Ĝ (8.65) and its change once settled",
        (
            Line("g_hat", f"Ĝ ({unit})", "#2f9e44", unit),
            Line("g_change", f"ΔĜ ({milli})", "#087f5b", milli, derive=settled_change, width=1.0),
        ),
        ((unit, f"Ĝ ({unit})"), (milli, f"ΔĜ ({milli})")),
        applies=applies,
    )


U_ENVELOPE = envelope_chart("Control force u", "u", "N", force_limit, is_cartpole)
# The inertia wheel's charts (:mod:`cartpole_ftc.systems.inertia_wheel`): its torque τ in
# N·m, the wheel's speed φ̇ against the rig's limit, its own normal form's units.
WHEEL_CHARTS = (
    Chart(
        "Pendulum angle θ",
        (Line("theta", "θ (rad)", "#e8590c", "rad"),),
        (("rad", "θ (rad)"),),
        fit=SYMMETRIC,
        applies=is_wheel,
    ),
    Chart(
        "Wheel speed φ̇ against the rig's wheel-speed limit",
        (
            Line("phi_dot", "φ̇ (rad/s)", "#1c7ed6", "rad/s"),
            *limit_lines("rad/s", "rad/s", wheel_speed_limit),
        ),
        (("rad/s", "φ̇ (rad/s)"),),
        fit=SYMMETRIC,
        bands=((1, 2, LIMIT_FILL),),
        applies=is_wheel,
    ),
    normal_form_chart(
        "Normal form z1…z4 of the inertia wheel",
        ("kg·m²·s²", "kg·m²·s", "kg·m²", "kg·m²/s"),
        is_wheel,
    ),
    envelope_chart("Motor torque τ", "τ", "N·m", torque_limit, is_wheel),
    disturbance_chart("on the wheel's motor", "N·m", is_wheel),
    adaptive_gain_chart("N·m", is_wheel),
)
CHARTS = (
    X_THETA,
    MODES,
    ENERGY,
    normal_form_chart("Normal form z1…z4 (8.73)", ("m", "m/s", "rad", "rad/s"), is_cartpole),
    U_ENVELOPE,
    disturbance_chart("on the cart", "N", is_cartpole),
    adaptive_gain_chart("N", is_cartpole),
    *WHEEL_CHARTS,
)
PREVIEW = Chart(
    "Preview: x and θ of the whole run for these settings",
    (
        Line("x", "x (m)", "#74c0fc", "m"),
        Line(
            "theta",
            "θ (rad)",
            "#ffa94d",
            "rad",
            derive=drawn_angle("theta"),
            name=angle_name("θ (rad)"),
        ),
    ),
    (("m", "x (m)"), ("rad", "θ (rad)")),
    fit=SYMMETRIC,
    applies=is_cartpole,
)
WHEEL_PREVIEW = Chart(
    "Preview: θ and the wheel's speed φ̇ of the whole run for these settings",
    (
        Line("theta", "θ (rad)", "#ffa94d", "rad"),
        Line("phi_dot", "φ̇ (rad/s)", "#74c0fc", "rad/s"),
    ),
    (("rad", "θ (rad)"), ("rad/s", "φ̇ (rad/s)")),
    fit=SYMMETRIC,
    applies=is_wheel,
)
PREVIEWS = (PREVIEW, WHEEL_PREVIEW)


def bucket_width(
    total_rows: int, series: int, max_points: int = MAX_POINTS, extra: int = 0, gaps: int = 0
) -> int:
    """Rows per min/max bucket so that a whole run of ``total_rows`` fits ``max_points``.

    Each bucket keeps at most 2·``series`` rows (every series' min and max) plus ``extra``;
    the first and last rows and the first row of each of the run's ``gaps`` are always
    kept, so the buckets share what the gaps leave.
    """
    if total_rows <= max_points:
        return 1
    per_bucket = 2 * series + extra
    buckets = max(1, (max_points - 2 - gaps) // per_bucket)
    return math.ceil(total_rows / buckets)


def gap_starts(values: np.ndarray) -> np.ndarray:
    """Rows of ``values`` (rows, series) where some series is NaN after a finite value: the
    first null of each gap, sorted. Kept among the plotted rows, they stop uPlot from
    drawing a line from the finite value before a gap to the one after it."""
    missing = np.isnan(values)
    starts = missing[1:] & ~missing[:-1]
    return np.flatnonzero(starts.any(axis=1)) + 1


def varying(values: np.ndarray) -> tuple[int, int]:
    """(series that vary, 1 if any does not) among the columns of ``values``: a column that
    is all NaN or constant (an absent measurement, a force limit) keeps only the first row
    of each bucket, shared by all such columns."""
    finite = np.isfinite(values)
    spans = [
        np.ptp(values[finite[:, k], k]) if finite[:, k].any() else 0.0
        for k in range(values.shape[1])
    ]
    moving = sum(1 for span in spans if span > 0)
    return moving, int(moving < values.shape[1])


def decimate(values: np.ndarray, width: int) -> np.ndarray:
    """Indices of the rows to plot: each series' min and max in every ``width`` rows.

    ``values`` has shape (rows, series) and may hold NaN (z outside |θ| < π/2, a swing-up's
    z while it swings, θ where it wraps); a bucket whose values are all NaN keeps its first
    row, and the first row of every gap is kept (:func:`gap_starts`). Indices are sorted and
    unique, and always include the first and the last row.
    """
    rows = values.shape[0]
    if width <= 1 or rows <= 2:
        return np.arange(rows)
    buckets = math.ceil(rows / width)
    padded = np.full((buckets * width, values.shape[1]), np.nan)
    padded[:rows] = values
    keep = np.concatenate([extremes(padded, width).ravel(), [0, rows - 1], gap_starts(values)])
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
        # The complete buckets' extremes, sorted and each once: the first k buckets' are a
        # prefix of them (bucket b holds rows b·width … (b + 1)·width − 1).
        self.complete = np.unique(extremes(values[: complete * width], width)) if complete else None
        self.gaps = gap_starts(values)  # a prefix's gaps are those that start inside it

    def keep(self, rows: int) -> np.ndarray:
        """The same indices as ``decimate(values[:rows], width)``."""
        if self.width <= 1 or rows <= 2 or self.complete is None:
            return decimate(self.values[:rows], self.width)
        kept = self._extremes(rows)
        gaps = self.gaps[: np.searchsorted(self.gaps, rows)]
        return np.union1d(kept, gaps) if gaps.size else kept

    def _extremes(self, rows: int) -> np.ndarray:
        """The buckets' extremes and the first and last rows of ``values[:rows]``."""
        start = (rows // self.width) * self.width  # the bucket still filling starts here
        head = self.complete[: np.searchsorted(self.complete, start)]
        ends = [0, rows - 1]
        if rows > start:
            filling = self.values[start:rows]
            ends += (extremes(filling, len(filling)).ravel() + start).tolist()
        tail = np.unique(ends)[1:]  # rows − 1 and the filling bucket's: ≥ start − 1
        if head.size == 0 or head[0] != 0:
            head = np.concatenate([[0], head])
        if tail.size and tail[0] == head[-1]:
            tail = tail[1:]
        return np.concatenate([head, tail])


def resampled(reference: Recording, times: np.ndarray, values: np.ndarray) -> np.ndarray:
    """A reference series (sampled at ``reference.t``) at ``times``; NaN after its end."""
    return np.interp(times, reference.t, values, right=np.nan)


def chart_values(
    recording: Recording,
    chart: Chart,
    reference: Recording | None = None,
    measured: bool = False,
) -> np.ndarray:
    """The values a chart shows at the run's samples, shape (rows, series): its lines, then
    the reference's twins of the lines it overlays; the measured lines are NaN unless
    ``measured`` is asked for (hidden, they cost no points)."""
    nothing = np.full(len(recording.t), np.nan)
    columns = [
        nothing if line.measured and not measured else line.values(recording)
        for line in chart.lines
    ]
    if reference is not None:
        columns += [
            resampled(reference, recording.t, line.values(reference))
            for line in chart.lines
            if line.referenced
        ]
    return np.column_stack(columns)


def chart_data(
    recording: Recording, values: np.ndarray, rows: int, width: int
) -> tuple[np.ndarray, ...]:
    """(t, series…) of the first ``rows`` samples of ``values``, decimated with ``width``."""
    shown = values[:rows]
    keep = decimate(shown, width)
    return (recording.t[keep], *shown[keep].T)


def prefix_data(recording: Recording, prefixes: Prefixes, rows: int) -> tuple[np.ndarray, ...]:
    """:func:`chart_data` from a run's :class:`Prefixes`: the same arrays."""
    keep = prefixes.keep(rows)
    return (recording.t[keep], *prefixes.values[keep].T)


def time_scale(end: float) -> dict[str, uplot.Scale]:
    """The x scale fixed to the whole run [0, end] s, so curves grow left to right."""
    return {"x": {"time": False, "range": (0.0, max(end, 1e-6))}}


def series_of(
    chart: Chart, referenced: bool, recording: Recording | None = None, measured: bool = False
) -> tuple[uplot.Series, ...]:
    """uPlot's series: t, the lines (labelled for ``recording``), and the reference's dashed
    grey twins if wanted; the measured lines are hidden unless ``measured`` is asked for and
    ``recording`` has sensors."""
    series: list[uplot.Series] = [{"label": "t (s)"}]
    for line in chart.lines:
        item: uplot.Series = {
            "label": line.label_for(recording),
            "stroke": line.color,
            "width": 0.0 if line.points else line.width,
            "scale": line.scale,
        }
        if line.dash is not None:
            item["dash"] = line.dash
        if line.measured:
            item["show"] = measured and recording is not None and recording.sensed
        if line.points:
            item["points"] = {"show": True, "size": 9.0, "fill": line.color}
        if line.fill is not None:
            item["fill"] = line.fill
        series.append(item)
    if referenced:
        series += [
            {
                "label": f"{REFERENCE_LABEL} {line.label}",
                "stroke": REFERENCE_COLOUR,
                "width": 1.2,
                "dash": REFERENCE_DASH,
                "scale": line.scale,
            }
            for line in chart.lines
            if line.referenced
        ]
    return tuple(series)


def axis_ticks(chart: Chart, values: np.ndarray) -> list[ticks.Ticks]:
    """Each y scale's fixed axis for ``values`` (rows, series) of ``chart``."""
    scales = [line.scale for line in chart.lines]
    scales += [line.scale for line in chart.lines if line.referenced]
    scales = scales[: values.shape[1]]
    found = []
    for scale, _ in chart.axes:
        mine = values[:, [i for i, s in enumerate(scales) if s == scale]]
        if chart.fit == LOG:
            found.append(ticks.log_ticks())
            continue
        if chart.fit == STRIP:
            found.append(ticks.Ticks(0.0, 1.0, (), ()))
            continue
        fit = ticks.symmetric_range if chart.fit == SYMMETRIC else ticks.fitted_range
        found.append(ticks.linear_ticks(*fit(mine)))
    return found


def scales_and_axes(
    chart: Chart, end: float, fitted: list[ticks.Ticks]
) -> tuple[dict[str, uplot.Scale], tuple[uplot.Axis, ...]]:
    """uPlot's scales and axes: x over [0, end] s, each y scale fixed to its ticks."""
    scales = time_scale(end)
    axes: list[uplot.Axis] = [{"label": "t (s)", "labelSize": 16, "size": 34}]
    for i, ((scale, title), found) in enumerate(zip(chart.axes, fitted, strict=True)):
        scales[scale] = {"range": (found.low, found.high), "auto": False}
        if chart.fit == LOG:
            scales[scale].update({"distr": 3, "log": 10})
        if chart.fit == STRIP:  # the legend names the strips: a y axis would only crowd it
            axes.append({"scale": scale, "show": False})
            continue
        axes.append(
            {
                "scale": scale,
                "label": title,
                "side": 3 if i == 0 else 1,
                "grid": {"show": i == 0},
                "splits": found.splits,
                "values": found.labels,
                "size": found.size,
                "labelSize": 18,
                "labelGap": 2,
            }
        )
    return scales, tuple(axes)


def add_chart(gui: GuiApi, chart: Chart, height: int = CHART_HEIGHT) -> GuiUplotHandle:
    """A uPlot chart for ``chart`` with a single point at t = 0 until data arrives (``height``
    px unless the chart has its own), hidden until a run it applies to is loaded if it
    applies only to some."""
    empty = tuple(np.zeros(1) for _ in range(len(chart.lines) + 1))
    scales, axes = scales_and_axes(chart, 1.0, axis_ticks(chart, np.zeros((1, 1))))
    return gui.add_uplot(
        empty,
        series_of(chart, False),
        title=chart.title,
        scales=scales,
        axes=axes,
        bands=tuple({"series": (a + 1, b + 1), "fill": fill} for a, b, fill in chart.bands),
        height=chart.height or height,
        aspect=2.0,
        padding=STRIP_PADDING if chart.fit == STRIP else PADDING,
        visible=chart.shown_for_default,
    )


class ChartSet:
    """Charts that show a recording up to a time, with an optional reference run; one tab's
    live plots, its convergence view or its preview."""

    def __init__(self, gui: GuiApi, charts: tuple[Chart, ...], height: int = CHART_HEIGHT):
        self.charts = charts
        self.handles = [add_chart(gui, chart, height) for chart in charts]
        self.widths = [1] * len(charts)
        self.values: list[np.ndarray] = [np.zeros((1, len(c.lines))) for c in charts]
        self.referenced = False
        self.series = [series_of(chart, False) for chart in charts]  # as the browser has them
        self.prefixes: list[Prefixes] = []  # each chart's extremes of the loaded run
        self.shown = [chart.applies is None for chart in charts]  # drawn for the loaded run

    def load(
        self, recording: Recording, reference: Recording | None = None, measured: bool = False
    ) -> None:
        """Prepare for a new recording (and reference): values, axes and bucket widths;
        ``measured``: draw what the sensors gave, if the run has sensors."""
        total = len(recording.t)
        self.shown = [chart.shown_for(recording) for chart in self.charts]
        # A hidden chart is another system's, whose columns this run lacks: it holds a row.
        self.values = [
            chart_values(recording, chart, reference, measured)
            if shown
            else np.zeros((1, len(series_of(chart, reference is not None)) - 1))
            for chart, shown in zip(self.charts, self.shown, strict=True)
        ]
        self.widths = [self._width(total, values) for values in self.values]
        self.prefixes = [Prefixes(v, w) for v, w in zip(self.values, self.widths, strict=True)]
        referenced = reference is not None
        for i, (handle, chart, values) in enumerate(
            zip(self.handles, self.charts, self.values, strict=True)
        ):
            if handle.visible != self.shown[i]:
                handle.visible = self.shown[i]
            scales, axes = scales_and_axes(chart, recording.end, axis_ticks(chart, values))
            handle.scales = scales
            handle.axes = axes
            labelled = recording if self.shown[i] else None
            series = series_of(chart, referenced, labelled, measured)
            if referenced != self.referenced:
                self._reseries(handle, series, values.shape[1], referenced)
            elif series != self.series[i]:  # a label that names this run's limit
                handle.series = series
            self.series[i] = series
        self.referenced = referenced

    @staticmethod
    def _width(total: int, values: np.ndarray) -> int:
        """The bucket width of a chart's ``values`` over a run of ``total`` rows."""
        moving, extra = varying(values)
        return bucket_width(total, moving, extra=extra, gaps=len(gap_starts(values)))

    @staticmethod
    def _reseries(
        handle: GuiUplotHandle, series: tuple[uplot.Series, ...], count: int, referenced: bool
    ) -> None:
        """Add or drop the reference's twins. uPlot must never hold fewer data columns than
        series: the columns grow before the series, and shrink after them."""
        placeholder = tuple(np.zeros(1) for _ in range(count + 1))
        if referenced:
            handle.data = placeholder
            handle.series = series
        else:
            handle.series = series
            handle.data = placeholder

    def show(self, recording: Recording, t: float) -> int:
        """Show the samples up to ``t`` s; returns the bytes of data sent (8 per value)."""
        rows = recording.rows_until(t)
        sent = 0
        for handle, prefixes, shown in zip(self.handles, self.prefixes, self.shown, strict=True):
            if not shown:
                continue  # hidden for this run: nothing to send
            data = prefix_data(recording, prefixes, rows)
            writes.data(handle, data)  # many times a second per tab: no per-array checks
            sent += sum(column.nbytes for column in data)
        return sent

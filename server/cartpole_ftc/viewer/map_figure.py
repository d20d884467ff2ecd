"""A region-of-attraction map as a figure of the right panel: a uPlot scatter of its cells.

Pure functions from a :class:`~cartpole_ftc.analysis.map.MapResult` to what the chart shows
(no widgets here). Each cell is one marker at its two fields' values, sized to tile the
plot; its colour says how the run from there ended. Every colour is a series of its own, so
the chart's legend names each one with its count: converged cells on a ramp of up to
:data:`BINS` bins of settling time (s) or peak force (N), fast or gentle the bright end (or
one green when coloured by status); completed without settling grey; diverged dark red;
tripped (the rig's track or watchdog) magenta; a swing-up never caught (the swing never
brought the pole to the catch angle) light blue, and lost (caught, then lost for good)
orange. The chosen cell is ringed in black. The axes name the fields in words with their
units (:data:`FIELD_WORDS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from cartpole_ftc.analysis.map import MapResult

# The fields a map can sweep from the page, in words with their units: fields the page's
# inputs hold, so that a cell played from the page is that cell (a swing-up's own fields,
# which it has no inputs for, are mapped over REST and the CLI).
FIELD_WORDS = {
    "initial_state.x": "initial cart position x0 (m)",
    "initial_state.x_dot": "initial cart velocity ẋ0 (m/s)",
    "initial_state.theta": "initial pole angle θ0 (rad; 0 upright, π hanging)",
    "initial_state.theta_dot": "initial pole rate θ̇0 (rad/s)",
    "plant.cart_mass": "true cart mass M (kg)",
    "plant.pole_mass": "true pole mass m (kg)",
    "plant.pole_length": "true pole length l (m)",
    "controller.beta[0]": "gain β1 (no unit)",
    "controller.beta[1]": "gain β2 (no unit)",
    "controller.beta[2]": "gain β3 (no unit)",
    "controller.beta[3]": "gain β4 (no unit)",
    "controller.gamma": "adaptation rate γ (no unit)",
    "disturbance.amplitude": "disturbance amplitude A (N)",
}
# Viridis at five stops: slow (dark blue) to fast (yellow) settling, or high to low force.
RAMP = np.array([(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)])
BINS = 5
CONVERGED, COMPLETED, DIVERGED = (60, 170, 90), (190, 190, 190), (150, 30, 30)
TRIPPED = (214, 51, 132)  # magenta: on neither the ramp nor the failure's red
# A swing-up's: pale blue (nothing happened, the pole still swings), orange (caught, then lost)
NEVER_CAUGHT, LOST = (150, 200, 235), (240, 140, 20)
STATUS_COLOURS = {
    "completed": COMPLETED,
    "diverged": DIVERGED,
    "tripped": TRIPPED,
    "never_caught": NEVER_CAUGHT,
    "lost": LOST,
}
STATUS_WORDS = {
    "converged": "converged",
    "completed": "completed, not settled",
    "diverged": "diverged",
    "tripped": "tripped (track or watchdog)",
    "never_caught": "never caught (no catch)",
    "lost": "lost after a catch",
}
UNITS = {"settling_time": "s", "peak_force": "N"}
CHOSEN_COLOUR = "#000000"
PLOT_PX = 300  # about the plot's width and height in the 400 px panel


@dataclass(frozen=True)
class CellClass:
    """One colour of the map: its legend entry, RGB (0–255) and which cells have it."""

    label: str
    colour: tuple[int, int, int]
    members: np.ndarray  # bool, one per cell


def field_words(path: str) -> str:
    """A swept field in words with its unit; the path itself for a field not listed."""
    return FIELD_WORDS.get(path, path)


def ramp(fractions: np.ndarray) -> np.ndarray:
    """RGB (0–255) of values in [0, 1] on :data:`RAMP` (1 is the top of the ramp)."""
    stops = np.linspace(0.0, 1.0, len(RAMP))
    return np.stack([np.interp(fractions, stops, RAMP[:, k]) for k in range(3)], axis=1)


def _ramp_classes(result: MapResult, converged: np.ndarray) -> list[CellClass]:
    """The converged cells in bins of the coloured metric, fast (or gentle) ones bright;
    the bins no cell falls in are left out."""
    key = result.color_by
    values = np.array([getattr(c, key) or 0.0 for c in result.cells], dtype=float)
    low, high = float(values[converged].min()), float(values[converged].max())
    bins = BINS if high > low else 1
    edges = np.linspace(low, high, bins + 1)
    index = np.clip(np.searchsorted(edges, values, side="right") - 1, 0, bins - 1)
    name, unit = key.replace("_", " "), UNITS[key]
    classes = []
    for k in range(bins):
        members = converged & (index == k)
        brightness = 1.0 - (k + 0.5) / bins if bins > 1 else 1.0
        colour = tuple(round(float(c)) for c in ramp(np.array([brightness]))[0])
        label = f"{name} {edges[k]:.3g}–{edges[k + 1]:.3g} {unit} ({int(members.sum())})"
        if members.any():  # a colour no cell has needs no legend entry
            classes.append(CellClass(label, colour, members))
    return classes


def cell_classes(result: MapResult) -> list[CellClass]:
    """The map's colours, each with its cells: the converged ones (a ramp, or one green),
    then completed, diverged, tripped, never caught and lost; a status no cell has is left
    out."""
    status = np.array([cell.status for cell in result.cells])
    converged = status == "converged"
    if result.color_by == "status" or not converged.any():
        label = f"{STATUS_WORDS['converged']} ({int(converged.sum())})"
        classes = [CellClass(label, CONVERGED, converged)] if converged.any() else []
    else:
        classes = _ramp_classes(result, converged)
    for name, colour in STATUS_COLOURS.items():
        members = status == name
        if members.any():
            classes.append(
                CellClass(f"{STATUS_WORDS[name]} ({int(members.sum())})", colour, members)
            )
    return classes


def cell_colours(result: MapResult) -> np.ndarray:
    """Each cell's RGB (0–255), shape (cells, 3): every cell has its class's colour."""
    colours = np.zeros((len(result.cells), 3))
    for found in cell_classes(result):
        colours[found.members] = found.colour
    return colours


def _css(colour: tuple[int, int, int]) -> str:
    return "#{:02x}{:02x}{:02x}".format(*colour)


def marker_size(result: MapResult) -> float:
    """A marker's diameter (px) so that the cells about tile the plot."""
    cells = max(axis.steps for axis in result.axes)
    return float(min(30.0, max(4.0, PLOT_PX / cells)))


def figure_series(result: MapResult, classes: list[CellClass]) -> tuple[dict[str, Any], ...]:
    """uPlot's series: the first field, one marker series per colour, the chosen cell's ring."""
    size = marker_size(result)
    series: list[dict[str, Any]] = [{"label": field_words(result.axes[0].path)}]
    for found in classes:
        colour = _css(found.colour)
        series.append(
            {
                "label": found.label,
                "stroke": colour,
                "width": 0.0,
                "scale": "y",
                "points": {"show": True, "size": size, "fill": colour, "stroke": colour},
            }
        )
    ring = {"show": True, "size": size + 6, "fill": "rgba(0,0,0,0)", "stroke": CHOSEN_COLOUR}
    series.append(
        {
            "label": "chosen cell",
            "stroke": CHOSEN_COLOUR,
            "width": 0.0,
            "scale": "y",
            "points": {**ring, "width": 2.0},
        }
    )
    return tuple(series)


def figure_data(
    result: MapResult, classes: list[CellClass], chosen: int | None
) -> tuple[np.ndarray, ...]:
    """(first field's values, one column per colour, the chosen cell's), one row per cell in
    ascending order of the first field (as uPlot wants); NaN where a row is not drawn."""
    values = np.array([cell.values for cell in result.cells], dtype=float)
    order = np.argsort(values[:, 0], kind="stable")
    across, up = values[order, 0], values[order, 1]
    columns = [np.where(found.members[order], up, np.nan) for found in classes]
    ring = np.full(len(order), np.nan)
    if chosen is not None:
        ring[order == chosen] = values[chosen, 1]
    return (across, *columns, ring)


def _span(start: float, stop: float, steps: int) -> tuple[float, float]:
    """An axis's range: its grid with half a cell's margin at both ends."""
    low, high = min(start, stop), max(start, stop)
    half = (high - low) / (steps - 1) / 2 if high > low else 0.5
    return low - half, high + half


def figure_layout(result: MapResult) -> tuple[dict[str, Any], tuple[dict[str, Any], ...]]:
    """uPlot's scales and axes: each field over its grid, named in words with its unit."""
    a, b = result.axes
    scales = {
        "x": {"time": False, "auto": False, "range": _span(a.start, a.stop, a.steps)},
        "y": {"auto": False, "range": _span(b.start, b.stop, b.steps)},
    }
    axes = (
        {"label": field_words(a.path), "labelSize": 18, "size": 34},
        {"scale": "y", "label": field_words(b.path), "labelSize": 18, "size": 46},
    )
    return scales, axes


def nearest_cell(result: MapResult, across: int, up: int) -> int:
    """The index of the cell at grid position (``across``, ``up``), both counted from 1 and
    clipped to the grid (cell ``i`` is at ``(i // steps1, i % steps1)``)."""
    n0, n1 = result.axes[0].steps, result.axes[1].steps
    i = min(max(across, 1), n0) - 1
    j = min(max(up, 1), n1) - 1
    return i * n1 + j


def middle(steps: int) -> int:
    """The grid position (from 1) in the middle of an axis of ``steps`` points."""
    return math.ceil(steps / 2)

"""Facts about the map's figure: every cell has its status's colour, every colour a legend
entry, the axes say the fields in words with units, and the chosen cell is ringed."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from cartpole_ftc.analysis.map import MapResult
from cartpole_ftc.viewer.map_figure import (
    COMPLETED,
    DIVERGED,
    LOST,
    NEVER_CAUGHT,
    TRIPPED,
    cell_classes,
    cell_colours,
    figure_data,
    figure_layout,
    figure_series,
    nearest_cell,
)

STATUSES = ["converged", "tripped", "completed", "diverged", "tripped", "converged"]
SETTLING = [2.0, None, None, None, None, 4.0]


def a_map(
    statuses: list[str], settling: list[float | None], color_by: str, across=(0.0, 1.0)
) -> MapResult:
    """A 2 × 3 map with the given statuses, cell by cell (first axis slowest)."""
    xs = np.linspace(*across, 2)
    cells = [
        {
            "values": [float(xs[i // 3]), float(i % 3)],
            "status": s,
            "settling_time": t,
            "peak_force": 1.0,
        }
        for i, (s, t) in enumerate(zip(statuses, settling, strict=True))
    ]
    return MapResult.model_validate(
        {
            "base": {},
            "axes": [
                {"path": "initial_state.x", "from": across[0], "to": across[1], "steps": 2},
                {"path": "initial_state.theta", "from": 0.0, "to": 2.0, "steps": 3},
            ],
            "color_by": color_by,
            "stop_when_settled": True,
            "counts": {s: statuses.count(s) for s in set(statuses)},
            "cells": cells,
        }
    )


def test_tripped_cells_have_their_own_colour_whatever_the_memory_held():
    for color_by in ("settling_time", "status"):
        colours = cell_colours(a_map(STATUSES, SETTLING, color_by))
        assert np.all(colours[[1, 4]] == TRIPPED)
        assert np.all(colours[2] == COMPLETED) and np.all(colours[3] == DIVERGED)
        assert np.all((colours >= 0) & (colours <= 255))


SWING_STATUSES = ["converged", "never_caught", "lost", "never_caught", "tripped", "completed"]


def test_a_swing_up_never_caught_or_lost_has_a_colour_and_a_legend_entry_of_its_own():
    for color_by in ("settling_time", "status"):
        result = a_map(SWING_STATUSES, [3.0, None, None, None, None, None], color_by)
        colours = cell_colours(result)
        assert np.all(colours[[1, 3]] == NEVER_CAUGHT) and np.all(colours[2] == LOST)
        labels = [found.label for found in cell_classes(result)][1:]
        assert labels == [
            "completed, not settled (1)",
            "tripped (track or watchdog) (1)",
            "never caught (no catch) (2)",
            "lost after a catch (1)",
        ]


def test_every_cell_is_in_one_colour_and_no_two_colours_are_the_same():
    for color_by, statuses in itertools.product(
        ("settling_time", "peak_force", "status"), (STATUSES, SWING_STATUSES)
    ):
        classes = cell_classes(a_map(statuses, SETTLING, color_by))
        members = np.array([found.members for found in classes])
        assert np.all(members.sum(axis=0) == 1)
        colours = [found.colour for found in classes]
        assert len(set(colours)) == len(colours)


def test_the_legend_names_each_colour_with_its_range_or_status_and_its_count():
    labels = [found.label for found in cell_classes(a_map(STATUSES, SETTLING, "settling_time"))]
    assert labels[:2] == ["settling time 2–2.4 s (1)", "settling time 3.6–4 s (1)"]  # no empty bin
    assert labels[2:] == [
        "completed, not settled (1)",
        "diverged (1)",
        "tripped (track or watchdog) (2)",
    ]
    series = figure_series(
        a_map(STATUSES, SETTLING, "settling_time"),
        cell_classes(a_map(STATUSES, SETTLING, "settling_time")),
    )
    assert [s["label"] for s in series[1:]] == [*labels, "chosen cell"]
    assert series[0]["label"] == "initial cart position x0 (m)"


def test_the_axes_name_the_fields_in_words_with_units_and_hold_every_cell():
    result = a_map(STATUSES, SETTLING, "status", across=(1.0, -1.0))
    scales, axes = figure_layout(result)
    assert [axis["label"] for axis in axes] == [
        "initial cart position x0 (m)",
        "initial pole angle θ0 (rad; 0 upright, π hanging)",
    ]
    assert scales["x"]["range"] == pytest.approx((-2.0, 2.0))  # half a cell's margin
    assert scales["y"]["range"] == pytest.approx((-0.5, 2.5))


def test_the_data_are_in_ascending_order_of_the_first_field_and_ring_the_chosen_cell():
    result = a_map(STATUSES, SETTLING, "status", across=(1.0, -1.0))
    classes = cell_classes(result)
    chosen = nearest_cell(result, 2, 3)  # the second across, the third up
    assert chosen == 5 and result.cells[chosen].values == [-1.0, 2.0]
    across, *columns, ring = figure_data(result, classes, chosen)
    assert np.all(np.diff(across) >= 0)
    drawn = np.array([~np.isnan(column) for column in columns])
    assert np.all(drawn.sum(axis=0) == 1)  # every cell drawn once
    (row,) = np.flatnonzero(~np.isnan(ring))
    assert (across[row], ring[row]) == (-1.0, 2.0)
    assert np.isnan(figure_data(result, classes, None)[-1]).all()
    assert nearest_cell(result, 0, 9) == 2  # clipped to the grid

"""Facts about the Map panel's colours: every status has its own, and a cell always has one."""

from __future__ import annotations

import numpy as np

from cartpole_ftc.analysis.map import MapResult
from cartpole_ftc.viewer.map_panel import COMPLETED, DIVERGED, TRIPPED, cell_colours

STATUSES = ["converged", "tripped", "completed", "diverged", "tripped", "converged"]
SETTLING = [2.0, None, None, None, None, 4.0]


def a_map(statuses: list[str], settling: list[float | None], color_by: str) -> MapResult:
    """A 2 × 3 map with the given statuses, cell by cell."""
    cells = [
        {
            "values": [float(i // 3), float(i % 3)],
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
                {"path": "initial_state.x", "from": 0.0, "to": 1.0, "steps": 2},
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
        colours, _ = cell_colours(a_map(STATUSES, SETTLING, color_by))
        assert np.all(colours[[1, 4]] == TRIPPED)
        assert np.all(colours[2] == COMPLETED) and np.all(colours[3] == DIVERGED)
        assert np.all((colours >= 0) & (colours <= 255))


def test_no_two_statuses_share_a_colour_and_the_ramp_avoids_them():
    colours, line = cell_colours(a_map(STATUSES, SETTLING, "settling_time"))
    fixed = {TRIPPED, COMPLETED, DIVERGED}
    assert len(fixed) == 3
    assert {tuple(colours[i]) for i in (0, 5)}.isdisjoint(fixed)
    assert "settling time 2 → 4 s" in line

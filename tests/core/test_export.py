"""Facts about the CSV form of a result."""

from __future__ import annotations

import csv
import io

from cartpole_ftc import simulate
from cartpole_ftc.export import result_to_csv
from cartpole_ftc.schema import TRAJECTORY_COLUMNS


def test_csv_has_metadata_a_header_and_every_sample():
    result = simulate({"preset": "paper-gains"})
    text = result_to_csv(result)
    comments = [line for line in text.splitlines() if line.startswith("#")]
    assert "# status: diverged" in comments
    assert any(line.startswith("# cartpole-ftc ") for line in comments)
    rows = list(
        csv.reader(
            io.StringIO("\n".join(line for line in text.splitlines() if not line.startswith("#")))
        )
    )
    assert tuple(rows[0]) == TRAJECTORY_COLUMNS
    assert len(rows) - 1 == len(result.trajectory.t)
    assert float(rows[-1][0]) == result.t_end
    assert float(rows[2][1]) == result.trajectory.x[1]
    assert rows[-1][5:9] == ["", "", "", ""]  # the pole passed ±π/2: z undefined there


def test_undefined_z_values_are_empty_fields():
    result = simulate(
        {"controller": {"kind": "none"}, "initial_state": {"theta": 3.0}, "duration": 0.1}
    )
    first = [line for line in result_to_csv(result).splitlines() if not line.startswith("#")][1]
    assert first.split(",")[5:9] == ["", "", "", ""]

"""Facts about the CSV form of a result."""

from __future__ import annotations

import csv
import io
import json

from cartpole_ftc import simulate
from cartpole_ftc.export import result_to_csv
from cartpole_ftc.schema import MEASURED_COLUMNS, TRAJECTORY_COLUMNS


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


def metadata(text: str) -> dict[str, str]:
    lines = [line[2:] for line in text.splitlines() if line.startswith("# ")]
    return dict(line.split(": ", 1) for line in lines if ": " in line)


def test_csv_metadata_holds_the_error_decades_and_the_kicks_and_rows_the_envelope():
    kicks = [{"time": 0.5, "force": 20.0, "duration": 0.1}]
    result = simulate({"preset": "lqr-baseline", "duration": 2.0, "kicks": kicks})
    text = result_to_csv(result)
    meta = metadata(text)
    assert json.loads(meta["error_decades"]) == [
        d.model_dump() for d in result.metrics.error_decades
    ]
    assert json.loads(meta["request"])["kicks"] == kicks
    rows = list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))
    assert [float(row["u_min"]) for row in rows] == result.trajectory.u_min
    assert [float(row["u_max"]) for row in rows] == result.trajectory.u_max


def test_a_run_on_a_rig_exports_what_its_controller_saw_and_its_steady_metrics():
    result = simulate({"preset": "ip02", "duration": 2.0})
    text = result_to_csv(result)
    lines = [line for line in text.splitlines() if not line.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    assert tuple(rows[0]) == TRAJECTORY_COLUMNS + MEASURED_COLUMNS
    assert [float(v) for v in rows[1][-4:]] == [
        result.trajectory.x_measured[0],
        result.trajectory.theta_measured[0],
        result.trajectory.x_dot_estimated[0],
        result.trajectory.theta_dot_estimated[0],
    ]
    steady = next(line for line in text.splitlines() if line.startswith("# steady_rms: "))
    assert (
        json.loads(steady.removeprefix("# steady_rms: ")) == result.metrics.steady_rms.model_dump()
    )

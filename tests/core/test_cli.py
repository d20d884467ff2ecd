"""Facts about the cartpole-ftc command."""

from __future__ import annotations

import json
import math

import pytest

from cartpole_ftc.cli import main
from cartpole_ftc.results import simulate
from tests.support.swing_ups import FIXED_TARGET_SWING


def test_simulate_a_preset_prints_status_and_metrics(capsys):
    assert main(["simulate", "--preset", "paper-gains"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("status: diverged (")
    assert "peak_force:" in out and "settling_time: never" in out


def test_set_overrides_a_field_and_out_writes_json(tmp_path, capsys):
    path = tmp_path / "run.json"
    code = main(
        [
            "simulate",
            "--preset",
            "scenario-2",
            "--set",
            "controller.beta=[0.6,0.23,1.26,97]",
            "--set",
            "duration=5",
            "--out",
            str(path),
        ]
    )
    assert code == 0
    data = json.loads(path.read_text())
    assert data["request"]["controller"]["beta"] == [0.6, 0.23, 1.26, 97.0]
    assert data["t_end"] == 5.0
    assert "wrote" in capsys.readouterr().out


def test_out_writes_csv(tmp_path):
    path = tmp_path / "run.csv"
    assert main(["simulate", "--set", "duration=1", "--out", str(path)]) == 0
    assert path.read_text().startswith("# cartpole-ftc")


def test_a_bad_set_is_one_line_and_exit_code_2(capsys):
    assert main(["simulate", "--set", "plant.cart_mass=-1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "plant.cart_mass" in err and "greater than or equal to 0.001" in err


def test_a_malformed_set_is_refused(capsys):
    assert main(["simulate", "--set", "nonsense"]) == 2
    assert "FIELD=VALUE" in capsys.readouterr().err
    assert main(["simulate", "--set", "controller.beta[9]=1"]) == 2
    assert "out of range" in capsys.readouterr().err


def test_unknown_output_format_is_refused(tmp_path, capsys):
    assert main(["simulate", "--set", "duration=1", "--out", str(tmp_path / "x.txt")]) == 2
    assert ".json or .csv" in capsys.readouterr().err


def test_presets_lists_them(capsys):
    assert main(["presets"]) == 0
    assert "paper-gains" in capsys.readouterr().out


def test_a_kicked_run_is_replayed_from_the_command_line(tmp_path):
    path = tmp_path / "run.json"
    kicks = '[{"time": 1, "force": 20, "duration": 0.1}]'
    assert (
        main(["simulate", "--set", "duration=2", "--set", f"kicks={kicks}", "--out", str(path)])
        == 0
    )
    data = json.loads(path.read_text())
    assert data["request"]["kicks"] == [{"time": 1.0, "force": 20.0, "duration": 0.1}]
    assert data == simulate(data["request"]).model_dump(mode="json") | {"version": data["version"]}


def test_a_bad_kick_is_one_line_naming_it(capsys):
    assert (
        main(
            [
                "simulate",
                "--set",
                "duration=2",
                "--set",
                'kicks=[{"time": 3, "force": 1, "duration": 1}]',
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "kicks.0.time" in err


def test_check_prints_the_verdict_first_then_each_part(capsys):
    assert main(["check", "--preset", "paper-gains"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0] == "linear limit: unstable, 11.87 ± 25.99j"
    assert "β3(β4 − β2) > β4β1: 88 vs 260 — fails" in out
    assert "(c) probe at ℓ = 1: failed" in out


def test_check_takes_the_same_request_options_as_simulate(tmp_path, capsys):
    path = tmp_path / "request.json"
    path.write_text(json.dumps({"controller": {"beta": [1, 1, 3, 20]}}))
    assert main(["check", "--request", str(path), "--set", "controller.ell=5", "--json"]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["ideal_chain"]["stable"] is True
    assert answer["linear_limit"]["stable"] is False
    assert answer["probe"]["ell"] == 5 and answer["probe"]["converged"] is False


def test_check_refuses_an_lqr_request_on_one_line(capsys):
    assert main(["check", "--preset", "lqr-baseline"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("cartpole-ftc: error: controller.kind:")


SHORT_TUNE = [
    "--set",
    "duration=15",
    "--set",
    "control_period=0.002",
    "--set",
    "output_period=0.02",
    "--set",
    "initial_state.theta=0.3",
]


def test_tune_writes_the_controller_its_worst_case_and_every_case(tmp_path, capsys):
    path = tmp_path / "tuned.json"
    code = main(["tune", "--budget", "72", "--seed", "1", *SHORT_TUNE, "--out", str(path)])
    assert code == 0
    tuned = json.loads(path.read_text())
    assert tuned["controller"]["kind"] == "api" and len(tuned["controller"]["beta"]) == 4
    assert tuned["objective"] == max(c["metrics"]["settling_time"] for c in tuned["cases"])
    assert len(tuned["cases"]) == 8
    assert {"overrides", "status", "metrics"} <= tuned["cases"][0].keys()
    out = capsys.readouterr().out
    assert "72 runs in" in out and "worst-case settling_time:" in out


def test_tune_from_failing_gains_says_so_first_and_how_many_cases_its_answer_holds(
    tmp_path, capsys
):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"peak_force_limit": 1.0}))  # no gains can keep to 1 N
    code = main(["tune", "--spec", str(spec), "--budget", "72", *SHORT_TUNE])
    assert code == 1  # nothing feasible
    out = capsys.readouterr().out.splitlines()
    summary = out[out.index(next(line for line in out if " runs in " in line)) + 1 :]
    assert summary[0] == (
        "the starting gains exceed the force limit on 8 of 8 cases; searching for feasible gains"
    )
    assert summary[1].startswith("no gains found hold on all 8 cases; the closest, returned, ")
    assert "cases held: 0 of 8 (the start: 0)" in summary[2]


def test_tune_takes_its_limits_from_the_rig_or_the_flags(capsys):
    rig = ["tune", "--preset", "ip02", "--set", "duration=5", "--budget", "72"]
    main(rig)
    out = capsys.readouterr().out
    assert "feasible: peak |u| ≤ 17.2 N, max |x| ≤ 0.35 m, at the actuator's limit ≤ 20 %" in out
    flags = ["--peak-force-limit", "5", "--excursion-limit", "0.3", "--max-saturation", "0.05"]
    assert main([*rig, *flags]) == 1  # the motor's first push is above 5 N: nothing feasible
    out = capsys.readouterr().out
    assert "feasible: peak |u| ≤ 5 N, max |x| ≤ 0.3 m, at the actuator's limit ≤ 5 %" in out
    assert "the starting gains exceed the force limit on 8 of 8 cases" in out


def test_tune_of_a_swing_up_says_it_tunes_the_catch_for_catching(capsys):
    assert main(["tune", "--preset", "ip02-swing-up", "--budget", "72"]) == 0
    out = capsys.readouterr().out
    assert "\ntuned: the catch controller's gains (controller.catch), for catching: " in out
    assert "the starting gains hold on all 8 cases, worst case 15.72 s" in out
    assert "\nthe gains found hold on all 8 cases" in out and "72 runs, 1 generations" in out
    fixed = ["--set", f"controller.swing={json.dumps(FIXED_TARGET_SWING)}"]
    assert main(["tune", "--preset", "ip02-swing-up", "--budget", "72", *fixed]) == 1
    out = capsys.readouterr().out
    assert "\ncontroller.catch: beta = [1.97543, 0.187511, 5.60431, 14.0806], ell = 1" in out
    assert "8 runs, 0 generations" in out and "stopped: nothing searched: the swing never" in out


def test_tune_refuses_a_budget_too_small_on_one_line(capsys):
    assert main(["tune", "--budget", "10", *SHORT_TUNE]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("cartpole-ftc: error: budget:")


def test_simulate_prints_when_the_error_last_left_each_decade(capsys):
    assert main(["simulate", "--preset", "lqr-baseline", "--set", "duration=8"]) == 0
    line = capsys.readouterr().out.splitlines()[-1]
    decades = simulate({"preset": "lqr-baseline", "duration": 8}).metrics.error_decades
    assert line.startswith("error_decades: last above 1e-01: ")
    assert f"1e-03: {decades[2].time:.3f} s" in line and "1e-04: not settled" in line


def test_a_set_value_that_is_not_valid_json_says_so_and_where(capsys):
    assert main(["simulate", "--set", "controller.beta=[1,2,3"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "cartpole-ftc: error: --set controller.beta: '[1,2,3' is not valid JSON: "
        "Expecting ',' delimiter at character 7"
    )


def test_a_bare_word_is_still_a_string(capsys):
    code = main(["simulate", "--set", "controller.kind=lqr", "--set", "duration=0.1"])
    assert code == 0


def test_an_unknown_field_suggests_the_closest(capsys):
    assert main(["simulate", "--set", "controller.betta=[1,2,3,4]"]) == 2
    assert "did you mean controller.beta?" in capsys.readouterr().err
    assert main(["simulate", "--set", "controller.betta[0]=1"]) == 2
    assert "did you mean controller.beta[0]?" in capsys.readouterr().err


def test_a_bad_out_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    ran = []
    monkeypatch.setattr("cartpole_ftc.cli.simulate", lambda request: ran.append(request))
    assert main(["simulate", "--out", str(tmp_path / "run.xlsx")]) == 2
    assert main(["simulate", "--out", str(tmp_path / "missing" / "run.csv")]) == 2
    err = capsys.readouterr().err
    assert "must end in .json or .csv" in err and "does not exist" in err
    assert ran == []


def test_check_exits_1_unless_the_run_converged(capsys):
    assert main(["simulate", "--preset", "paper-gains", "--check"]) == 1
    assert "check failed: the run diverged" in capsys.readouterr().err
    assert main(["simulate", "--preset", "scenario-1", "--set", "duration=2", "--check"]) == 1
    assert "the run completed, not converged" in capsys.readouterr().err
    assert main(["simulate", "--preset", "lqr-baseline", "--set", "duration=12", "--check"]) == 0
    assert capsys.readouterr().out.startswith("status: converged")


def test_check_takes_thresholds_and_names_each_failed_one(capsys):
    argv = ["simulate", "--preset", "scenario-1", "--set", "duration=10"]
    passing = ["--check", "settling_time<5", "--check", "max_cart_excursion<=4"]
    assert main([*argv, *passing]) == 0
    out = capsys.readouterr().out
    assert "goal settling_time < 5: passed (3.573)" in out
    assert "goal max_cart_excursion <= 4: passed (3.67)" in out
    failing = ["--check", "peak_force<=17", "--check", "settling_time<5", "--check", "iae_x>1e3"]
    assert main([*argv, *failing]) == 1
    err = capsys.readouterr().err.splitlines()
    peak = simulate({"preset": "scenario-1", "duration": 10}).metrics.peak_force
    assert len(err) == 2  # settling_time < 5 passed
    assert err[0] == f"cartpole-ftc: check failed: peak_force <= 17: failed ({peak:.4g})"
    assert err[1].startswith("cartpole-ftc: check failed: iae_x > 1000: failed (")


def test_a_preset_s_goals_are_printed_and_a_check_grades_them(capsys):
    argv = ["simulate", "--preset", "ip02", "--set", "duration=8"]
    assert main(argv) == 0  # printed, not graded, without --check
    out = capsys.readouterr().out
    assert "goal settling_time < 2: passed (1.206)" in out
    assert "goal saturation < 0.1: passed" in out
    assert main([*argv, "--check"]) == 0
    capsys.readouterr()
    hand_tuned = ["--set", "controller.beta=[0.65,0.23,1.26,97]"]
    assert main([*argv, *hand_tuned, "--check", "peak_force<30"]) == 1
    err = capsys.readouterr().err
    assert "check failed: the run tripped, not converged" not in err  # no bare --check given
    assert "check failed: settling_time < 2: failed (not measured)" in err
    assert "check failed: max_cart_excursion <= 0.3: failed (0.35" in err
    assert "peak_force < 30" not in err  # it passed


@pytest.mark.parametrize(
    ("check", "named"),
    [
        ("setling_time<5", "--check 'setling_time<5': unknown metric 'setling_time'; did you mean"),
        ("settling_time=<5", "--check 'settling_time=<5': unknown operator '=<'; use one of <"),
        ("settling_time<five", "'five' is not a number"),
    ],
)
def test_a_bad_threshold_is_a_usage_error_before_the_run(check, named, capsys, monkeypatch):
    ran = []
    monkeypatch.setattr("cartpole_ftc.cli.simulate", lambda request: ran.append(request))
    assert main(["simulate", "--check", check]) == 2
    assert named in capsys.readouterr().err and ran == []


MAP_AXES = ["--axis", "initial_state.x", "-2", "2", "3", "--axis", "initial_state.theta"]


def test_map_prints_its_counts_and_writes_one_csv_row_per_cell(tmp_path, capsys):
    path = tmp_path / "map.csv"
    argv = ["map", "--preset", "scenario-1", "--set", "duration=10", *MAP_AXES, "-1", "1", "4"]
    assert main([*argv, "--out", str(path)]) == 0
    out = capsys.readouterr().out
    assert "map of 12 cells (initial_state.x × initial_state.theta, 4 a row)" in out
    rows = path.read_text().splitlines()
    assert rows[0] == "initial_state.x,initial_state.theta,status,settling_time,peak_force"
    assert len(rows) == 13
    json_path = tmp_path / "map.json"
    assert main([*argv, "--full-runs", "--out", str(json_path)]) == 0
    full = json.loads(json_path.read_text())
    assert full["stop_when_settled"] is False and len(full["cells"]) == 12
    quick = [line.split(",")[2:] for line in rows[1:]]
    assert quick == [[c["status"], *_csv_numbers(c)] for c in full["cells"]]


def test_a_swing_ups_map_about_hanging_counts_and_writes_the_cell_never_caught(tmp_path, capsys):
    path = tmp_path / "swing.csv"
    pi = repr(math.pi)
    argv = [
        "map",
        "--preset",
        "ip02-swing-up",
        "--set",
        "duration=15",
        "--set",
        "initial_state.x=0",
    ]
    argv += ["--axis", "initial_state.theta", "2.2", pi, "2"]
    argv += ["--axis", "initial_state.theta_dot", "0", "2", "2", "--out", str(path)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "map of 4 cells (initial_state.theta × initial_state.theta_dot, 2 a row)" in out
    assert "never_caught: 1, lost: 0" in out
    rows = path.read_text().splitlines()
    assert rows[3].startswith(f"{pi},0.0,never_caught,,")  # hanging at rest: nothing moves


def _csv_numbers(cell: dict) -> list[str]:
    settling = cell["settling_time"]
    return ["" if settling is None else repr(settling), repr(cell["peak_force"])]


def test_map_refuses_a_bad_axis_on_one_line(capsys):
    argv = ["map", "--axis", "initial_state.x", "-2", "2", "1", "--axis", "initial_state.theta"]
    assert main([*argv, "-1", "1", "3"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "steps" in err


def test_montecarlo_prints_the_success_rate_and_writes_the_worst_case(tmp_path, capsys):
    path = tmp_path / "mc.json"
    argv = ["montecarlo", "--preset", "scenario-1", "--set", "duration=10", "--samples", "30"]
    vary = ["--vary", "plant.pole_length=uniform:-0.2:0.2:relative"]
    assert main([*argv, "--seed", "3", *vary, "--out", str(path)]) == 0
    out = capsys.readouterr().out
    assert "success rate: " in out and "95 % Wilson interval" in out
    result = json.loads(path.read_text())
    assert result["samples"] == 30 and 0.0 <= result["success_rate"] <= 1.0
    worst = simulate(result["worst_case"]["request"])
    assert worst.status == result["worst_case"]["status"]
    again = tmp_path / "again.json"
    assert main([*argv, "--seed", "3", *vary, "--out", str(again)]) == 0
    assert json.loads(again.read_text()) == result  # the same seed, the same draws


def test_montecarlo_refuses_a_bad_distribution_on_one_line(capsys):
    argv = ["montecarlo", "--samples", "10", "--vary", "plant.cart_mass=triangle:0:1"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "plant.cart_mass" in err


def test_classroom_refuses_a_bad_option_on_one_line_naming_it_before_starting_anything(capsys):
    for argv, named in (
        (["--tabs", "-1"], "--tabs -1"),
        (["--users", "-3"], "--users -3"),
        (["--seconds", "0"], "--seconds 0"),
        (["--seconds", "inf"], "--seconds inf"),
        (["--url", "http://127.0.0.1:8000"], "--url and --pid"),
        (["--pid", "1"], "--url and --pid"),
        (["--url", "http://127.0.0.1:8000", "--pid", str(2**22 + 1)], f"--pid {2**22 + 1}"),
    ):
        assert main(["classroom", *argv]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and err.startswith(f"cartpole-ftc: error: {named}")


def test_sweep_prints_a_line_per_point_and_writes_csv(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    axis = ["--axis", "initial_state.theta", "0.2", "0.8", "3"]
    lqr = ["--series", "FT={}", "--series", 'LQR={"controller": {"kind": "lqr"}}']
    code = main(
        ["sweep", "--preset", "scenario-1", "--set", "duration=3", *axis, *lqr, "--out", str(out)]
    )
    assert code == 0
    printed = capsys.readouterr().out
    assert "initial_state.theta swept, 6 points" in printed
    lines = [line for line in printed.splitlines() if line.startswith(("0.2  ", "0.8  "))]
    assert len(lines) == 4 and any("LQR" in line for line in lines)
    assert out.read_text().splitlines()[0].startswith("initial_state.theta,series,status")


def test_sweep_refuses_a_log_axis_through_zero_on_one_line(capsys):
    args = ["sweep", "--axis", "control_period", "0", "0.01", "3", "--scale", "log"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "axis.from: " in err and "needs from > 0" in err and "\n" not in err


def test_study_prints_its_sentence_theory_and_the_prediction_beside_each_point(capsys):
    code = main(["study", "decade-ratio", "--set", "duration=40", "--set", "controller.ell=1"])
    assert code == 0
    out = capsys.readouterr().out
    assert "theory: homogeneity" in out and "decade_ratio  theory" in out
    first = next(line for line in out.splitlines() if line.startswith("1  base"))
    measured, predicted = (float(word) for word in first.split()[-2:])
    assert abs(measured - predicted) < 0.03 and predicted == round(10 ** (-2 / 13), 4)


def test_studies_lists_them(capsys):
    assert main(["studies"]) == 0
    out = capsys.readouterr().out
    for name in ("decade-ratio", "floor-vs-ts", "margin", "rejection", "noise-vs-resolution"):
        assert name in out


@pytest.mark.parametrize("preset", ["ip02-swing-up", "ip02-swing-up-lqr"])
def test_a_swing_up_preset_swings_up_and_settles_and_says_when(preset, capsys):
    assert main(["simulate", "--preset", preset, "--check", "swing_up_time<60"]) == 0
    out = capsys.readouterr().out
    metrics = simulate({"preset": preset}).metrics
    assert out.startswith("status: converged")
    assert f"swing_up_time: {metrics.swing_up_time:.3f} s" in out
    assert f"catches: 1, the last at {metrics.last_catch_time:.3f} s, losses: 0" in out


def test_a_swing_up_csv_has_its_mode_and_energy_and_no_z_while_swinging(tmp_path):
    path = tmp_path / "swing.csv"
    assert main(["simulate", "--preset", "ip02-swing-up", "--out", str(path)]) == 0
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    header = lines[0].split(",")
    assert header[-2:] == ["mode", "energy"]
    rows = [dict(zip(header, line.split(","), strict=True)) for line in lines[1:]]
    assert rows[0]["mode"] == "0" and rows[0]["z1"] == "" and float(rows[0]["energy"]) < -1
    assert rows[-1]["mode"] == "1" and rows[-1]["z1"] != ""
    assert "mode is 0 swinging, 1 balancing" in path.read_text()


def test_the_command_line_runs_a_wheel_preset(capsys):
    assert main(["simulate", "--preset", "wheel-catch"]) == 0
    out = capsys.readouterr().out
    m = simulate({"preset": "wheel-catch"}).metrics
    assert out.startswith("status: converged")
    assert f"peak_force: {m.peak_force:.4g} N m\n" in out  # a torque
    assert f"max_cart_excursion: {m.max_cart_excursion:.4g} rad/s (the wheel's peak speed)" in out
    assert main(["simulate", "--preset", "wheel-catch", "--set", "plant.cart_mass=2"]) == 2
    assert "plant.cart_mass" in capsys.readouterr().err

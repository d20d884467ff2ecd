"""Every fenced block of README.md runs as written, and the claims beside it hold.

README.md lies at the repository's root, so its test lies at the root of tests/. Its blocks
are held to the rule of :mod:`tests.doc_examples` (run, or listed with the reason), as the
guides' are in tests/web/docs/, against the one live server they share.
"""

from __future__ import annotations

import itertools
import json
import re
import tomllib

import numpy as np
import pytest

from cartpole_ftc import simulate
from cartpole_ftc.analysis.robust import case_overrides
from cartpole_ftc.batch import apply_overrides
from cartpole_ftc.presets import IP02_BETA
from cartpole_ftc.results import resolve
from cartpole_ftc.simulator import run
from cartpole_ftc.viewer.outcome import final_outcome
from tests.benchmarks.rig_table import bench_rows, floor_rows
from tests.doc_examples import ROOT, Block, Context, Examples

README = ROOT / "README.md"
PRESET_NAMES = ("scenario-1", "scenario-2", "hand-tuned", "paper-gains", "lqr-baseline")
RUN_COMMAND = (
    "python3 -m venv .venv && . .venv/bin/activate && python -m pip install . && cartpole-ftc serve"
)
TEST_COMMAND = 'python -m pip install -e ".[test]" && python -m pytest'
SLOW_COMMAND = "python -m pytest -m slow -n 0"
SIMULATE_CURL = (
    "curl -s -X POST http://127.0.0.1:8000/api/simulate -H 'Content-Type: application/json' \\"
)


def run_cli(block: Block, ctx: Context) -> None:
    """The command-line block, line by line; then the claims of the text beside it."""
    outputs = [ctx.sh(line).stdout for line in block.text.splitlines() if line.strip()]
    assert all(name in outputs[0] for name in PRESET_NAMES)
    assert outputs[1].startswith("status: converged")
    assert (ctx.folder / "run.csv").read_text().startswith("# cartpole-ftc")
    assert all(out.startswith("status: ") for out in outputs[1:])
    # The claims of the text beside it (they are not a block).
    # "A bad value is reported on one line naming the field, with exit code 2"
    bad = ctx.sh("cartpole-ftc simulate --set plant.cart_mass=-1", check=False)
    assert bad.returncode == 2 and len(bad.stderr.splitlines()) == 1
    assert "plant.cart_mass" in bad.stderr
    typo = ctx.sh("cartpole-ftc simulate --set controller.betta=[1,2,3,4]", check=False)
    assert typo.returncode == 2 and "did you mean controller.beta?" in typo.stderr
    # "`cartpole-ftc simulate --preset paper-gains --check` exits 1"
    assert ctx.sh("cartpole-ftc simulate --preset paper-gains --check", check=False).returncode == 1
    # "`--check 'settling_time<5' --check 'peak_force<=17'` adds thresholds …, each failed
    # one named"; ip02 passes its own goals but its motor gives 17.2 N
    assert ctx.sh("cartpole-ftc simulate --preset ip02 --check", check=False).returncode == 0
    graded = ctx.sh(
        "cartpole-ftc simulate --preset ip02 --check 'settling_time<5' --check 'peak_force<=17'",
        check=False,
    )
    assert graded.returncode == 1
    assert graded.stderr == "cartpole-ftc: check failed: peak_force <= 17: failed (17.2)\n"


def run_curl(block: Block, ctx: Context) -> None:
    """'answers the whole run as JSON: its status, metrics, trajectory column by column,
    and the fully resolved request'."""
    run = json.loads(ctx.sh(block.text).stdout)
    assert run["status"] == "converged" and run["metrics"]["settling_time"] > 0
    columns = run["trajectory"]
    assert {"t", "x", "theta", "u", "g_hat"} <= set(columns)
    assert len({len(values) for values in columns.values()}) == 1  # columns of one length
    assert run["request"]["controller"]["gamma"] == 2
    assert run["request"]["disturbance"]["kind"] == "sine"  # scenario-2's, resolved


def run_simulate_in_python(block: Block, ctx: Context) -> None:
    status, settling, peak = ctx.python(block.text).split()
    assert status == "converged"
    # the presets' table: scenario-2 stays below 1e-3 from t ≈ 3.6 s, and γ barely matters
    assert round(float(settling), 1) == 3.6
    assert float(peak) > 0


EXAMPLES = Examples(
    README,
    runners={
        "cartpole-ftc presets": run_cli,
        SIMULATE_CURL: run_curl,
        "from cartpole_ftc import simulate": run_simulate_in_python,
    },
    not_runnable={
        RUN_COMMAND: (
            "makes a virtual environment and installs from the package index; .ci/run runs "
            "it as written on a fresh clone (and these tests start `serve` themselves)"
        ),
        TEST_COMMAND: "installs the test extra and runs this very suite; .ci/run runs it",
        SLOW_COMMAND: "the slow tier of this very suite; .ci/run runs it",
    },
)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


@pytest.mark.timeout(240)
def test_every_runnable_block_runs_as_written_and_its_claims_hold(docs_server, tmp_path):
    EXAMPLES.assert_run(docs_server, tmp_path)


MAX_README_LINES = 250  # a newcomer's page: the rest lives in the guides under web/docs/


def test_the_readme_stays_a_newcomer_s_page_and_links_the_guides():
    text = README.read_text()
    assert len(text.splitlines()) <= MAX_README_LINES
    linked = set(re.findall(r"\(web/docs/([\w-]+\.md)\)", text))
    guides = {path.name for path in (ROOT / "web" / "docs").glob("*.md")}
    assert guides <= linked, f"guides the README does not link: {sorted(guides - linked)}"


def test_the_two_commands_and_the_slow_tier_are_the_first_blocks_of_their_section():
    """What .ci/run reads: the ```sh blocks under '## The two commands', in order."""
    section = README.read_text().split("\n## The two commands\n")[1].split("\n## ")[0]
    in_section = re.findall(r"^```sh\n(.*?)\n```$", section, flags=re.DOTALL | re.MULTILINE)
    assert in_section == [RUN_COMMAND, TEST_COMMAND, SLOW_COMMAND]


def test_the_test_command_leaves_out_the_slow_tier_that_the_third_runs():
    pytest_options = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]
    options = pytest_options["ini_options"]
    assert "-m 'not slow'" in options["addopts"] and "--strict-markers" in options["addopts"]
    assert any(marker.startswith("slow:") for marker in options["markers"])


def test_the_settling_times_the_presets_table_compares_are_the_simulations():
    """'it reaches 1e-3 before `hand-tuned` (7.1 s against 15.1 s), after `scenario-1`'."""
    text = README.read_text()
    lqr = round(simulate({"preset": "lqr-baseline"}).metrics.settling_time, 1)
    gentle = round(simulate({"preset": "hand-tuned"}).metrics.settling_time, 1)
    tuned = round(simulate({"preset": "scenario-1"}).metrics.settling_time, 1)
    assert f"reaches 1e-3 before `hand-tuned` ({lqr} s against {gentle} s)" in text
    assert f"after `scenario-1` ({tuned} s)" in text


def test_the_printed_gains_first_force_is_the_presets_tables():
    """'Diverge: the first force is about 4,800 N and the pole passes θ_max = 1.5 rad at
    t ≈ 0.03 s'."""
    stated = re.search(r"the first force is about ([\d,]+) N", README.read_text())
    assert stated is not None
    run = simulate({"preset": "paper-gains"})
    assert round(run.trajectory.u[0], -2) == float(stated.group(1).replace(",", ""))
    assert run.status == "diverged" and round(run.t_end, 2) == 0.03


def test_the_decades_shrink_with_the_sign_term_off_and_stop_with_it_on():
    """'with the sign term off (γ = 0) each decade of the error takes less time than the one
    before … with γ = 1 … the sign term holds the error above 1e-6 and its decades stop
    shrinking. The LQR is ahead at every level all the same'."""
    text = " ".join(README.read_text().split())
    assert "falls faster with every decade" not in text
    pure = simulate({"preset": "hand-tuned", "controller": {"gamma": 0.0}}).metrics
    times = [d.time for d in pure.error_decades]
    decades = [later - earlier for earlier, later in itertools.pairwise(times[1:])]
    assert all(b < a for a, b in itertools.pairwise(decades))  # from 1e-2 down
    shipped = simulate({"preset": "hand-tuned"}).metrics
    held = [d.time for d in shipped.error_decades]
    assert held[5] is None and held[4] - held[3] > held[3] - held[2]  # 1e-6 never; one grows
    assert "holds the error above 1e-6 and its decades stop shrinking" in text
    lqr = simulate({"preset": "lqr-baseline"}).metrics
    assert all(a.time < b.time for a, b in zip(lqr.error_decades, pure.error_decades, strict=True))
    assert "The LQR is ahead at every level all the same" in text


def test_scenario_2_is_attenuated_and_g_hat_is_above_the_disturbance():
    """'a 2 rad/s response persists (max(|x|, |θ|) 1.8e-5 in 30–35 s against 4.7e-6 before);
    … Ĝ being already 1.25 N, above the disturbance's 1 N'."""
    text = " ".join(README.read_text().split())
    result = simulate({"preset": "scenario-2", "output_period": 0.001})
    t = np.array(result.trajectory.t)
    error = np.maximum(np.abs(result.trajectory.x), np.abs(result.trajectory.theta))
    during = error[(t >= 30.0) & (t < 35.0)].max()
    before = error[(t >= 15.0) & (t < 20.0)].max()
    assert f"{during:.1e}".replace("e-0", "e-") + " in 30–35 s against " in text
    assert f"against {before:.1e}".replace("e-0", "e-") + " before" in text
    g_hat = np.array(result.trajectory.g_hat)[t <= 20.0][-1]
    assert g_hat > 1.0 and f"Ĝ being already {g_hat:.2f} N, above the disturbance's 1 N" in text


def test_the_rig_tables_are_the_benchmarks_and_the_words_beside_them_hold():
    """The two tables of '## On a real rig' as tests/benchmarks/rig_table.py prints them, and
    the sentences that read them."""
    text = README.read_text()
    assert "\n".join(bench_rows()) in text and "\n".join(floor_rows()) in text
    ftc, lqr = (simulate({"preset": name}).metrics for name in ("ip02", "ip02-lqr"))
    # "its force jumping six times as much …, and the pole's steady RMS twice the LQR's"
    assert (
        round(ftc.chatter / lqr.chatter) == 6
        and round(ftc.steady_rms.theta / lqr.steady_rms.theta) == 2
    )
    # "a limit cycle of about 5 Hz even on the true state"
    cycle = simulate({"preset": "ip02", "rig": {"sensors": None}})
    t, theta = np.array(cycle.trajectory.t), np.array(cycle.trajectory.theta)
    tail = theta[t >= 30.0]
    crossings = np.count_nonzero(np.diff(np.sign(tail - tail.mean())))
    assert round(crossings / 2 / 10.0) == 5  # periods per second over the last 10 s
    assert "a limit cycle of about 5 Hz even\non the true state" in text


def test_the_swing_up_table_is_the_simulations():
    text = README.read_text()
    for name in ("ip02-swing-up", "ip02-swing-up-lqr", "chapter-swing-up"):
        m = simulate({"preset": name}).metrics
        settled = "never" if m.settling_time is None else f"{m.settling_time:.2f} s"
        row = (
            f"| `{name}` | {m.swing_up_time:.2f} s | {m.catches} | {m.peak_force:.1f} N | "
            f"{m.max_cart_excursion:.2f} m | {settled} |"
        )
        assert row in text


def test_the_swing_up_outcome_quoted_is_the_pages():
    text = " ".join(README.read_text().split())
    finite, lqr = (resolve({"preset": name}) for name in ("ip02-swing-up", "ip02-swing-up-lqr"))
    line = final_outcome(run(finite), finite).replace("**Outcome: ", "").replace("**", "")
    assert f'reads "{line.split(":")[0]}"' in text
    later = run(lqr)
    assert f"{later.settling_time - later.swing[3]:.2f} s later with LQR" in text


def test_the_ip02_swing_ups_catch_keeps_below_the_stall_force_where_the_lab_gains_braked():
    """'The IP02's peak is at the catch instant, the motor at its 10 V limit …; the balance
    lab's gains in the catch braked at up to 17.9 N on the corners, past the motor's 17.2 N at
    rest, its back-EMF pushing with the amplifier' and '… settles on each by 15.7 s below the
    motor's 17.2 N stall force'."""
    text = " ".join(README.read_text().split())
    preset = resolve({"preset": "ip02-swing-up"})
    motor = preset.rig.actuator
    stall = motor.force_per_volt * motor.voltage_limit
    full = preset.model_dump(mode="json", exclude={"preset"})

    def corners(catch: dict) -> list:
        request = apply_overrides(full, {"controller": {"catch": catch}})
        return [simulate(apply_overrides(request, c)) for c in case_overrides(preset, 0.2)]

    lab = corners({"beta": IP02_BETA})
    peak = max(r.metrics.peak_force for r in lab)
    assert f"braked at up to {peak:.1f} N on the corners, past the motor's {stall:.1f} N" in text
    for r in lab:
        u, v = np.array(r.trajectory.u), np.array(r.trajectory.x_dot)
        beyond = np.abs(u) > stall
        assert np.all(u[beyond] * v[beyond] < 0)  # only against the motion
    tuned = corners({})
    assert all(r.status == "converged" and r.metrics.peak_force < stall for r in tuned)
    settled = max(r.metrics.settling_time for r in tuned)
    assert f"settles on each by {settled:.1f} s below the motor's {stall:.1f} N stall" in text
    own = simulate({"preset": "ip02-swing-up", "output_period": preset.control_period})
    u, t = np.abs(own.trajectory.u), np.array(own.trajectory.t)
    assert t[u.argmax()] == pytest.approx(own.metrics.swing_up_time)  # the catch instant's
    assert "The IP02's peak is at the catch instant, the motor at its 10 V limit" in text
    assert u.max() == pytest.approx(stall - motor.back_emf * abs(own.trajectory.x_dot[u.argmax()]))

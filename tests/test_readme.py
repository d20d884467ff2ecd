"""Every fenced block of README.md runs as written, and the claims beside it hold.

README.md lies at the repository's root, so its test lies at the root of tests/. Each block
is either run here, against a live ``cartpole-ftc serve`` started by this test on a free
port, or listed in NOT_RUNNABLE with the reason; a block that is neither fails the test, and
so does an entry that matches no block. The one rewrite of a block is its port: the README's
``127.0.0.1:8000`` becomes the free port's. Blocks run in the README's order in one folder
(the curl block writes the run.csv that the pandas block reads).
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

import cartpole_ftc
from cartpole_ftc import simulate
from cartpole_ftc.cli import main

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
BIN = Path(sys.executable).parent
PRESET_NAMES = ("scenario-1", "scenario-2", "hand-tuned", "paper-gains", "lqr-baseline")


@dataclass(frozen=True)
class Block:
    """A fenced block of the README: its language, its text and the line it starts on."""

    language: str
    text: str
    line: int

    @property
    def key(self) -> str:
        """Its first line, by which this test knows it."""
        return self.text.splitlines()[0].strip()


def blocks(text: str) -> list[Block]:
    """Every fenced block of a Markdown text, in order."""
    found, inside, language, lines, start = [], False, "", [], 0
    for number, line in enumerate(text.splitlines(), start=1):
        fence = re.match(r"^```(\w*)\s*$", line)
        if fence and not inside:
            inside, language, lines, start = True, fence.group(1), [], number
        elif line.rstrip() == "```" and inside:
            inside = False
            found.append(Block(language, "\n".join(lines) + "\n", start))
        elif inside:
            lines.append(line)
    assert not inside, f"README.md: the block opened on line {start} is never closed"
    return found


RUN_COMMAND = (
    "python3 -m venv .venv && . .venv/bin/activate && python -m pip install . && cartpole-ftc serve"
)
NOT_RUNNABLE = {
    RUN_COMMAND: (
        "makes a virtual environment and installs from the package index; .ci/run runs it as "
        "written on a fresh clone (and this test starts `serve` itself)"
    ),
    'python -m pip install -e ".[test]" && python -m pytest': (
        "installs the test extra and runs this very suite; .ci/run runs it as written"
    ),
    "docker build -t cartpole-ftc .": "needs Docker, and the base image from the internet",
    "CARTPOLE_FTC_TRUSTED_PROXIES=127.0.0.1 \\": (
        "`serve` itself, behind a reverse proxy with a public name; the two settings are "
        "tested by the service's tests of clients and origins"
    ),
    "location / {": "an nginx configuration, not a command: it needs nginx and a TLS name",
    "python -m cartpole_ftc.viewer.bench --tabs 1,25,50 --idle 300": (
        "a benchmark of minutes that loads the whole machine; run by hand, not in tests"
    ),
    'python -m pip install -e ".[test]"': (
        "the development commands: an install, this very suite, ruff and three benchmarks "
        "of a minute each (benchmarks are run by hand, not in tests)"
    ),
    "dask scheduler                           # on one machine: tcp://HOST:8786": (
        "needs a Dask cluster on the network; tests/core/executors/test_dask.py starts a "
        "LocalCluster of worker processes instead"
    ),
    "cartpole-ftc tune --preset hand-tuned --budget 3000 --seed 0 --out tuned.json": (
        "3,000 runs, tens of seconds: python -m cartpole_ftc.analysis.bench measures it, and "
        "tests/core/test_cli.py runs tune on a small budget"
    ),
    "map 100 x 100 of scenario-1, 20 s, 2 workers: wall 15.65 s, CPU 27.37 s "
    "(so 13.69 s on 2 idle cores)": "what the benchmarks printed: output, not a command",
    "one process (CARTPOLE_FTC_PAGE_PROCESSES=1)": (
        "what the many-tab benchmark printed: output, not a command"
    ),
    "first run in a fresh process (import + cached compile + run): 0.60 s   [goal <= 3 s]": (
        "what the benchmarks printed: output, not a command"
    ),
}


@dataclass
class Context:
    """Where the blocks run: the live server's port and one working folder."""

    port: int
    folder: Path

    def rewrite(self, text: str) -> str:
        """The README's port replaced by the live server's: the one rewrite allowed."""
        return text.replace("127.0.0.1:8000", f"127.0.0.1:{self.port}")

    def environ(self) -> dict[str, str]:
        return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}"}

    def sh(self, text: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        return self._run(["bash", "-euo", "pipefail", "-c", self.rewrite(text)], check)

    def python(self, text: str) -> str:
        return self._run([sys.executable, "-c", self.rewrite(text)], check=True).stdout

    def _run(self, argv: list[str], check: bool) -> subprocess.CompletedProcess[str]:
        done = subprocess.run(
            argv,
            cwd=self.folder,
            env=self.environ(),
            capture_output=True,
            text=True,
            timeout=120,
        )
        if check:
            assert done.returncode == 0, f"exit {done.returncode}:\n{done.stdout}\n{done.stderr}"
        return done


def run_cli(block: Block, ctx: Context) -> None:
    """The command-line block, line by line; then the claims of the text beside it."""
    outputs = [ctx.sh(line).stdout for line in block.text.splitlines() if line.strip()]
    assert all(name in outputs[0] for name in PRESET_NAMES)
    assert outputs[1].startswith("status: converged")
    assert (ctx.folder / "run.csv").read_text().startswith("# cartpole-ftc")
    assert all(out.startswith("status: ") for out in outputs[1:])
    # The claims of the text beside it, checked in this process (they are not a block).
    # "A bad value is reported on one line naming the field, with exit code 2"
    code, err = _cli("simulate", "--set", "plant.cart_mass=-1")
    assert code == 2 and len(err.splitlines()) == 1 and "plant.cart_mass" in err
    code, err = _cli("simulate", "--set", "controller.betta=[1,2,3,4]")
    assert code == 2 and "did you mean controller.beta?" in err
    # "`cartpole-ftc simulate --preset paper-gains --check` exits 1"
    assert _cli("simulate", "--preset", "paper-gains", "--check")[0] == 1


def _cli(*argv: str) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(list(argv))
    return code, err.getvalue()


def run_simulate_in_python(block: Block, ctx: Context) -> None:
    status, settling, peak = ctx.python(block.text).split()
    assert status == "converged"
    # the presets' table: scenario-2 stays below 1e-3 from t ≈ 3.6 s, and γ barely matters
    assert round(float(settling), 1) == 3.6
    assert float(peak) > 0


def run_curl(block: Block, ctx: Context) -> None:
    """The curl block; the text after it says what each answers."""
    answers = _json_values(ctx.sh(block.text).stdout)
    health, paper, batch = answers
    assert health == {"status": "ok", "version": cartpole_ftc.__version__}
    assert paper["status"] == "diverged" and 0.02 <= paper["t_end"] <= 0.04
    first_force = re.search(r"the first force is about ([\d,]+) N", README.read_text())
    assert first_force and round(paper["trajectory"]["u"][0], -2) == float(
        first_force.group(1).replace(",", "")
    )
    assert batch["count"] == len(batch["runs"]) == 6
    assert (ctx.folder / "run.csv").read_text().startswith("# cartpole-ftc")


def run_pandas(block: Block, ctx: Context) -> None:
    lines = ctx.python(block.text).splitlines()
    assert lines[0].split() == ["t", "x", "theta", "u"]
    assert len(lines) == 4 and float(lines[-1].split()[1]) == 40.0  # the last sample, t = 40 s


def run_httpx(block: Block, ctx: Context) -> None:
    first, *rows = ctx.python(block.text).splitlines()
    status, settling, samples = first.split()
    assert status == "converged" and round(float(settling), 1) == 3.6
    assert int(samples) == 4001  # 40 s every 10 ms, both ends
    assert len(rows) == 12  # 4 values of β4 by 3 of γ
    assert rows[0].startswith("{'controller.beta[3]': 60, 'controller.gamma': 0.5}")
    assert all(row.split()[-2] in ("converged", "completed", "diverged") for row in rows)


def run_websockets(block: Block, ctx: Context) -> None:
    *frames, done = ctx.python(block.text).splitlines()
    assert frames and all(re.fullmatch(r"t = +[\d.]+ s  x = [+-][\d.]+ m", f) for f in frames)
    assert frames[-1].startswith("t =  5.00 s")
    status, settling = done.split()
    assert status == "converged" and round(float(settling), 1) == 3.6  # as in the presets' table


def check_layout(block: Block, ctx: Context) -> None:
    """Every file and folder the layout names in its first column exists."""
    missing, top = [], ROOT
    for line in block.text.splitlines():
        if not line.strip() or line.startswith("    "):  # a description's second line
            continue
        indented = line.startswith("  ")
        column = line.strip().split("  ")[0]
        names = [name.strip() for name in column.split(",")]
        base = top if indented else ROOT
        missing += [name for name in names if not (base / name).exists()]
        if not indented:
            top = ROOT / column
    assert missing == [], "named in the README's layout but missing"


def run_check(block: Block, ctx: Context) -> None:
    """The gain check's block, as written; the verdicts the text beside it quotes."""
    assert ctx.sh(block.text).stdout.splitlines()[0] == "linear limit: unstable, 11.87 ± 25.99j"
    default = ctx.sh("cartpole-ftc check --preset hand-tuned").stdout.splitlines()[0]
    assert default == "linear limit: stable, slowest mode −0.12 ± 1.63j (τ = 8.3 s)"
    tuned = ctx.sh("cartpole-ftc check --preset scenario-1").stdout.splitlines()[0]
    assert tuned == "linear limit: stable, slowest mode −1.08 ± 2.69j (τ = 0.92 s)"


def run_analyses(block: Block, ctx: Context) -> None:
    """The map and Monte Carlo commands: what they print and the files they write."""
    out = ctx.sh(block.text).stdout
    assert "map of 441 cells (initial_state.x × initial_state.theta, 21 a row)" in out
    assert re.search(r"success rate: [\d.]+ \(95 % Wilson interval [\d.]+–[\d.]+\)", out)
    assert len((ctx.folder / "map.csv").read_text().splitlines()) == 442
    assert json.loads((ctx.folder / "mc.json").read_text())["samples"] == 200


def run_job_curl(block: Block, ctx: Context) -> None:
    """POST /api/jobs answers with the job's id and where to follow it."""
    (job,) = _json_values(ctx.sh(block.text).stdout)
    assert job["kind"] == "montecarlo" and job["status"] in ("queued", "running")
    assert job["urls"]["self"] == f"/api/jobs/{job['id']}"


RUNNERS: dict[str, Callable[[Block, Context], None]] = {
    "cartpole-ftc map --preset scenario-1 --set duration=20 \\": run_analyses,
    "curl -s -X POST http://127.0.0.1:8000/api/jobs -H 'Content-Type: application/json' "
    """-d '{"kind": "montecarlo",""": run_job_curl,
    "cartpole-ftc presets": run_cli,
    "cartpole-ftc check --preset paper-gains": run_check,
    "from cartpole_ftc import simulate": run_simulate_in_python,
    "curl -s http://127.0.0.1:8000/api/health": run_curl,
    "import pandas as pd": run_pandas,
    "import httpx": run_httpx,
    "import asyncio, json": run_websockets,
    "server/cartpole_ftc/": check_layout,
}


def _json_values(text: str) -> list:
    decoder, values, index = json.JSONDecoder(), [], 0
    while index < len(text.rstrip()):
        value, index = decoder.raw_decode(text, index)
        values.append(value)
        while index < len(text) and text[index].isspace():
            index += 1
    return values


README_BLOCKS = blocks(README.read_text())


def test_every_block_is_run_or_listed_as_not_runnable():
    keys = [block.key for block in README_BLOCKS]
    unclaimed = [
        f"line {b.line}: {b.key}" for b in README_BLOCKS if b.key not in RUNNERS | NOT_RUNNABLE
    ]
    assert unclaimed == [], "README blocks neither run nor listed as not runnable"
    assert len(keys) == len(set(keys)), (
        "two README blocks start alike; this test tells them apart by it"
    )
    stale = [key for key in [*RUNNERS, *NOT_RUNNABLE] if key not in keys]
    assert stale == [], "entries of this test that match no README block"
    assert not set(RUNNERS) & set(NOT_RUNNABLE)


@pytest.mark.timeout(240)
def test_every_runnable_block_runs_as_written_and_its_claims_hold(tmp_path, cli_server):
    runnable = [block for block in README_BLOCKS if block.key in RUNNERS]
    with cli_server([str(BIN / "cartpole-ftc")]) as url:
        ctx = Context(port=int(url.rsplit(":", 1)[1]), folder=tmp_path)
        failures = []
        for block in runnable:
            try:
                RUNNERS[block.key](block, ctx)
            except AssertionError as error:
                failures.append(f"README line {block.line} ({block.key}): {error}")
    assert failures == []
    assert len(runnable) == len(RUNNERS)


def test_the_settling_times_the_readme_compares_are_the_simulations():
    """'it reaches 1e-3 first (7.1 s against 15.1 s)', of the LQR and hand-tuned; and the
    tuned scenario-1 before both."""
    text = README.read_text()
    stated = re.findall(
        r"reaches 1e-3 (?:first|before `hand-tuned`)\s+\(([\d.]+) s against ([\d.]+) s\)", text
    )
    assert stated, "README.md no longer compares the settling times of LQR and hand-tuned"
    lqr = round(simulate({"preset": "lqr-baseline"}).metrics.settling_time, 1)
    gentle = round(simulate({"preset": "hand-tuned"}).metrics.settling_time, 1)
    assert {(float(a), float(b)) for a, b in stated} == {(lqr, gentle)}
    tuned = round(simulate({"preset": "scenario-1"}).metrics.settling_time, 1)
    assert f"after `scenario-1` ({tuned} s)" in text
    assert f"`scenario-1` gets there at {tuned} s" in text

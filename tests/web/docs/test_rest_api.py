"""The REST API guide (web/docs/rest-api.md): its blocks run as written, and say true.

The blocks run in the guide's order in one folder: the curl block writes the run.csv that
the pandas block reads.
"""

from __future__ import annotations

import re

import pytest

import cartpole_ftc
from tests.doc_examples import ROOT, Block, Context, Examples, json_values


def run_curl(block: Block, ctx: Context) -> None:
    """'The first answers {"status": "ok", ...}, the second a diverged run that ends at
    t ≈ 0.03 s, and the batch 6 runs'; the CSV opens with its # block."""
    health, paper, batch = json_values(ctx.sh(block.text).stdout)
    assert health == {"status": "ok", "version": cartpole_ftc.__version__}
    assert paper["status"] == "diverged" and 0.02 <= paper["t_end"] <= 0.04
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


EXAMPLES = Examples(
    ROOT / "web" / "docs" / "rest-api.md",
    runners={
        "curl -s http://127.0.0.1:8000/api/health": run_curl,
        "import pandas as pd": run_pandas,
        "import httpx": run_httpx,
        "import asyncio, json": run_websockets,
    },
)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


@pytest.mark.timeout(240)
def test_every_runnable_block_runs_as_written_and_its_claims_hold(docs_server, tmp_path):
    EXAMPLES.assert_run(docs_server, tmp_path)

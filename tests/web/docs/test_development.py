"""The development guide (web/docs/development.md): its layout names files that exist, and
its other blocks are commands and outputs of the suite and the benchmarks."""

from __future__ import annotations

from tests.doc_examples import ROOT, Block, Context, Examples

GUIDE = ROOT / "web" / "docs" / "development.md"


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
    assert missing == [], "named in the layout but missing"


EXAMPLES = Examples(
    GUIDE,
    runners={"server/cartpole_ftc/": check_layout},
    not_runnable={
        'python -m pip install -e ".[test]"': (
            "an install, this very suite (both tiers) and ruff; .ci/run runs them"
        ),
        "python -m tests.benchmarks.simulation # speed of the core, and python-control for "
        "comparison": "benchmarks of a minute each, run by hand: speed is not a test's to judge",
        "first run in a fresh process (import + cached compile + run): 0.71 s   [goal <= 3 s]": (
            "what the benchmarks printed: output, not a command"
        ),
        "map 100 x 100 of scenario-1, 20 s, 2 workers: wall 15.65 s, CPU 27.37 s "
        "(so 13.69 s on 2 idle cores)": "what the benchmarks printed: output, not a command",
    },
)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


def test_every_runnable_block_runs_as_written_and_its_claims_hold(tmp_path):
    EXAMPLES.assert_run(None, tmp_path)  # the layout needs no server

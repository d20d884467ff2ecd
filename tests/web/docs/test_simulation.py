"""The guide to how the simulation works (web/docs/simulation.md): the settling times it
compares are the simulations'; it has no blocks, and any it gains are held to the rule."""

from __future__ import annotations

from cartpole_ftc import simulate
from tests.doc_examples import ROOT, Examples

GUIDE = ROOT / "web" / "docs" / "simulation.md"
EXAMPLES = Examples(GUIDE)


def test_every_block_is_run_or_listed_as_not_runnable():
    EXAMPLES.assert_claimed()


def test_the_settling_times_it_compares_are_the_simulations():
    """'The LQR reaches 1e-3 first (7.1 s against 15.1 s) … The tuned `scenario-1` gets
    there at 3.6 s, with a 279 N first force against the LQR's 147 N'."""
    text = " ".join(GUIDE.read_text().split())
    lqr, gentle, tuned = (
        simulate({"preset": name}) for name in ("lqr-baseline", "hand-tuned", "scenario-1")
    )
    assert (
        f"reaches 1e-3 first ({lqr.metrics.settling_time:.1f} s against "
        f"{gentle.metrics.settling_time:.1f} s)"
    ) in text
    assert (
        f"`scenario-1` gets there at {tuned.metrics.settling_time:.1f} s, with a "
        f"{abs(tuned.trajectory.u[0]):.0f} N first force against the LQR's "
        f"{lqr.metrics.peak_force:.0f} N"
    ) in text

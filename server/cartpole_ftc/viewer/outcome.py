"""The words the page shows about a run: its outcome, its metrics, its goals, the preview line.

Pure functions from a :class:`~cartpole_ftc.simulator.Run` (SI units) to markdown.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cartpole_ftc.goals import Goal, assess, verdict
from cartpole_ftc.results import metrics_of
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.simulator import Run


def final_outcome(run: Run, request: SimulationRequest | None = None) -> str:
    """The status line once a run has been played to its end; a kicked run that converged
    says how it recovered from the kick it settled after (``request``: the run's own)."""
    if run.status == "converged":
        kicked = _recovered(run, request) if request is not None else None
        return kicked or (
            f"**Outcome: converged** — settled at t = {run.settling_time:.3f} s: "
            f"max(|x − x_ref|, |θ|) < {run.settling_tolerance:g} from then on."
        )
    if run.status == "diverged":
        return f"**Outcome: diverged** at t = {run.stop_time:.4g} s — {run.reason}."
    if run.status == "tripped":  # the reason names the limit, where and when
        return f"**Outcome: tripped** — {run.reason}."
    return (
        "**Outcome: completed** — the run reached its end without settling to within "
        f"{run.settling_tolerance:g}."
    )


def settled_before(run: Run, request: SimulationRequest, t: float) -> float | None:
    """The sample time (s) from which the error stayed within the tolerance up to ``t``
    s, or None if it was outside it just before ``t``."""
    samples = run.samples
    times = samples[:, 0]
    error = np.maximum(np.abs(samples[:, 1] - request.controller.x_ref), np.abs(samples[:, 3]))
    before = times < t
    outside = np.flatnonzero(before & (error >= run.settling_tolerance))
    first_inside = 0 if outside.size == 0 else outside[-1] + 1
    if first_inside >= np.count_nonzero(before):
        return None
    return float(times[first_inside])


def _recovered(run: Run, request: SimulationRequest) -> str | None:
    """The converged line of a run that a kick took out of the band it had settled in."""
    settled = run.settling_time
    kicks = [k for k in request.kicks if settled is not None and k.time < settled]
    if not kicks:
        return None
    kick = kicks[-1]  # the one it had to recover from last
    band = f"max(|x − x_ref|, |θ|) < {run.settling_tolerance:g}"
    earlier = settled_before(run, request, kick.time)
    if earlier is None:
        return (
            f"**Outcome: converged** — settled at t = {settled:.3f} s, after the kick at "
            f"{kick.time:.2f} s (it had not settled before it): {band} from then on."
        )
    return (
        f"**Outcome: converged** — recovered in {settled - kick.time:.2f} s from the kick at "
        f"{kick.time:.2f} s: settled by {earlier:.2f} s, kicked out, and {band} again from "
        f"t = {settled:.3f} s on."
    )


def playing(t: float, end: float, paused: bool = False, slow: float | None = None) -> str:
    """The status line while a run plays or is paused; ``slow`` names the speed of a short
    run played in slow motion."""
    state = "paused" if paused else "running"
    digits = 2 if end >= 1 else 3
    line = f"**Outcome:** {state} — t = {t:.{digits}f} s of {end:.{digits}f} s"
    if slow is not None:
        line += f", in slow motion ({slow:.2g}×: the run is shorter than a second)"
    return line + "."


READY = "**Outcome:** press **Run** to play these settings."


def preview_line(run: Run) -> str:
    """One line under the preview chart: what the whole run will do."""
    if run.status in ("diverged", "tripped"):
        verb = "diverges" if run.status == "diverged" else "trips"
        return f"Preview: **{verb}** at t = {run.stop_time:.4g} s; peak |u| {run.peak_force:.4g} N."
    verdict = (
        f"**converges**, settling at {run.settling_time:.2f} s"
        if run.status == "converged"
        else "**completes** without settling"
    )
    return (
        f"Preview: {verdict}; peak |u| {run.peak_force:.4g} N; "
        f"max |x| {run.max_cart_excursion:.3g} m."
    )


def metrics(run: Run) -> list[tuple[str, str]]:
    """(name, value with unit) of each metric of a run."""
    settling = "never" if run.settling_time is None else f"{run.settling_time:.3f} s"
    return [
        ("settling time", f"{settling} (tolerance {run.settling_tolerance:g})"),
        ("peak |u|", f"{run.peak_force:.4g} N"),
        ("∫u² dt", f"{run.control_energy:.4g} N²·s"),
        ("∫|x − x_ref| dt", f"{run.iae_x:.4g} m·s"),
        ("∫|θ| dt", f"{run.iae_theta:.4g} rad·s"),
        ("max |x|", f"{run.max_cart_excursion:.4g} m"),
        ("final Ĝ", f"{run.final_g_hat:.4g} N"),
    ]


def metrics_line(run: Run) -> str:
    """The metrics in one compact paragraph, ``name value`` separated by middle dots."""
    return (
        "<small>" + " · ".join(f"{name} **{value}**" for name, value in metrics(run)) + "</small>"
    )


def goals_line(run: Run, goals: Sequence[Goal]) -> str:
    """The verdict on the request's goals (a preset's assignment) once a run has played:
    ``**Goals: failed** (2 of 3 passed) — ✓ settling_time < 2: passed (1.206) · ✗ …``;
    empty without goals."""
    if not goals:
        return ""
    results = assess(goals, metrics_of(run))
    passed = sum(result.passed for result in results)
    word = "passed" if passed == len(results) else "failed"
    listed = " · ".join(("✓ " if r.passed else "✗ ") + verdict(r) for r in results)
    return f"**Goals: {word}** ({passed} of {len(results)} passed) — {listed}"


def invalid(problems: list[str]) -> str:
    """The status line while a control holds a value the schema refuses."""
    listed = "; ".join(problems)
    return f"**Not run — invalid input, nothing sent:** {listed}"

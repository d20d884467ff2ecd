"""The words the page shows about a run: its outcome, its metrics, its goals, the preview line.

Pure functions from a :class:`~cartpole_ftc.simulator.Run` (SI units) to markdown. A
swing-up's outcome keeps the run's status word and says what the swing did, from the run's
own metrics and trajectory: "swung up in 5.98 s, caught at |θ| = 0.35 rad, settled 1.54 s
later", or why not (tripped while swinging, never caught, lost after the catch).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cartpole_ftc.goals import Goal, assess, verdict
from cartpole_ftc.results import metrics_of
from cartpole_ftc.schema import SWING_STATUSES, SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.viewer import swing_up
from cartpole_ftc.viewer.page_system import run_system


def final_outcome(run: Run, request: SimulationRequest | None = None) -> str:
    """The status line once a run has been played to its end; a kicked run that converged
    says how it recovered from the kick it settled after, a swing-up what its swing did
    (``request``: the run's own)."""
    if run.swing is not None and request is not None:
        return swing_outcome(run, request)
    if run.status == "converged":
        kicked = _recovered(run, request) if request is not None else None
        return kicked or (
            f"**Outcome: converged** — settled at t = {run.settling_time:.3f} s: "
            f"{run_system(run).error} < {run.settling_tolerance:g} from then on."
        )
    if run.status == "diverged":
        return f"**Outcome: diverged** at t = {run.stop_time:.4g} s — {run.reason}."
    if run.status == "tripped":  # the reason names the limit, where and when
        return f"**Outcome: tripped** — {run.reason}."
    if run.status in SWING_STATUSES:  # the reason says when it caught and lost, if it did
        return f"**Outcome: {run.status.replace('_', ' ')}** — {run.reason}."
    return (
        "**Outcome: completed** — the run reached its end without settling to within "
        f"{run.settling_tolerance:g}."
    )


def swing_outcome(run: Run, request: SimulationRequest) -> str:
    """The status line of a swing-up played to its end (see the module docstring)."""
    assert run.swing is not None and request.controller.catch is not None
    catch = request.controller.catch
    if run.status == "tripped":
        when = swing_up.mode_name(swing_up.mode_at(run, run.stop_time))
        return f"**Outcome: tripped** while {when} — {run.reason}."
    if run.status == "diverged":
        return f"**Outcome: diverged** at t = {run.stop_time:.4g} s — {run.reason}."
    caught = caught_line(run)
    if caught is None:
        return (
            f"**Outcome: never caught** in {request.duration:g} s — the swing did not bring "
            f"|θ| (wrapped) below the catch angle {catch.angle:g} rad."
        )
    lost = swing_up.lost_at(run)
    if lost is not None:
        return (
            f"**Outcome: lost** after catch at t = {lost:.2f} s — {caught}, then |θ| passed "
            f"{catch.release_angle:g} rad and the swing did not catch it again in "
            f"{request.duration:g} s."
        )
    if run.settling_time is None:
        return (
            f"**Outcome: completed** — {caught}, balanced to the end without settling to "
            f"within {run.settling_tolerance:g}."
        )
    band = f"{run_system(run).error} < {run.settling_tolerance:g}"
    later = run.settling_time - (run.swing[3] or 0.0)
    return (
        f"**Outcome: converged** — {caught}, settled {later:.2f} s later: {band} from "
        f"t = {run.settling_time:.3f} s on."
    )


def caught_line(run: Run) -> str | None:
    """``swung up in 5.98 s, caught at |θ| = 0.35 rad`` (and, caught more than once, when
    it was lost and caught last); None if it never caught."""
    assert run.swing is not None
    catches, losses, first, last = run.swing
    angle = swing_up.caught_angle(run)
    if first is None or angle is None:
        return None
    line = f"swung up in {first:.2f} s, caught at |θ| = {angle:.2f} rad"
    if catches > 1:
        times = "once" if losses == 1 else f"{losses} times"
        line += f"; lost {times}, caught for the last time at t = {last:.2f} s"
    return line


def settled_before(run: Run, request: SimulationRequest, t: float) -> float | None:
    """The sample time (s) from which the error stayed within the tolerance up to ``t``
    s, or None if it was outside it just before ``t``."""
    times = run.samples[:, 0]
    error = run.errors(request.controller.x_ref)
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
    band = f"{run_system(run).error} < {run.settling_tolerance:g}"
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


def playing(
    t: float, end: float, paused: bool = False, slow: float | None = None, mode: str = ""
) -> str:
    """The status line while a run plays or is paused; ``slow`` names the speed of a short
    run played in slow motion, ``mode`` a swing-up's mode at ``t`` (swinging, balancing)."""
    state = "paused" if paused else "running"
    digits = 2 if end >= 1 else 3
    line = f"**Outcome:** {state} — t = {t:.{digits}f} s of {end:.{digits}f} s"
    if mode:
        line += f", {mode}"
    if slow is not None:
        line += f", in slow motion ({slow:.2g}×: the run is shorter than a second)"
    return line + "."


READY = "**Outcome:** press **Run** to play these settings."


def preview_line(run: Run) -> str:
    """One line under the preview chart: what the whole run will do."""
    words = run_system(run)
    peak = f"peak |{words.force}| {run.peak_force:.4g} {words.force_unit}"
    if run.status in ("diverged", "tripped"):
        verb = "diverges" if run.status == "diverged" else "trips"
        return f"Preview: **{verb}** at t = {run.stop_time:.4g} s; {peak}."
    verdicts = {
        "converged": f"**converges**, settling at {run.settling_time or 0.0:.2f} s",
        "never_caught": "**never caught** (the swing never reaches the catch angle)",
        "lost": "**lost** after its catch and not caught again",
    }
    verdict = verdicts.get(run.status, "**completes** without settling")
    if run.swing is not None and run.swing[2] is not None:
        verdict += f"; caught at {run.swing[2]:.2f} s"
    excursion = f"{words.excursion} {run.max_cart_excursion:.3g} {words.excursion_unit}"
    return f"Preview: {verdict}; {peak}; {excursion}."


def metrics(run: Run) -> list[tuple[str, str]]:
    """(name, value with unit) of each metric of a run."""
    settling = "never" if run.settling_time is None else f"{run.settling_time:.3f} s"
    words = run_system(run)
    u, unit = words.force, words.force_unit
    return [
        *swing_metrics(run),
        ("settling time", f"{settling} (tolerance {run.settling_tolerance:g})"),
        (f"peak |{u}|", f"{run.peak_force:.4g} {unit}"),
        (f"∫{u}² dt", f"{run.control_energy:.4g} {energy_unit(unit)}"),
        (words.iae_x, f"{run.iae_x:.4g} {words.iae_x_unit}"),
        ("∫|θ| dt", f"{run.iae_theta:.4g} rad·s"),
        (words.excursion, f"{run.max_cart_excursion:.4g} {words.excursion_unit}"),
        ("final Ĝ", f"{run.final_g_hat:.4g} {unit}"),
    ]


def energy_unit(unit: str) -> str:
    """The unit of ∫u² dt for an input in ``unit``: ``N²·s``, ``(N·m)²·s``."""
    return f"{unit}²·s" if "·" not in unit else f"({unit})²·s"


def swing_metrics(run: Run) -> list[tuple[str, str]]:
    """(name, value) of a swing-up's own metrics; none for another run."""
    if run.swing is None:
        return []
    catches, losses, first, last = run.swing
    up = "never" if first is None else f"{first:.3f} s"
    count = f"{catches} (lost {losses})"
    if last is not None and catches > 1:
        count += f", the last at {last:.3f} s"
    return [("swing-up time", up), ("catches", count)]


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


def counted(counts: dict[str, int]) -> str:
    """Runs or cells per status in words, e.g. "878 converged, 12 completed, 0 diverged, 10
    tripped, 3 never caught": a swing-up's statuses only where there are some."""
    return ", ".join(
        f"{count} {status.replace('_', ' ')}"
        for status, count in counts.items()
        if count or status not in SWING_STATUSES
    )

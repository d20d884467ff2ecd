"""The reference run of one tab: keep a run to compare against, or run LQR as one.

While a tab has a reference, every chart overlays it (dashed grey), a ghost cart–pole
plays it in step with the run, and a table compares the two runs' metrics. The reference
lives with the tab: it survives preset changes, edits and Run, and goes on Clear reference,
reload or tab close. **Compare with LQR** simulates the current initial state, plant,
model, disturbance, kicks and timing under the ``lqr-baseline`` controller (keeping x_ref
and the actuator limit), so the only difference is the control law; for a swing-up, the same
swing and switch with the baseline's LQR as the catch, so the only difference is the law that
balances.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from viser import GuiApi

from cartpole_ftc.results import resolve
from cartpole_ftc.schema import Gains, SimulationRequest
from cartpole_ftc.simulator import Run
from cartpole_ftc.viewer import swing_up
from cartpole_ftc.viewer.convergence import decade_times
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.outcome import energy_unit
from cartpole_ftc.viewer.page_system import CARTPOLE, page_system, run_system
from cartpole_ftc.viewer.tab_state import TabState

LQR_PRESET = CARTPOLE.lqr_preset  # the cart–pole's baseline (the wheel's: its own)
FOLDER = "Compare with a reference"
KEEP, COMPARE_LQR, CLEAR = "Keep as reference", "Compare with LQR", "Clear reference"
# The table's rows, in the cart–pole's words (the wheel's say τ and φ̇: see metric_rows).
METRICS = ("settling time", "peak |u|", "∫u² dt", "max |x|", "time per decade")


def lqr_request(request: SimulationRequest) -> dict[str, Any]:
    """``request`` with its system's LQR baseline (the cart–pole's lqr-baseline, the
    wheel's wheel-lqr) in place of its own controller (same x_ref and u_max), as a whole
    request without a preset; a swing-up keeps its swing and switch and catches with that
    LQR."""
    tree = request.model_dump(exclude={"preset"})
    baseline = resolve({"preset": page_system(request).lqr_preset}).controller
    if swing_up.is_swing_up(request):
        tree["controller"]["catch"].update(kind="lqr", q=baseline.q, r=baseline.r)
        return tree
    controller = baseline.model_dump()
    controller["x_ref"] = request.controller.x_ref
    controller["u_max"] = request.controller.u_max
    tree["controller"] = controller
    return tree


def describe_run(request: SimulationRequest) -> str:
    """A few words naming a run's controller: ``api (ℓ = 1, γ = 0.1)`` or ``lqr``."""
    ctrl = request.controller
    if swing_up.is_swing_up(request) and ctrl.catch is not None:
        return f"swingup, caught by {describe_law(ctrl.catch)}"
    return describe_law(ctrl)


def describe_law(gains: Gains) -> str:
    """``api (ℓ = 1, γ = 0.1)``, ``lqr`` or ``none``: a balancing law in a few words."""
    if gains.kind == "api":
        return f"api (ℓ = {gains.ell:g}, γ = {gains.gamma:g})"
    return gains.kind


def decades_text(run: Run, count: int = 6) -> str:
    """The first ``count`` times per decade below 1e-1, e.g. ``2.73, 2.83, 2.04 s``."""
    spans = [value for _, value in decade_times(run)[1 : count + 1]]
    if not spans or all(value is None for value in spans):
        return "—"
    return ", ".join("—" if v is None else f"{v:.2f}" for v in spans) + " s"


def metric_rows(run: Run) -> list[tuple[str, str]]:
    """(metric, value) for the comparison table, in markdown (its bars escaped)."""
    settling = "never" if run.settling_time is None else f"{run.settling_time:.2f} s"
    if run.status in ("diverged", "tripped"):
        settling = f"{run.status} at {run.stop_time:.3g} s"
    words = run_system(run)
    unit = words.force_unit
    rows = (
        ("settling time", settling),
        (f"peak |{words.force}|", f"{run.peak_force:.4g} {unit}"),
        (f"∫{words.force}² dt", f"{run.control_energy:.4g} {energy_unit(unit)}"),
        (words.excursion, f"{run.max_cart_excursion:.3g} {words.excursion_unit}"),
        ("time per decade", decades_text(run)),
    )
    return [(name.replace("|", "\\|"), value) for name, value in rows]


def comparison_table(run: Run | None, reference: Run) -> str:
    """Markdown: the metrics of this run (if played) and of the reference, side by side."""
    theirs = metric_rows(reference)
    if run is None:
        lines = ["| metric | reference |", "|---|---:|"]
        lines += [f"| {name} | {value} |" for name, value in theirs]
        return "\n".join(lines)
    lines = ["| metric | this run | reference |", "|---|---:|---:|"]
    for (name, mine), (_, other) in zip(metric_rows(run), theirs, strict=True):
        lines.append(f"| {name} | {mine} | {other} |")
    return "\n".join(lines)


class ReferencePanel:
    """The three buttons and the comparison table; the session decides what they do."""

    def __init__(
        self,
        gui: GuiApi,
        keep: Callable[[], None],
        clear: Callable[[], None],
        lqr: Callable[[], None],
    ) -> None:
        with gui.add_folder(FOLDER):
            self.keep = gui.add_button(KEEP, hint="Pin this run to compare")
            self.lqr = gui.add_button(
                COMPARE_LQR, hint="Run these settings under LQR as the reference"
            )
            self.clear = gui.add_button(CLEAR, disabled=True)
            self.caption = gui.add_markdown("<small>No reference: keep a run or run LQR.</small>")
            self.table = gui.add_markdown("")
        self.keep.on_click(from_user(lambda _: keep()))
        self.clear.on_click(from_user(lambda _: clear()))
        self.lqr.on_click(from_user(lambda _: lqr()))

    def show(self, run: Run | None, reference: Run | None, named: str = "") -> None:
        """Show the comparison of ``run`` against ``reference`` (None: no reference)."""
        self.clear.disabled = reference is None
        if reference is None:
            self.caption.content = "<small>No reference: keep a run or run LQR.</small>"
            self.table.content = ""
            return
        self.caption.content = (
            f"<small>Reference: {named}, dashed grey in every chart, the grey ghost in the "
            "3D view.</small>"
        )
        self.table.content = comparison_table(run, reference)

    def settings_changed(self, state: TabState) -> None:
        """Nothing: the reference stays through edits, presets and kicks."""

    def close(self) -> None:
        """Nothing runs for the reference."""

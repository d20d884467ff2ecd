"""The Tune panel of one tab: search robust gains for its settings, watch, cancel, use them.

**Tune** submits the tab's current request as a background job of kind ``tune``
(:mod:`cartpole_ftc.analysis.tune`) through the page's
:class:`~cartpole_ftc.viewer.jobcontrol.JobControl`, as the Map and Robustness panels do: it
shares the service's bounded queue, is listed at ``/api/jobs`` like any other job, and its
Run, Cancel, progress bar and status line (runs done of the budget, elapsed time, ETA) are the
control's. The panel adds its standing line, told with the job's progress: the best worst
case and β found so far, and what the search said of the starting gains (that they fail on
so many cases while it looks for feasible ones, and how close it has come). Then what the
search found, and **Use these gains**, which loads the tuned β (and ℓ, γ) into the inputs
and so re-runs the preview. Its inputs are the spec's: budget, seed, the force and excursion
limits (0: the rig's, see :func:`~cartpole_ftc.analysis.robust.limits_for`) and the share of
control periods a feasible case may spend at the actuator's limit. A swing-up is tuned through
its catch (the search's ``target``, said with the result), and **Use these gains** loads them
into the catch's inputs (the Swing-up folder).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from viser import GuiApi

from cartpole_ftc.analysis.tune import OBJECTIVE_UNITS, TuneBest, TuneResult, TuneSpec
from cartpole_ftc.jobs.info import JobInfo, JobProgress
from cartpole_ftc.merge import deep_merge
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.jobcontrol import JobControl, unavailable_for
from cartpole_ftc.viewer.tab_state import TabState

DEFAULT_BUDGET = 1000  # runs: about 5 s of two idle cores for 40 s runs
INTRO = (
    "<small>Searches β (CMA-ES) for the best worst-case settling time over the 8 corners of "
    "±20 % on M, m, l, from these settings. A case is feasible when it settles, does not trip "
    "the rig, spends at most the share below at the actuator's limit, and keeps to the force "
    "and excursion limits: 0 takes the rig's (its actuator's force at the limit, its track's "
    "half-length), or 300 N and 10 m without a rig. A swing-up is tuned through its catch: "
    "its β for catching, each case the whole swung-up run, its settling time counted from "
    "t = 0, and a case never caught or lost after a catch infeasible.</small>"
)


class TunePanel:
    """The panel's inputs, its job control and what the search has found; ``base()`` gives
    the tab's current request (None if invalid), ``use(fields)`` loads tuned fields."""

    def __init__(
        self,
        gui: GuiApi,
        jobs: JobService,
        tab: int,
        base: Callable[[], dict[str, Any] | None],
        use: Callable[[dict[str, Any]], None],
    ) -> None:
        self.base, self.use_gains = base, use
        self.result: TuneResult | None = None
        with gui.add_folder("Tune the gains", expand_by_default=False):
            gui.add_markdown(INTRO)
            limit = jobs.limits.max_tune_runs
            self.budget = gui.add_number(
                f"Budget [runs] [72, {limit}]", DEFAULT_BUDGET, min=72, max=limit, step=1
            )
            self.seed = gui.add_number("Seed [0, 1000]", 0, min=0, max=1000, step=1)
            self.force_limit = gui.add_number(
                "Feasible peak |u| [N], 0: the rig's", 0.0, min=0.0, max=1e6, step=0.1
            )
            self.excursion_limit = gui.add_number(
                "Feasible max |x| [m], 0: the rig's", 0.0, min=0.0, max=1e4, step=0.01
            )
            self.max_saturation = gui.add_number(
                "Feasible share at the limit [0, 1]", 0.2, min=0.0, max=1.0, step=0.01
            )
            self.job = JobControl(
                gui,
                jobs,
                tab,
                "Tune",
                self.spec,
                self.show,
                what="Search",
                hint="search in the background",
                on_progress=self.progress,
            )
            self.found = gui.add_markdown("")
            self.use = gui.add_button("Use these gains", disabled=True)
        self.use.on_click(from_user(lambda _: self.apply()))

    def spec(self) -> TuneSpec:
        """The search the inputs describe, from the tab's current request."""
        base = self.base()
        if base is None:
            raise ValueError("the settings are invalid; fix the marked inputs first")
        return TuneSpec.model_validate(
            {
                "base": base,
                "budget": int(self.budget.value),
                "seed": int(self.seed.value),
                "peak_force_limit": self.force_limit.value or None,  # 0: the rig's
                "excursion_limit": self.excursion_limit.value or None,
                "max_saturation": self.max_saturation.value,
            }
        )

    def progress(self, info: JobInfo) -> None:
        """A report of the search: its best so far (kept once it ends); no gains to use
        until it is done."""
        if info.status in ("queued", "running"):
            self.result = None
        self.use.disabled = self.result is None
        self.found.content = standing_words(info.progress)

    def show(self, text: str) -> None:
        """The search is done: what it found, and its gains to use."""
        self.result = TuneResult.model_validate_json(text)
        self.found.content = result_line(self.result)
        self.use.disabled = False

    def apply(self) -> None:
        """Load the tuned gains into the inputs: the controller's, or a swing-up's catch's."""
        if self.result is not None:
            self.use_gains(tuned_fields(self.result))

    def settings_changed(self, state: TabState) -> None:
        """Offered for the cart–pole alone; the search reads the settings when Tune is pressed."""
        self.job.offer(unavailable_for(state.system, "gain search"))

    def close(self) -> None:
        """The tab has gone: stop its search."""
        self.job.close()


def standing_words(progress: JobProgress) -> str:
    """Where the search stands: its best so far, then what it said of the starting gains and
    how close it has come (alone until a candidate holds every case); empty before either."""
    words = []
    if progress.best is not None:
        words.append(best_words(progress.best) + ".")
    if progress.note is not None:
        words.append(progress.note[0].upper() + progress.note[1:] + ".")
    return f"<small>{' '.join(words)}</small>" if words else ""


def best_words(best: TuneBest) -> str:
    """The best worst case so far and its gains, to three figures."""
    beta = ", ".join(f"{b:.3g}" for b in best.beta)
    unit = OBJECTIVE_UNITS[best.objective_kind]
    whose = "the catch's " if best.tuned == "controller.catch" else ""
    return f"Best so far {best.objective:.3g} {unit} with {whose}β = ({beta})"


def result_line(result: TuneResult) -> str:
    """What the search found, in words; a swing-up's says it tuned its catch, and for what."""
    start = "infeasible" if result.start_objective is None else f"{result.start_objective:.2f} s"
    numbers = ", ".join(f"{b:.4g}" for b in result.controller.balancing.beta)
    beta, before = f"β = ({numbers})", ""
    if result.tuned == "controller.catch":
        beta = f"the catch's {beta}"
        before = f"Tuned {result.target}. "
    if not result.feasible:
        verdict = result.verdict[0].upper() + result.verdict[1:]
        return (
            f"<small>{before}{verdict}: {beta}; {result.evaluations} runs in "
            f"{result.seconds:.1f} s.</small>"
        )
    return (
        f"<small>{before}Worst case over {len(result.cases)} cases: "
        f"**{result.objective:.2f} s** (these settings: {start}); {beta}; "
        f"{result.evaluations} runs in {result.seconds:.1f} s.</small>"
    )


def tuned_fields(result: TuneResult) -> dict[str, Any]:
    """The controller fields the search tuned, where they go: β, ℓ and γ of the controller,
    or under ``catch`` for a swing-up's."""
    gains = result.controller.balancing.model_dump(include={"beta", "ell", "gamma"})
    return {"catch": gains} if result.tuned == "controller.catch" else gains


def tuned_request(request: SimulationRequest, fields: dict[str, Any]) -> SimulationRequest:
    """``request`` with the tuned controller fields (a catch's merged into its catch)."""
    controller = deep_merge(request.controller.model_dump(), fields)
    return resolve({**request.model_dump(exclude={"preset"}), "controller": controller})

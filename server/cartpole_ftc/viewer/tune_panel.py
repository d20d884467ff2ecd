"""The Tune panel of one tab: search robust gains for its settings, watch, cancel, use them.

**Tune** submits the tab's current request as a background job of kind ``tune``
(:mod:`cartpole_ftc.analysis.tune`) to the service's job runner, so it shares the runner's
bounded queue and is listed at ``/api/jobs`` like any other job. A thread of the tab then
reads the job's progress from the store five times a second for the progress bar and its line
(runs done of the budget, elapsed time, ETA, and the best worst case and β found so far) until
it ends. **Cancel** stops it within a chunk.
**Use these gains** loads the tuned β (and ℓ, γ) into the inputs, which re-runs the preview.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from pydantic import ValidationError
from viser import GuiApi

from cartpole_ftc.analysis.tune import OBJECTIVE_UNITS, TuneBest, TuneResult, TuneSpec
from cartpole_ftc.jobs.info import JobProgress, job_info
from cartpole_ftc.jobs.runner import JobsFullError
from cartpole_ftc.jobs.store import ACTIVE
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.viewer.events import from_user

POLL = 0.2  # s between looks at the job
DEFAULT_BUDGET = 1000  # runs: about 5 s of two idle cores for 40 s runs
INTRO = (
    "<small>Searches β (CMA-ES) for the best worst-case settling time over the 8 corners of "
    "±20 % on M, m, l, with peak |u| ≤ 300 N and max |x| ≤ 10 m, from these settings.</small>"
)


class TunePanel:
    """The panel's handles and its one job at a time."""

    def __init__(
        self,
        gui: GuiApi,
        background: Any,
        current: Callable[[], SimulationRequest | None],
        use: Callable[[dict[str, Any]], None],
        stopped: threading.Event,
        client: str,
    ) -> None:
        self.background = background
        self.current, self.use_gains, self.stopped, self.client = current, use, stopped, client
        self.job_id: str | None = None
        self.result: TuneResult | None = None
        with gui.add_folder("Tune the gains", expand_by_default=False):
            gui.add_markdown(INTRO)
            limit = background.limits.max_tune_runs
            self.budget = gui.add_number(
                f"Budget [runs] [72, {limit}]", DEFAULT_BUDGET, min=72, max=limit, step=1
            )
            self.seed = gui.add_number("Seed [0, 1000]", 0, min=0, max=1000, step=1)
            self.tune = gui.add_button("Tune", hint="search in the background")
            self.cancel = gui.add_button("Cancel", disabled=True, hint="stop the search")
            self.bar = gui.add_progress_bar(0.0)
            self.text = gui.add_markdown("")
            self.use = gui.add_button("Use these gains", disabled=True)
        self.tune.on_click(from_user(lambda _: self.start()))
        self.cancel.on_click(from_user(lambda _: self.stop()))
        self.use.on_click(from_user(lambda _: self.apply()))

    def start(self) -> None:
        """Submit a tune of the current settings and follow it."""
        request = self.current()
        if request is None:
            self.text.content = "Fix the invalid inputs first."
            return
        spec_data = {
            "base": request.model_dump(exclude={"preset"}),
            "budget": int(self.budget.value),
            "seed": int(self.seed.value),
        }
        try:
            spec = TuneSpec.model_validate(spec_data)
            work = spec.prepare(self.background.limits)
            runner = self.background.runner
            record = runner.submit("tune", spec.model_dump_json(), work, self.client)
        except ValidationError as error:
            self.text.content = "Not tuned: " + "; ".join(e["msg"] for e in error.errors())
            return
        except JobsFullError as error:
            self.text.content = f"Not tuned: {error}"
            return
        self.job_id, self.result = record.id, None
        self._running(True)
        threading.Thread(target=self._follow, args=(record.id,), daemon=True).start()

    def stop(self) -> None:
        """Cancel the running search."""
        if self.job_id is not None:
            self.background.runner.cancel(self.job_id)

    def apply(self) -> None:
        """Load the tuned gains into the inputs."""
        if self.result is not None:
            fields = self.result.controller.model_dump(include={"beta", "ell", "gamma"})
            self.use_gains(fields)

    def _running(self, running: bool) -> None:
        self.tune.disabled = running
        self.cancel.disabled = not running
        self.use.disabled = running or self.result is None

    def _follow(self, job_id: str) -> None:
        store = self.background.store
        while not self.stopped.wait(POLL):
            record = store.get(job_id)
            if record is None:
                return
            progress = job_info(record).progress
            self.bar.value = round(100.0 * progress.fraction, 1)
            if record.status in ACTIVE:
                self.text.content = progress_line(progress)
                continue
            if record.status == "done":
                self.result = TuneResult.model_validate_json(store.result(job_id))
                self.bar.value = 100.0
                self.text.content = result_line(self.result)
            else:
                self.text.content = f"Search {record.status}" + (
                    f": {record.error}" if record.error else "."
                )
            self._running(False)
            return


def progress_line(progress: JobProgress) -> str:
    """Runs done of the budget, time so far and to go (s), and the best so far."""
    words = f"{progress.done:,} of {progress.total:,} runs, {progress.elapsed:.0f} s"
    if progress.eta is not None:
        words += f", about {progress.eta:.0f} s to go"
    if progress.best is not None:
        words += "; " + best_words(progress.best)
    return f"<small>{words}.</small>"


def best_words(best: TuneBest) -> str:
    """The best worst case so far and its gains, to three figures."""
    beta = ", ".join(f"{b:.3g}" for b in best.beta)
    unit = OBJECTIVE_UNITS[best.objective_kind]
    return f"best so far {best.objective:.3g} {unit} with β = ({beta})"


def result_line(result: TuneResult) -> str:
    """What the search found, in words."""
    start = "infeasible" if result.start_objective is None else f"{result.start_objective:.2f} s"
    if not result.feasible:
        return f"<small>No gains met every limit on every case ({result.stopped}).</small>"
    beta = ", ".join(f"{b:.4g}" for b in result.controller.beta)
    return (
        f"<small>Worst case over {len(result.cases)} cases: **{result.objective:.2f} s** "
        f"(these settings: {start}); β = ({beta}); {result.evaluations} runs in "
        f"{result.seconds:.1f} s.</small>"
    )


def tuned_request(request: SimulationRequest, fields: dict[str, Any]) -> SimulationRequest:
    """``request`` with the tuned controller fields."""
    controller = {**request.controller.model_dump(), **fields}
    return resolve({**request.model_dump(exclude={"preset"}), "controller": controller})

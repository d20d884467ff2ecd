"""The Robustness panel of a tab: a Monte Carlo over an uncertain plant and disturbance.

The tab's current settings are the base; the true plant's masses and pole length are drawn
uniformly within ± a percentage of their values, and optionally a sinusoidal disturbance
acting over the whole run with an amplitude drawn from [0, A] N and a frequency from
[0.5, 5] rad/s. **Run** runs it as a background job with a progress bar and **Cancel**; the
panel then shows the success rate with its 95 % Wilson interval, the settling-time
quantiles and histogram, and **Replay worst case** plays the worst sample in 3D. Once the
settings change (other than by replaying the worst case) the result says it is stale.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from viser import GuiApi

from cartpole_ftc.analysis.montecarlo import MonteCarloResult, MonteCarloSpec, Summary
from cartpole_ftc.merge import deep_merge
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.jobcontrol import JobControl, unavailable_for
from cartpole_ftc.viewer.outcome import counted
from cartpole_ftc.viewer.staleness import STALE, Freshness
from cartpole_ftc.viewer.tab_state import TabState

FREQUENCIES = (0.5, 5.0)  # rad/s
HISTOGRAM_COLOUR = "#3462b2"


def stairs(summary: Summary) -> tuple[np.ndarray, np.ndarray]:
    """A histogram as a closed outline (x, y) for a line chart: up, across, down per bar."""
    if not summary.counts:
        return np.zeros(1), np.zeros(1)
    edges = np.asarray(summary.edges)
    counts = np.asarray(summary.counts, dtype=float)
    x = np.repeat(edges, 2)
    y = np.concatenate([[0.0], np.repeat(counts, 2), [0.0]])
    return x, y


class RobustnessPanel:
    """The Robustness tab of one tab's page; ``base()`` and ``play()`` as for the map."""

    def __init__(
        self,
        gui: GuiApi,
        jobs: JobService,
        tab: int,
        base: Callable[[], dict[str, Any] | None],
        play: Callable[[dict[str, Any]], None],
    ) -> None:
        self.base = base
        self.play = play
        self.result: MonteCarloResult | None = None
        self.freshness = Freshness()
        gui.add_markdown("How often do these settings work when the plant is uncertain?")
        self.samples = gui.add_number("Samples", 200, min=1, max=10_000, step=1)
        self.seed = gui.add_number("Seed", 0, min=0, max=2**31 - 1, step=1)
        self.spread = gui.add_slider("M, m, l ± [%]", min=0, max=50, step=1, initial_value=20)
        self.amplitude = gui.add_number("Disturbance up to [N]", 0.0, min=0.0, max=1e4, step=0.5)
        self.job = JobControl(
            gui, jobs, tab, "Run Monte Carlo", self.spec, self.show, what="Monte Carlo"
        )
        self.stale_note = gui.add_markdown(STALE.format(what="Monte Carlo"), visible=False)
        self.summary = gui.add_markdown("")
        self.histogram = gui.add_uplot(
            (np.zeros(1), np.zeros(1)),
            (
                {"label": "settling time (s)"},
                {"label": "runs", "stroke": HISTOGRAM_COLOUR, "fill": "rgba(52, 98, 178, 0.35)"},
            ),
            title="Settling time of the converged runs",
            scales={"x": {"time": False}},
            axes=({"label": "settling time (s)"}, {"label": "runs"}),
            height=200,
            aspect=1.6,
        )
        self.replay = gui.add_button("Replay worst case", disabled=True)
        self.replay.on_click(from_user(lambda _: self.replay_worst()))

    def spec(self) -> MonteCarloSpec:
        """The Monte Carlo the inputs describe, over the tab's current request."""
        base = self.base()
        if base is None:
            raise ValueError("the settings are invalid; fix the marked inputs first")
        self.freshness.started(base)
        share = float(self.spread.value) / 100.0
        vary: dict[str, Any] = {
            f"plant.{name}": {"dist": "uniform", "low": -share, "high": share, "relative": True}
            for name in ("cart_mass", "pole_mass", "pole_length")
        }
        amplitude = float(self.amplitude.value)
        if amplitude > 0:
            window = {"kind": "sine", "t_start": 0.0, "t_end": None}
            base = deep_merge(base, {"disturbance": window})
            vary["disturbance.amplitude"] = {"dist": "uniform", "low": 0.0, "high": amplitude}
            low, high = FREQUENCIES
            vary["disturbance.frequency"] = {"dist": "uniform", "low": low, "high": high}
        return MonteCarloSpec.model_validate(
            {
                "base": base,
                "samples": int(self.samples.value),
                "seed": int(self.seed.value),
                "vary": vary,
            }
        )

    def show(self, text: str) -> None:
        """Show a finished Monte Carlo: rate, interval, quantiles, histogram."""
        result = MonteCarloResult.model_validate_json(text)
        self.result = result
        self.freshness.finished()
        self.stale_note.visible = self.freshness.stale(self.base())
        low, high = result.success_interval
        quantiles = result.settling_time.quantiles
        settling = (
            f"Settling time: median {quantiles['p50']:.2f} s, 5–95 % "
            f"{quantiles['p5']:.2f}–{quantiles['p95']:.2f} s."
            if quantiles
            else "No run settled."
        )
        worst = result.worst_case
        self.summary.content = (
            f"**Success rate {100 * result.success_rate:.1f} %** (95 % interval "
            f"{100 * low:.1f}–{100 * high:.1f} %) of {result.samples} runs: "
            f"{counted(result.counts)}. {settling} "
            f"Worst case: sample {worst.index}, {worst.status}. "
            f"{_capitalised(result.model_note)}."
        )
        x, y = stairs(result.settling_time)
        self.histogram.data = (x, y)
        self.replay.disabled = False

    def replay_worst(self) -> None:
        """Load the worst sample's request into the controls and play it."""
        if self.result is not None:
            request = self.result.worst_case.request
            self.freshness.load(request)
            self.play(request)

    def settings_changed(self, state: TabState) -> None:
        """Say whether the result shown is still of these settings."""
        self.stale_note.visible = self.freshness.stale(state.resolved)
        self.job.offer(unavailable_for(state.system, "Monte Carlo study"))

    def close(self) -> None:
        """The tab has gone: stop its job."""
        self.job.close()


def _capitalised(sentence: str | None) -> str:
    """A sentence of the result's, begun with a capital for the summary."""
    return "" if not sentence else sentence[0].upper() + sentence[1:]

"""Named studies: the trade-offs of the method, each a sweep one call away.

Each study is a :class:`~cartpole_ftc.analysis.sweep.SweepSpec` with a sentence saying what
it shows, the theory beside it where there is one (for the decade ratio, a predicted curve
drawn with the points), and the point quantities its chart shows first. Its base can be
changed by overrides (``{"controller": {"gamma": 1}}`` turns the decade ratio's pure law
into the law as the presets ship it).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from pydantic import Field

from cartpole_ftc.analysis.decades import predicted_ratio
from cartpole_ftc.analysis.sweep import SweepAxis, SweepSpec, Theory
from cartpole_ftc.batch import Overrides, apply_overrides
from cartpole_ftc.presets import HAND_TUNED_BETA
from cartpole_ftc.results import resolve
from cartpole_ftc.schema import Strict

FROZEN_G_HAT = 1.25  # N: where scenario-2's Ĝ stops, above its 1 N disturbance


@dataclass(frozen=True)
class Study:
    """A sweep with a name, a sentence of explanation and, where there is one, its theory."""

    name: str
    title: str
    sentence: str
    base: dict[str, Any]
    axis: dict[str, Any]
    shows: tuple[str, ...]  # point quantities, as read by sweep.point_value
    theory: str | None = None
    series: dict[str, Overrides] | None = None
    predict: Callable[[float], float] | None = field(default=None, compare=False)

    def spec(self, overrides: Overrides | None = None) -> SweepSpec:
        """The study's sweep, its base changed by ``overrides`` (nested parts or field paths);
        ValidationError naming the field if they are invalid."""
        base = self.base
        if overrides:
            base = resolve(apply_overrides(resolve(self.base).model_dump(), overrides)).model_dump()
        axis = SweepAxis.model_validate(self.axis)
        theory = None
        if self.predict is not None and self.theory is not None:
            values = [self.predict(value) for value in axis.values()]
            theory = Theory(label=self.theory, metric=self.shows[0], values=values)
        return SweepSpec(base=base, axis=axis, series=self.series, study=self.name, theory=theory)


class StudyInfo(Strict):
    """A named study as ``GET /api/studies`` lists it."""

    name: str = Field(description="what to post to, as /api/studies/{name}")
    title: str = Field(description="one line for a menu")
    sentence: str = Field(description="what it shows, in words")
    theory: str | None = Field(description="the theory beside it; null where there is none")
    shows: list[str] = Field(description="the point quantities its chart shows first")
    spec: dict[str, Any] = Field(description="the sweep it runs (a job of kind sweep)")


def info(study: Study) -> StudyInfo:
    """The study as it is listed."""
    return StudyInfo(
        name=study.name,
        title=study.title,
        sentence=study.sentence,
        theory=study.theory,
        shows=list(study.shows),
        spec=study.spec().model_dump(by_alias=True, exclude_none=True),
    )


STUDIES: dict[str, Study] = {
    study.name: study
    for study in (
        Study(
            name="decade-ratio",
            title="Decade ratio against ℓ: how finite time shows in the tail",
            sentence=(
                "How much shorter each decade of the error is than the one before, against ℓ "
                "(hand-tuned gains, 120 s runs): below 1 the decades shrink (finite time), at "
                "1 they are equal (exponential). With γ = 0, the pure law, the measured ratio "
                "follows the prediction; with γ = 1, as the presets ship "
                "(controller.gamma = 1), the sign term holds the error at a floor and the "
                "decades grow (a ratio above 1)."
            ),
            theory=(
                "homogeneity: degree τ = −2/(4ℓn + 1), θ's weight q3 = (4ℓn − 3)/(4ℓn + 1), so "
                "ratio = 10^(τ/q3) = 10^(−2/(4ℓn − 3)): 0.70, 0.85, 0.94 for ℓ = 1, 2, 5"
            ),
            base={"preset": "hand-tuned", "duration": 120.0, "controller": {"gamma": 0.0}},
            axis={"path": "controller.ell", "from": 1, "to": 5, "steps": 5},
            shows=("decade_ratio",),
            predict=lambda ell: predicted_ratio(round(ell)),
        ),
        Study(
            name="floor-vs-ts",
            title="The error's floor and the chattering against the control period Ts",
            sentence=(
                "Scenario 1 (tuned gains, γ = 1) with Ts from 0.1 ms to 10 ms: the sampled loop "
                "holds its force for Ts, so the error cannot reach zero, and its floor (the RMS "
                "of x and θ over the last quarter) and the period-to-period jump of u "
                "(chatter) grow with Ts: θ's floor is 1.8e-7 rad at 0.1 ms, 3.4e-6 rad at 1 ms "
                "and 3.4e-4 rad at 10 ms, the chatter 2.5 N, 2.9 N and 12.6 N."
            ),
            base={"preset": "scenario-1", "duration": 20.0},
            axis={"path": "control_period", "from": 1e-4, "to": 1e-2, "steps": 9, "scale": "log"},
            shows=("metrics.steady_rms.theta", "metrics.steady_rms.x", "metrics.chatter"),
        ),
        Study(
            name="margin",
            title="Worst-case settling time against the size of the uncertainty",
            sentence=(
                "The worst of the 8 corners of ±5 % to ±40 % on M, m and l (the controller's "
                "model nominal), for the tuned gains of scenario 1 and the hand-tuned ones: "
                "the tuned gains, best within the ±20 % box they were tuned for, fall off a "
                "cliff just outside it, while the gentle hand-tuned gains still converge at "
                "±40 %."
            ),
            base={"preset": "scenario-1", "duration": 40.0},
            axis={"path": "mismatch", "from": 0.05, "to": 0.4, "steps": 8},
            series={"tuned": {}, "hand-tuned": {"controller": {"beta": HAND_TUNED_BETA}}},
            shows=("metrics.settling_time", "metrics.peak_force"),
        ),
        Study(
            name="rejection",
            title="Rejection against attenuation: the disturbance's amplitude against Ĝ",
            sentence=(
                "Scenario 2's sine on the cart, on from 20 s to the end, with its amplitude "
                f"from 0.1 N to 10 N, for Ĝ frozen at {FROZEN_G_HAT:g} N (γ = 0), for Ĝ "
                "adapting (γ = 1, as the preset) and for no sign term (Ĝ = 0, γ = 0): the "
                "error over the last quarter (steady RMS) and the chattering it costs."
            ),
            theory=(
                "the sign term Ĝ·sign(σ) can cancel a bounded disturbance only while Ĝ exceeds "
                "its bound: for |d| below Ĝ the error stays at the sign term's own floor "
                "(about 1e-5, whatever |d|), above it the law only attenuates the disturbance "
                "and the error grows with |d|; without the sign term it grows with |d| from "
                "the start, but below Ĝ its force chatters a thousand times less"
            ),
            base={
                "preset": "scenario-2",
                "duration": 40.0,
                "disturbance": {"t_start": 20.0, "t_end": 40.0},
            },
            axis={
                "path": "disturbance.amplitude",
                "from": 0.1,
                "to": 10.0,
                "steps": 9,
                "scale": "log",
            },
            series={
                f"Ĝ frozen at {FROZEN_G_HAT:g} N": {
                    "controller": {"gamma": 0.0, "g_hat0": FROZEN_G_HAT}
                },
                "Ĝ adapting (γ = 1)": {},
                "no sign term (Ĝ = 0)": {"controller": {"gamma": 0.0, "g_hat0": 0.0}},
            },
            shows=("metrics.steady_rms.x", "metrics.steady_rms.theta", "metrics.chatter"),
        ),
        Study(
            name="noise-vs-resolution",
            title="Noise against the pole encoder's resolution: finite time and the LQR",
            sentence=(
                "The chapter-bench (30 N, a ±0.5 m rail, the IP02's sensors and filtered "
                "velocities) with the pole's encoder from 0.1 mrad to 10 mrad a count, under "
                "the finite-time law (scenario 1's tuned gains) and the LQR baseline: the "
                "steady RMS of θ and x and the chatter of u. The LQR's θ follows the count, "
                "0.36 of one RMS (3.6e-5 rad at 0.1 mrad, 3.6e-4 rad at 1 mrad); the "
                "finite-time law's does not: the filter's lag, met by the law's gain that grows "
                "without bound near zero, keeps the pole in a limit cycle of 6.2e-3 rad RMS "
                "whatever the count, up to 1 mrad."
            ),
            base={"preset": "chapter-bench"},
            axis={
                "path": "rig.sensors.angle_resolution",
                "from": 1e-4,
                "to": 1e-2,
                "steps": 7,
                "scale": "log",
            },
            series={"finite time": {}, "LQR": {"controller": {"kind": "lqr"}}},
            shows=("metrics.steady_rms.theta", "metrics.chatter", "metrics.steady_rms.x"),
        ),
    )
}

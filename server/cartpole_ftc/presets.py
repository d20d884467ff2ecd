"""Named starting points for a run, each with a title and a description a student can read.

A preset is a partial request laid over the defaults of :mod:`cartpole_ftc.schema` (which are
the chapter's plant and initial state with the default converging gains); any field a request
gives overrides it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Preset:
    """A named partial request."""

    name: str
    title: str
    description: str
    overrides: dict[str, Any] = field(default_factory=dict)


PAPER_BETA = [13.0, 12.0, 11.0, 20.0]
# The request's default gains (schema.DEFAULT_BETA): small outer gains, a large inner one.
HAND_TUNED_BETA = [0.65, 0.23, 1.26, 97.0]
# The best worst case over scenario-1's eight ±20 % corners of M, m and l found from the
# hand-tuned gains by `cartpole-ftc tune --preset hand-tuned --budget 3000 --seed 0` when the
# tuner still ranked failing candidates by their summed excess. Ranked by how close they came,
# the same command now finds β = (1.0879, 0.2857, 4.1104, 76.649): 3.89 s in the worst corner.
TUNED_BETA = [1.0807, 0.2829, 4.0733, 73.751]

PRESETS: dict[str, Preset] = {
    preset.name: preset
    for preset in (
        Preset(
            name="scenario-1",
            title="Scenario 1: the chapter's example, no disturbance",
            description=(
                "The chapter's cart–pole (M = 2 kg, m = 1 kg, l = 0.5 m) starts at x = 1 m with "
                "the pole tilted π/3 rad (60°). The finite-time controller (adding a power "
                "integrator, ℓ = 1, adaptive Ĝ with γ = 1) uses the tuned gains "
                "β = (1.0807, 0.2829, 4.0733, 73.751), found by `cartpole-ftc tune --preset "
                "hand-tuned --budget 3000 --seed 0` in the tuner's first version (today's finds "
                "slightly different gains from it, 3.89 s in the worst corner): the best worst "
                "case over the eight ±20 % corners of M, m and l, at most 300 N and 10 m. The "
                "first force is its largest, "
                "279 N: the cart darts out to x ≈ 3.7 m within 0.6 s while the pole swings over "
                "to −0.94 rad, and max(|x|, |θ|) stays below 1e-3 from t ≈ 3.6 s (3.96 s in the "
                "worst ±20 % corner), before the LQR baseline (7.1 s). The price is force: "
                "the hand-tuned gains settle in 15.1 s with half the peak (130 N). The time "
                "per decade of the error falls from 0.84 s (1e-1 to 1e-2) to 0.25 s (1e-4 to "
                "1e-5), though not steadily (0.50 s, then 0.65 s, in between); then the sign "
                "term Ĝ·sign(σ) of the sampled loop stops the fall, below 1e-5."
            ),
            overrides={"duration": 40.0, "controller": {"beta": TUNED_BETA}},
        ),
        Preset(
            name="scenario-2",
            title="Scenario 2: the same, with a sinusoidal disturbance",
            description=(
                "Scenario 1 plus the chapter's external force d(t) = sin(2t) N on the cart for "
                "20 s ≤ t < 35 s. The continuous part of the law rejects it: max(|x|, |θ|) "
                "stays within 2.7e-5 throughout 20–40 s (within 9.4e-4 with the hand-tuned "
                "gains). The adaptive gain barely moves: Ĝ goes from 1.24707 to 1.24710 N "
                "(about 2.4e-5 N) while the disturbance acts, because σ stays tiny."
            ),
            overrides={
                "duration": 40.0,
                "controller": {"beta": TUNED_BETA},
                "disturbance": {
                    "kind": "sine",
                    "amplitude": 1.0,
                    "frequency": 2.0,
                    "phase": 0.0,
                    "t_start": 20.0,
                    "t_end": 35.0,
                },
            },
        ),
        Preset(
            name="hand-tuned",
            title="Hand-tuned gains: slow, gentle, and finite time plain to see",
            description=(
                "Scenario 1 with the gains it had before tuning, β = (0.65, 0.23, 1.26, 97) "
                "(also the request's default): small outer gains and a large inner one. The "
                "cart runs out to x ≈ 8 m within 1.5 s while the pole swings the other way, "
                "then both swing back and settle together: max(|x|, |θ|) stays below 1e-3 "
                "from t ≈ 15.1 s (16.5 s in the worst ±20 % corner), with a peak force near "
                "130 N. Its slow decades show the finite-time signature best: the time per "
                "decade of the error shrinks from 1e-2 to 1e-4 (2.8 s, then 2.1 s); then the "
                "sign term Ĝ·sign(σ) of the sampled loop slows the fall and stops it near "
                "1e-5. With γ = 0 the decades keep shrinking, to 0.7 s below 1e-7. See the "
                "convergence view."
            ),
            overrides={"duration": 40.0, "controller": {"beta": HAND_TUNED_BETA}},
        ),
        Preset(
            name="paper-gains",
            title="The chapter's printed gains β = (13, 12, 11, 20): they diverge",
            description=(
                "The gains printed with the chapter's example. Simulated as printed, the "
                "closed loop diverges at once: the first force is about 4,800 N and the pole "
                "passes θ_max at t ≈ 0.03 s. Near upright, with ℓ large, the law tends to a "
                "linear one, and the cart–pole's closed loop then has the characteristic "
                "polynomial s⁴ + β4/(Ml) s³ + (β3β4 − (M+m)g)/(Ml) s² + gβ2β3β4/(Ml) s "
                "+ gβ1β2β3β4/(Ml). For the printed gains it has the roots 11.87 ± 25.99j: "
                "unstable, so Routh–Hurwitz fails and the loop diverges even from small "
                "initial states. (The ideal chain's own test, β3(β4 − β2) > β4β1, fails too: "
                "88 < 260.)"
            ),
            overrides={"duration": 10.0, "controller": {"kind": "api", "beta": PAPER_BETA}},
        ),
        Preset(
            name="lqr-baseline",
            title="LQR baseline from the same initial state",
            description=(
                "A linear-quadratic regulator designed on the nominal model linearised about "
                "the upright position, Q = diag(1, 1, 10, 1), R = 0.01, started from the "
                "chapter's initial state. It converges exponentially, not in finite time: the "
                "error takes the same ≈ 1.9 s to fall each decade. It reaches 1e-3 before the "
                "hand-tuned gains (t ≈ 7.1 s against 15.1 s), whose decades shrink, so they "
                "win in the tail, not at the start; scenario 1's tuned gains reach it first "
                "(3.6 s) with twice the LQR's peak force. From θ0 = 1.2 rad this LQR diverges "
                "while the hand-tuned law still converges."
            ),
            overrides={"duration": 40.0, "controller": {"kind": "lqr"}},
        ),
    )
}

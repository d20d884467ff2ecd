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

PRESETS: dict[str, Preset] = {
    preset.name: preset
    for preset in (
        Preset(
            name="scenario-1",
            title="Scenario 1: the chapter's example, no disturbance",
            description=(
                "The chapter's cart–pole (M = 2 kg, m = 1 kg, l = 0.5 m) starts at x = 1 m with "
                "the pole tilted π/3 rad (60°). The finite-time controller (adding a power "
                "integrator, ℓ = 1, adaptive Ĝ with γ = 1) uses gains β = (0.65, 0.23, 1.26, 97) "
                "that do converge: small outer gains and a large inner one. The pole is caught "
                "first; the cart then swings out several metres before it returns to x = 0."
            ),
            overrides={"duration": 40.0},
        ),
        Preset(
            name="scenario-2",
            title="Scenario 2: the same, with a sinusoidal disturbance",
            description=(
                "Scenario 1 plus the chapter's external force d(t) = sin(2t) N on the cart for "
                "20 s ≤ t < 35 s. The adaptive gain Ĝ grows while the disturbance acts and "
                "the state stays within about 1e-2 of the origin, then settles again once "
                "the disturbance stops."
            ),
            overrides={
                "duration": 40.0,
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
            name="paper-gains",
            title="The chapter's printed gains β = (13, 12, 11, 20): they diverge",
            description=(
                "The gains printed with the chapter's example. Simulated as printed, the "
                "closed loop diverges within a fraction of a second: the first control is "
                "thousands of newtons and the pole falls past θ_max. Near the origin the law "
                "tends to a linear one whose characteristic polynomial is s⁴ + β4 s³ + β4β3 s² "
                "+ β4β3β2 s + β4β3β2β1; Routh–Hurwitz needs β3(β4 − β2) > β4β1, and the printed "
                "gains give 88 < 260, so they fail even from small initial states."
            ),
            overrides={"duration": 10.0, "controller": {"kind": "api", "beta": PAPER_BETA}},
        ),
        Preset(
            name="lqr-baseline",
            title="LQR baseline from the same initial state",
            description=(
                "A linear-quadratic regulator designed on the nominal model linearised about "
                "the upright position, Q = diag(1, 1, 10, 1), R = 0.01, started from the "
                "chapter's initial state. It converges only asymptotically (exponentially, not "
                "in finite time). From θ0 = π/3 it settles sooner than scenario 1 with a "
                "similar peak force; compare them, and try larger initial angles, where the "
                "linear design fails first."
            ),
            overrides={"duration": 40.0, "controller": {"kind": "lqr"}},
        ),
    )
}

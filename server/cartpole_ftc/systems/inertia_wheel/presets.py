"""The inertia-wheel pendulum's presets: partial requests with ``system: "inertia_wheel"``.

Their plant is the Block–Åström–Spong kit's (see
:mod:`~cartpole_ftc.systems.inertia_wheel.schema`). The rig's limits are chosen, not the
kit's: its motor (K_t = 27.4e-3 N·m/A, R = 12.1 Ω) gives 0.054 N·m at stall on 24 V, half
the 0.105 N·m that gravity alone pulls with at θ = 0.3 rad, so no law could catch the
pendulum there with it. The supply voltage and wheel-speed limit of the kit were not found.
"""

from __future__ import annotations

from cartpole_ftc.preset import Preset
from cartpole_ftc.systems.inertia_wheel.schema import (
    KIT_PENDULUM_INERTIA,
    KIT_WHEEL_INERTIA,
    SETTLING_ERROR,
)

# Chosen: a motor about ten times the kit's, and a wheel-speed limit of 1500 rad/s (14,300 rpm).
WHEEL_RIG = {"torque_limit": 0.5, "wheel_speed_limit": 1500.0}
# wheel-kicked's kick: 0.3 N·m on the motor's shaft for 50 ms at t = 1 s.
KICK = {"time": 1.0, "force": 0.3, "duration": 0.05}
# Placed by hand at −2.8 ± 2.86j, −3 and −3.03 (1/s), rounded to four digits: the linear limit
# (ℓ → ∞) of the law with these gains has the roots −2.80 ± 2.86j, −2.90 and −3.14 on the
# kit's model; ℓ = 2, because with ℓ = 1 the law
# trips the wheel's limit in the corner J_p + 20 %, I_w − 20 % and, without the rig,
# oscillates there without settling (its RMS wheel speed over the last quarter of a 40 s
# run about 340 rad/s), where ℓ = 2 settles.
WHEEL_BETA = [0.9868, 1.077, 11.77, 11.63]
WHEEL_ELL = 2
# The LQR's weights on (θ, θ̇, φ, φ̇), chosen to settle in every ±20 % corner of the inertias
# within the rig's limits (heavier weights on φ and φ̇ trip the wheel in the corner
# J_p + 20 %, I_w − 20 %).
WHEEL_LQR = {"kind": "lqr", "q": [1.0, 1.0, 1e-5, 1e-5], "r": 1.0}
WHEEL_START = {"theta": 0.3, "theta_dot": 0.0, "phi": 0.0, "phi_dot": 0.0}
# The controller's model: the kit as published, whatever the plant.
KIT_MODEL = {"pendulum_inertia": KIT_PENDULUM_INERTIA, "wheel_inertia": KIT_WHEEL_INERTIA}
WHEEL_CATCH = {
    "system": "inertia_wheel",
    "controller": {"kind": "api", "beta": WHEEL_BETA, "ell": WHEEL_ELL},
    "initial_state": WHEEL_START,
    "rig": WHEEL_RIG,
    "duration": 20.0,
}

WHEEL_PRESETS = (
    Preset(
        name="wheel-catch",
        title="Inertia wheel: the finite-time law catches the pendulum from 0.3 rad",
        description=(
            "The inertia-wheel (reaction-wheel) pendulum of Spong, Corke & Lozano (2001) with "
            "the Block–Åström–Spong kit's numbers (4.572e-3 kg·m² about the pivot, a 2.495e-5 "
            "kg·m² wheel, 0.3014 kg at 0.12 m), from θ0 = 0.3 rad at rest. The same "
            "recursion as the cart–pole's, on the wheel's own normal form, with β = (0.9868, "
            "1.077, 11.77, 11.63) and ℓ = 2: the first torque, 0.39 N·m, is the largest, "
            "the wheel spins up to 850 rad/s to throw the pendulum back, then returns to rest "
            f"with it; {SETTLING_ERROR} stays below 1e-3 from t ≈ 6.8 s. The rig's motor "
            "gives 0.5 N·m at most and the run trips past 1500 rad/s of the wheel: chosen "
            "limits, as the kit's motor (0.054 N·m at stall on 24 V) could not hold 0.3 rad, "
            "where gravity pulls with 0.105 N·m."
        ),
        overrides=WHEEL_CATCH,
    ),
    Preset(
        name="wheel-kicked",
        title="Inertia wheel: balanced, then kicked",
        description=(
            "The wheel-catch pendulum balanced upright at rest, kicked at t = 1 s by a torque "
            "of 0.3 N·m for 50 ms on the motor's shaft. The finite-time law (β = (0.9868, "
            "1.077, 11.77, 11.63), ℓ = 2) answers with 0.22 N·m at most, the wheel reaching "
            f"457 rad/s, and brings pendulum and wheel back to rest: {SETTLING_ERROR} "
            "stays below 1e-3 from t ≈ 7.1 s."
        ),
        overrides={
            **WHEEL_CATCH,
            "initial_state": {"theta": 0.0, "theta_dot": 0.0, "phi": 0.0, "phi_dot": 0.0},
            "kicks": [KICK],
            "duration": 15.0,
        },
    ),
    Preset(
        name="wheel-mismatch",
        title="Inertia wheel: the controller's model 20 % off the inertias",
        description=(
            "The wheel-catch run with the true pendulum's inertia 20 % above the kit's and the "
            "wheel's 20 % below, while the controller keeps the kit's: the corner of the ±20 % "
            "box where the torque most enters the chain's second equation with the wrong "
            "sign. It settles from t ≈ 5.6 s, the wheel reaching 1307 rad/s of the rig's 1500, "
            "to a floor where the wheel still wobbles (0.048 rad/s RMS over the last quarter, "
            "half the band's 0.1 rad/s); from smaller starts, as the gain check's probe "
            "finds, that wobble stays above the band. "
            "With ℓ = 2 the law settles in every corner of the box; with ℓ = 1 it trips the "
            "wheel's limit here within 0.06 s (without the rig it oscillates, never settling)."
        ),
        overrides={
            **WHEEL_CATCH,
            "plant": {
                "pendulum_inertia": 1.2 * KIT_PENDULUM_INERTIA,
                "wheel_inertia": 0.8 * KIT_WHEEL_INERTIA,
            },
            "model": KIT_MODEL,
        },
    ),
    Preset(
        name="wheel-lqr",
        title="Inertia wheel: the LQR baseline from 0.3 rad",
        description=(
            "An LQR on the kit's model linearised upright, Q = diag(1, 1, 1e-5, 1e-5) on "
            "(θ, θ̇, φ, φ̇), R = 1, from the wheel-catch start within the same rig. It asks "
            "more than the motor gives and holds the 0.5 N·m limit at first; the wheel reaches "
            "769 rad/s and the error settles below 1e-3 from t ≈ 7.8 s, after the finite-time "
            "law's 6.8 s. It settles exponentially: each decade of the error takes the same "
            "2.30 s, where the finite-time law's sign term stops below 1e-4 (γ = 1). It "
            "settles in every ±20 % corner of the inertias too."
        ),
        overrides={**WHEEL_CATCH, "controller": WHEEL_LQR},
    ),
)

"""Named starting points for a run, each with a title and a description a student can read.

A preset is a partial request laid over the defaults of :mod:`cartpole_ftc.schema` (which are
the chapter's plant and initial state with the default converging gains); any field a request
gives overrides it.
"""

from __future__ import annotations

import math

from cartpole_ftc.preset import Preset
from cartpole_ftc.systems.inertia_wheel.presets import WHEEL_PRESETS

PAPER_BETA = [13.0, 12.0, 11.0, 20.0]
# The request's default gains (schema.DEFAULT_BETA): small outer gains, a large inner one.
HAND_TUNED_BETA = [0.65, 0.23, 1.26, 97.0]
# The best worst case over scenario-1's eight ±20 % corners of M, m and l found from the
# hand-tuned gains by `cartpole-ftc tune --preset hand-tuned --budget 3000 --seed 0` when the
# tuner still ranked failing candidates by their summed excess. Ranked by how close they came,
# the same command now finds β = (1.0879, 0.2857, 4.1104, 76.649): 3.89 s in the worst corner.
TUNED_BETA = [1.0807, 0.2829, 4.0733, 73.751]

# Quanser's IP02 linear servo with its extra weight and the long pole, from Quanser's public
# lab files config_ip02.m, config_sp.m and setup_ip02_sip.m. The motor's rotor, reflected
# to the cart through the gearbox and pinion, adds K_g²·J_m/r² = 3.71² · 3.9e-7 kg·m² /
# (6.35 mm)² ≈ 0.133 kg to the cart's 0.94 kg, as Quanser's own model (its Jeq) does.
IP02_PLANT = {
    "cart_mass": 1.0731,  # kg: 0.57 cart + 0.37 weight + 0.133 rotor
    "pole_mass": 0.230,  # kg, the long pole
    "pole_length": 0.3302,  # m, pivot to its centre of mass
    "pole_inertia": 7.88e-3,  # kg·m² about its centre, m·L²/12 with L = 0.6413 m
    "cart_friction": 5.4,  # N·s/m, Beq with the weight
    "pivot_friction": 0.0024,  # N·m·s/rad
}
IP02_SENSORS = {
    "cart_resolution": 22.75e-6,  # m per count
    "angle_resolution": 2 * math.pi / 4096,  # rad per count, 1.53 mrad
    "velocity": {"kind": "filtered_difference", "cutoff": 10.0, "damping": 0.9},
}
IP02_RIG = {
    "track": {"half_length": 0.35},  # m, the swing-up lab's watchdog on the 0.814 m rail
    "angle_limit": math.radians(20),  # the balance lab's pole watchdog
    # F = η_g K_g K_t (V r − K_g K_m ẋ)/(R_m r²): 1.72 N per volt at stall, 7.7 N·s/m back-EMF
    "actuator": {
        "kind": "dc_motor",
        "voltage_limit": 10.0,
        "force_per_volt": 1.72,
        "back_emf": 7.7,
    },
    "sensors": IP02_SENSORS,
}
IP02_START = {"x": 0.0, "x_dot": 0.0, "theta": 0.1, "theta_dot": 0.0}
# About three counts of the pole's encoder: the least band both controllers settle in.
BENCH_TOLERANCE = 5e-3
# Found by a seeded CMA-ES search over log β (seed 0, step 1, 12 a generation, 1,212
# candidates) from TUNED_BETA with the rig in the loop: the least worst settling time (within
# BENCH_TOLERANCE) of 20 s runs from (x0, θ0) = (0, ±0.1), (0.1, 0.05) and (−0.1, 0.08).
IP02_BETA = [1.4097, 0.3607, 4.5144, 25.734]
# The LQR's weights, found by the same search over log Q from diag(100, 100, 1000, 100)
# (R fixed at 1 N⁻²).
IP02_LQR = {"kind": "lqr", "q": [8930.0, 37.9, 319.0, 31.4], "r": 1.0}
# The assignment a teacher hands out with the rig: balance it from θ0 = 0.1 rad within 2 s,
# the motor at its limit in less than 10 % of the periods, the cart within ±0.3 m (short of
# the track's ±0.35 m stops). Both ip02 presets pass it; scenario-1's gains do not.
IP02_GOALS = ["settling_time<2", "saturation<0.1", "max_cart_excursion<=0.3"]
IP02 = {
    "goals": IP02_GOALS,
    "plant": IP02_PLANT,
    "rig": IP02_RIG,
    "initial_state": IP02_START,
    "control_period": 0.002,  # 500 Hz, as SimuRLacra runs the real rig
    "duration": 40.0,
    "settling_tolerance": BENCH_TOLERANCE,
}
CHAPTER_BENCH_RIG = {
    "track": {"half_length": 0.5},
    "actuator": {"kind": "force", "limit": 30.0},
    "sensors": IP02_SENSORS,
}

# The swing-up lab's bench: the IP02 rig without the balance lab's 20° watchdog (the pole
# must pass through every angle), its track's ±0.35 m stops still on.
IP02_SWING_RIG = {key: value for key, value in IP02_RIG.items() if key != "angle_limit"}
# At rest hanging the smooth swing law asks nothing (θ̇ = 0), so the pole starts one count of
# its encoder off π: a nudge of less than half a count is never seen (the encoder reads π).
ONE_COUNT_OFF = math.pi - 2 * math.pi / 4096  # rad
HANGING = {"x": 0.0, "x_dot": 0.0, "theta": ONE_COUNT_OFF, "theta_dot": 0.0}
# The swing law of the IP02 rig, chosen so that every ±20 % corner of M, m and l swings up and
# is caught inside the track. The law reads the pole's energy with the controller's model, and
# over those corners the true m g l/J_p runs from −14 % to +17 % of the model's: a fixed target
# (0.1 J here before) left the stiffer poles short of upright for good (never caught on 3 of
# the 4 heavier-pole corners) and threw the softer ones over the top too fast to hold on the
# ±0.35 m track. So the target starts 0.25 J below upright, short on every corner, and climbs
# by 0.06 J at each turn short of the catch until the pole reaches it, arriving slowly
# whatever the corner. A gentle pump (k_E = 5) keeps the cart from
# arriving at the catch in full flight; the weak damper (k_v = 2) leaves it pumping a heavy
# long pole past the horizontal. Bounded at 6 m/s² (the motor gives the cart at most
# ≈ 15 m/s² at stall, less moving).
IP02_SWING = {
    "energy_gain": 5.0,
    "energy_margin": -0.25,
    "energy_step": 0.06,
    "accel_limit": 6.0,
    "cart_gain": 6.0,
    "cart_damping": 2.0,
}
# The catch's gains, found by `cartpole-ftc tune --preset ip02-swing-up --budget 3000 --seed 0
# --set controller.catch.beta=[1.4097,0.3607,4.5144,25.734]`, from the ip02 preset's IP02_BETA
# (which catches on every corner but brakes past the motor's
# 17.2 N stall force on four of them): the least worst settling time over the eight corners,
# every one caught and settled inside the track below 17.2 N.
IP02_SWING_BETA = [1.97543, 0.187511, 5.60431, 14.0806]
IP02_SWING_UP = {
    "plant": IP02_PLANT,
    "rig": IP02_SWING_RIG,
    "initial_state": HANGING,
    "control_period": 0.002,
    "duration": 30.0,
    "settling_tolerance": BENCH_TOLERANCE,
}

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
                "20 s ≤ t < 35 s. The law attenuates it; it does not reject it: a 2 rad/s "
                "response persists while it acts, max(|x|, |θ|) reaching 1.8e-5 in 30–35 s "
                "against 4.7e-6 in 15–20 s before it (the cart's motion at 2 rad/s: 1.1e-5 m "
                "against 1.0e-7 m). Most of the attenuation is the sign term's: Ĝ is already "
                "1.25 N when the disturbance starts, above its 1 N, and barely moves while it "
                "acts, from 1.24707 to 1.24710 N (about 2.4e-5 N), because σ stays tiny. With "
                "the sign term off (γ = 0, Ĝ = 0) the error in 30–35 s is 11 times larger; with "
                "Ĝ frozen at its value (γ = 0, g_hat0 = 1.24707 N) it is the preset's, within "
                "2 %. With "
                "the hand-tuned gains the state stays within 9.4e-4 throughout 20–40 s."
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
                "hand-tuned gains (t ≈ 7.1 s against 15.1 s), and their shrinking decades never "
                "catch up: even with the sign term off (γ = 0) it is ahead at every level down "
                "to 1e-8 (16.9 s against 21.2 s), and with γ = 1, as the presets ship, the "
                "finite-time law never stays below 1e-6. Scenario 1's tuned gains reach 1e-3 "
                "first (3.6 s) with twice the LQR's peak force. From θ0 = 1.2 rad this LQR "
                "diverges while the hand-tuned law still converges."
            ),
            overrides={"duration": 40.0, "controller": {"kind": "lqr"}},
        ),
        Preset(
            name="ip02",
            title="Quanser IP02 bench: the finite-time law on a real rig",
            description=(
                "Quanser's IP02 cart with its extra weight and the long pole, with the numbers "
                "of Quanser's public lab files (config_ip02.m, config_sp.m, setup_ip02_sip.m): "
                "the cart's 0.94 kg plus the motor's rotor reflected through gearbox and pinion, "
                "K_g²·J_m/r² ≈ 0.133 kg, as Quanser's own model counts it (M = 1.0731 kg); a "
                "0.230 kg pole, its centre 0.3302 m from the pivot, J = 7.88e-3 kg·m² about it "
                "(the normal form still assumes a point mass: J is an uncertainty the law must "
                "absorb); viscous friction of 5.4 N·s/m on the cart and 0.0024 N·m·s/rad at the "
                "pivot. A DC motor (10 V, 1.72 N/V at stall, so at most 17.2 N, and 7.7 N·s/m of "
                "back-EMF) drives the cart on a ±0.35 m track; a watchdog trips the run at 20°; "
                "encoders count 22.75 µm and 2π/4096 rad (1.53 mrad); the velocities are a "
                "filtered difference (10 Hz, ζ = 0.9) and the loop runs at 500 Hz. From θ0 = "
                "0.1 rad the finite-time law, with gains found for this rig, β = (1.4097, 0.3607, "
                "4.5144, 25.734) (a seeded CMA-ES search with the rig in the loop, seed 0: the "
                "least worst settling time over four starts near upright), settles within 5e-3 "
                "(about three counts of the pole's encoder) at t ≈ 1.21 s without tripping, "
                "reaching the motor's 17.2 N. Against the LQR tuned by the same search "
                "(ip02-lqr) it loses on every count but one: the LQR settles first (0.98 s) "
                "with less force (15.6 N) and never at the motor's limit (this law: 0.1 % of the "
                "periods "
                "at 10 V); over the last quarter this law's force jumps 0.64 N RMS from one "
                "period to the next against the LQR's 0.10 N, and the pole's RMS angle is "
                "1.36 mrad, about one count, against 0.63 mrad (the cart's 0.63 mm against 0.36 "
                "mm). Its fractional powers have a gain that grows without bound near zero, so "
                "they amplify the encoders' counts where the LQR's constant gain does not. "
                "Neither keeps the error below 1e-3: the encoders set that floor, and the time "
                "per decade tells nothing below it. The one count it wins is the track: of 25 "
                "starts, x0 in {−0.2, −0.1, 0, 0.1, 0.2} m by θ0 in {−0.2, −0.1, 0.05, 0.1, "
                "0.2} rad, it trips from 2, the LQR from 6, and both settle from all the others. "
                "The preset carries a teacher's assignment (its goals, judged after every run): "
                "balance the pole within 2 s, the motor at its limit in less than 10 % of the "
                "periods, the cart within ±0.3 m. These gains pass it (0.1 %, 0.093 m); "
                "scenario-1's gains fail it, at the limit in 57.6 % of the periods and settled "
                "only at 39.99 s."
            ),
            overrides={**IP02, "controller": {"kind": "api", "beta": IP02_BETA}},
        ),
        Preset(
            name="ip02-lqr",
            title="Quanser IP02 bench under LQR: the side-by-side",
            description=(
                "The IP02 bench of the ip02 preset (its numbers and their source are told there) "
                "under the LQR baseline, designed on the point-mass model linearised about "
                "upright (so it too ignores J, the friction and the motor), with weights found "
                "by the same seeded search as ip02's gains: Q = diag(8930, 37.9, 319, 31.4), "
                "R = 1. From θ0 = 0.1 rad it settles within 5e-3 at t ≈ 0.98 s with at most "
                "15.6 N, never at the motor's limit; over the last quarter its force jumps 0.10 N "
                "RMS from one period to the next and the pole's RMS angle is 0.63 mrad, less "
                "than half a count. It settles within 3e-3 (two counts) at 1.02 s, where the "
                "finite-time law leaves that band until t ≈ 38.2 s. With the lqr-baseline's own "
                "weights, Q = diag(1, 1, 10, 1) and R = 0.01, it is slower (4.53 s) and gentler "
                "(9.3 N)."
            ),
            overrides={**IP02, "controller": IP02_LQR},
        ),
        Preset(
            name="chapter-bench",
            title="The chapter's cart–pole on a bench: a short rail, 30 N, real sensors",
            description=(
                "The chapter's cart–pole (M = 2 kg, m = 1 kg, l = 0.5 m, no friction) on a "
                "bench: a ±0.5 m rail, a 30 N force limit and the IP02's sensors (encoders of "
                "22.75 µm and 1.53 mrad, velocities by a 10 Hz filtered difference), started "
                "near upright, θ0 = 0.1 rad (the chapter's x0 = 1 m is off this rail). "
                "Scenario 1's tuned gains, which settle here in 1.74 s on the ideal bench "
                "(asking 52 N), never settle within 5e-3: the filter's lag, met by the law's "
                "unbounded gain near zero, keeps the pole in a limit cycle of 6.13 mrad RMS "
                "(four counts) and the cart of 3.1 mm, the force jumping 1.75 N RMS from one "
                "period to the next and at its 30 N limit in 5.5 % of the periods. With exact "
                "velocities (rig.sensors.velocity.kind = exact) the same gains settle at 1.78 s; "
                "the LQR baseline (controller.kind = lqr) settles at 4.74 s with 13.2 N and "
                "0.56 mrad RMS."
            ),
            overrides={
                "rig": CHAPTER_BENCH_RIG,
                "initial_state": IP02_START,
                "duration": 40.0,
                "settling_tolerance": BENCH_TOLERANCE,
                "controller": {"beta": TUNED_BETA},
            },
        ),
        Preset(
            name="ip02-swing-up",
            title="Quanser IP02: swing up from hanging, catch with the finite-time law",
            description=(
                "The IP02 bench of the ip02 preset (its numbers and their source are told "
                "there) without the balance lab's 20° watchdog, the pole hanging at rest one "
                "encoder count (1.53 mrad) off π: the smooth swing law asks nothing of a pole "
                "at rest, and a smaller nudge the encoder would not see. An energy-shaping law "
                "after Åström and Furuta, a = sat₆(5·(E − E_0)·θ̇ cos θ) − 6x − 2ẋ in m/s², "
                "pumps the pole's energy (J = 7.88e-3 kg·m² counted) toward E_0 while a "
                "centring spring and damper keep the cart on the ±0.35 m track. E_0 starts "
                "0.25 J below upright and climbs 0.06 J each time the pole turns back short of "
                "the catch: the law reads E through the nominal model, and a fixed target that "
                "brings a stiffer pole up throws a softer one over the top too fast to hold on "
                "the track. Once |θ| (wrapped) falls below 0.35 rad the finite-time law takes "
                "over with gains tuned for catching over the ±20 % corners of M, m and l, "
                "β = (1.975, 0.1875, 5.604, 14.08) (`cartpole-ftc tune --preset ip02-swing-up "
                "--budget 3000 --seed 0` from the ip02 preset's gains in its catch), and gives "
                "the pole back to the "
                "swing past 0.6 rad. It swings up and catches at t ≈ 9.71 s, once, and settles "
                "within 5e-3 at t ≈ 13.38 s, the cart within 0.25 m, the force at most 16.1 N "
                "and at the 10 V limit in 0.25 % of the periods; every corner is caught by "
                "t ≈ 11.6 s and settles by t ≈ 15.7 s."
            ),
            overrides={
                **IP02_SWING_UP,
                "controller": {
                    "kind": "swingup",
                    "swing": IP02_SWING,
                    "catch": {"kind": "api", "beta": IP02_SWING_BETA},
                },
            },
        ),
        Preset(
            name="ip02-swing-up-lqr",
            title="Quanser IP02: swing up from hanging, catch with LQR",
            description=(
                "The swing-up of ip02-swing-up, the same swing law and the same switch, caught "
                "by the LQR of ip02-lqr (Q = diag(8930, 37.9, 319, 31.4), R = 1). The swing is "
                "the same, so it catches at the same t ≈ 9.71 s; the LQR settles within 5e-3 "
                "at t ≈ 11.04 s, 1.33 s after the catch against the finite-time law's 3.67 s, "
                "with at most 16.1 N (the swing's) and at the motor's limit in 0.67 % of the "
                "periods."
            ),
            overrides={
                **IP02_SWING_UP,
                "controller": {
                    "kind": "swingup",
                    "swing": IP02_SWING,
                    "catch": {**IP02_LQR, "kind": "lqr"},
                },
            },
        ),
        Preset(
            name="chapter-swing-up",
            title="The chapter's cart–pole swung up on the chapter-bench rail",
            description=(
                "The chapter's cart–pole (M = 2 kg, m = 1 kg, l = 0.5 m) on the rail of "
                "chapter-bench (±0.5 m, 30 N, the IP02's sensors), hanging at rest one encoder "
                "count off π. The swing law's defaults, a = sat₅(5·(E − 0.1 J)·θ̇ cos θ) − 6x − "
                "4ẋ in m/s², swing it up and catch it at t ≈ 3.2 s with scenario 1's tuned "
                "gains, the cart within 0.37 m. As on chapter-bench, the finite-time law then "
                "holds the pole in a limit cycle (5.8 mrad RMS over the last quarter) and never "
                "settles within 5e-3, its force at the 30 N limit in 3.9 % of the periods; "
                "caught by the LQR baseline instead (controller.catch.kind = lqr) it settles "
                "at t ≈ 8.08 s."
            ),
            overrides={
                "rig": CHAPTER_BENCH_RIG,
                "initial_state": HANGING,
                "duration": 30.0,
                "settling_tolerance": BENCH_TOLERANCE,
                "controller": {"kind": "swingup", "catch": {"kind": "api", "beta": TUNED_BETA}},
            },
        ),
    )
}
PRESETS.update((preset.name, preset) for preset in WHEEL_PRESETS)
# The cart–pole's presets (the inertia wheel's are WHEEL_PRESETS).
CARTPOLE_PRESETS: dict[str, Preset] = {
    name: preset for name, preset in PRESETS.items() if preset.system == "cartpole"
}

"""The gain check: is a gain set β any good, before it is run? Three answers, three strengths.

(a) **The ideal chain's Routh–Hurwitz test.** With ℓ → ∞ every exponent q_m of (8.26) tends
    to 1 and, with Ĝ = 0, the law (8.27), (8.64) on the ideal chain ż_i = z_{i+1}, ż_4 = v
    is linear, with characteristic polynomial

        s⁴ + β4 s³ + β4β3 s² + β4β3β2 s + β4β3β2β1.

    Its Hurwitz determinants are positive iff β4 > β2 and β3(β4 − β2) > β4β1. The cart–pole
    is not the ideal chain, so passing this test proves little about the cart–pole.

(b) **The cart–pole's linear limit.** The same linear law (u = sign(b4)·v = −v near upright)
    on the cart–pole linearised at the set-point. In the coordinates (8.73) with the model's
    l̂, near upright z1 ≈ x + l̂θ, z2 ≈ ẋ + l̂θ̇, z3 = θ, z4 = θ̇, so the law is

        u = k1 e1 + k2 z2 + k3 z3 + k4 z4 = A(s)·(x − x_ref) + B(s)·θ,
        A = k1 + k2 s,   B = (k1 l̂ + k3) + (k2 l̂ + k4) s,

    with k4 = β4, k3 = β3β4, k2 = β2β3β4, k1 = β1β2β3β4. The true plant (M, m, l, g) has a
    pole of inertia J about its centre (I = m l² + J about the pivot), viscous friction b on
    the cart (N·s/m; a Coulomb friction F_c, smoothed as F_c·tanh(ẋ/v_s), adds its slope
    F_c/v_s at ẋ = 0) and c at the pivot (N·m·s/rad). Linearised at upright, the Lagrange
    equations of :mod:`~cartpole_ftc.plant` are

        (M+m) ẍ + m l θ̈ + b ẋ = u        m l ẍ + I θ̈ + c θ̇ − m g l θ = 0,

    and the closed loop's characteristic polynomial is their determinant under the law,

        D·P(s) = [(M+m)s² + b s − A(s)]·[I s² + c s − m g l] − m l s²·[m l s² − B(s)],
        D = (M+m) I − m² l² = M m l² + (M+m) J,

    which expands to

        P(s) = s⁴ + [(b − k2) I + (M+m) c + m l (k4 + l̂ k2)]/D · s³
                  + [(b − k2) c − k1 I − (M+m) m g l + m l (k3 + l̂ k1)]/D · s²
                  + [(k2 − b) m g l − k1 c]/D · s  +  k1 m g l/D.

    Without J and friction, with a = 1/(M l), it is

        s⁴ + a(k4 − (l − l̂)k2) s³ + a(k3 − (l − l̂)k1 − (M+m)g) s² + g a k2 s + g a k1,

    and with the model equal to the plant (l̂ = l) method.md's polynomial. (In the
    z-coordinates, ż2 = a_z·z3 + (l − l̂)/(M l)·u near upright, with a_z = g(l̂(M+m) − l m)/(M l),
    which is g only when l̂ = l; its departure from g cancels in P(s).) The cart's
    friction works against the law's velocity gain: from b = k2 on (with c = 0) the s
    coefficient is no longer positive, and the loop cannot be stable. A DC motor
    (rig.actuator ``dc_motor``) adds its back-EMF damping k_e·ẋ, but its amplifier asks
    V = (F + k_e·ẋ_m)/k_f with the *measured* velocity ẋ_m, so the cart gets
    F + k_e(ẋ_m − ẋ): the law's force plus k_e times the velocity estimate's error. Here, as
    in continuous time with exact states, ẋ_m = ẋ: the back-EMF cancels and the loop sees
    the law's force and the friction alone. (Estimated velocities lag, and their lag enters
    both the law and that remainder: the probe's real loop has them, this polynomial does
    not.)

    The law uses only l̂ and sign(b4), never the model's masses, so the *nominal* loop is this
    with the model's (M̂, m̂, l̂) as a point-mass plant without friction, and the *true plant's*
    loop is this with the plant's own, its inertia and friction included. Every root is
    checked against a numerical Jacobian of the closed-loop vector field built from the one
    copy of the physics (:mod:`~cartpole_ftc.plant`, :mod:`~cartpole_ftc.normal_form`,
    :mod:`~cartpole_ftc.controllers.api`, the rig's :mod:`~cartpole_ftc.rig.actuator`). It is
    a guide for large ℓ: for finite ℓ the law is not linear near the origin and may behave
    otherwise either way.

(c) **A nonlinear probe.** The actual sampled-data loop at the requested ℓ, γ, Ĝ(0), Ts and
    duration, without disturbance, from the set-point perturbed by 0.01 (SI units) in each
    state in turn: did each run settle? This is evidence for these exact settings near the
    set-point, not a proof for larger initial states.

Units: eigenvalues in 1/s, time constants in s, dampings dimensionless.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Literal, NamedTuple

import numpy as np
from pydantic import Field, ValidationError
from scipy.optimize import linear_sum_assignment

import cartpole_ftc
from cartpole_ftc.controllers.api import (
    LINEAR_Q,
    LINEAR_S,
    chain_gains,
    force,
    gain_roots,
    virtual_law,
)
from cartpole_ftc.executors import Executor
from cartpole_ftc.normal_form import to_normal_form
from cartpole_ftc.plant import COULOMB_VELOCITY, accelerations, pole_input_gain
from cartpole_ftc.rig.actuator import IDEAL, NO_PARAMS, command, drive
from cartpole_ftc.rig.loop import actuator_arrays
from cartpole_ftc.schema import InitialState, SimulationRequest, Strict, field_error
from cartpole_ftc.simulator import plant_parameters
from cartpole_ftc.systems.inertia_wheel import linear_limit as wheel_limit
from cartpole_ftc.systems.inertia_wheel.loop import model_parameters
from cartpole_ftc.systems.inertia_wheel.loop import plant_parameters as wheel_parameters
from cartpole_ftc.systems.inertia_wheel.schema import WheelInitialState
from cartpole_ftc.systems.registry import SYSTEMS, run, system_of

PROBE_STEP = 0.01  # m, m/s, rad, rad/s: the probe's perturbation of each state in turn
JACOBIAN_STEP = 1e-6  # central differences; the field is smooth at the set-point

Eigenvalue = tuple[float, float]
Actuator = tuple[int, np.ndarray]  # (kind, params) of cartpole_ftc.rig.actuator
IDEAL_ACTUATOR: Actuator = (IDEAL, NO_PARAMS)


class LoopPlant(NamedTuple):
    """The plant a linear limit acts on: M, m in kg, l in m, g in m/s², the pole's J about its
    centre in kg·m², the cart's viscous friction b in N·s/m and Coulomb friction F_c in N, the
    pivot's friction c in N·m·s/rad (all 0: the chapter's point mass without friction)."""

    M: float
    m: float
    l: float
    g: float
    J: float = 0.0
    b: float = 0.0
    F_c: float = 0.0
    c: float = 0.0

    @property
    def cart_damping(self) -> float:
        """The cart's friction's slope at ẋ = 0, N·s/m: b + F_c/v_s."""
        return self.b + self.F_c / COULOMB_VELOCITY


class Condition(Strict):
    """One Routh–Hurwitz condition ``left > right`` with its values."""

    condition: str = Field(description="the inequality, in the gains")
    left: float = Field(description="the left side's value, in the gains' units")
    right: float = Field(description="the right side's value, in the gains' units")
    holds: bool = Field(description="left > right")


class IdealChain(Strict):
    """(a) The ideal chain's linear limit and its Routh–Hurwitz conditions."""

    coefficients: list[float] = Field(description="of s⁴, s³, s², s, 1")
    conditions: list[Condition] = Field(description="the Routh–Hurwitz conditions, in order")
    stable: bool = Field(description="every condition holds")
    meaning: str = Field(description="what this part says, in words")


class Mode(Strict):
    """An eigenvalue λ of a linear loop, as a time constant and a damping."""

    eigenvalue: Eigenvalue = Field(description="[Re λ, Im λ], 1/s")
    time_constant: float = Field(
        description="1/|Re λ|, s: the time to shrink (or, unstable, grow) by a factor e"
    )
    damping: float = Field(description="ζ = −Re λ / |λ|; negative when unstable")


class LinearLimit(Strict):
    """(b) The cart–pole's linear limit (ℓ → ∞, Ĝ = 0) at the set-point, for one plant."""

    plant: Literal["nominal model", "true plant"] = Field(
        description="which parameters the linearised loop uses"
    )
    coefficients: list[float] = Field(description="of s⁴, s³, s², s, 1 (closed form), 1/s^k")
    eigenvalues: list[Eigenvalue] = Field(description="roots of the closed form, [re, im], 1/s")
    jacobian_eigenvalues: list[Eigenvalue] = Field(
        description="eigenvalues of a finite-difference Jacobian of the closed loop, [re, im]"
    )
    jacobian_deviation: float = Field(
        description="largest |λ_closed form − λ_Jacobian| / max(1, |λ|) over the roots"
    )
    stable: bool = Field(description="every eigenvalue has Re λ < 0")
    slowest_mode: Mode = Field(description="the eigenvalue with the largest real part")
    meaning: str = Field(description="what this part says, in words")


class ProbeRun(Strict):
    """One run of the probe."""

    initial_state: InitialState | WheelInitialState = Field(
        description="where the run started (m, m/s, rad, rad/s; the inertia wheel's rad, rad/s)"
    )
    status: str = Field(description="converged, completed or diverged")
    reason: str | None = Field(description="why it diverged, in words; null otherwise")
    settling_time: float | None = Field(description="s; null if it never settled")


class Probe(Strict):
    """(c) Short runs of the real loop from small perturbations of the set-point."""

    ell: int = Field(description="the ℓ of the probed law")
    perturbation: float = Field(description="added to one state per run, SI units")
    duration: float = Field(description="of each run, s")
    runs: list[ProbeRun] = Field(description="one run per perturbed state")
    converged: bool = Field(description="every run settled")
    meaning: str = Field(description="what this part says, in words")


class GainCheck(Strict):
    """The gain check of one request."""

    ideal_chain: IdealChain = Field(description="(a) the ideal chain's Routh–Hurwitz test")
    linear_limit: LinearLimit = Field(description="the nominal model's closed loop")
    true_plant_linear_limit: LinearLimit | None = Field(
        description="the true plant under the same law; null when the model equals the plant"
    )
    probe: Probe = Field(description="(c) short runs of the real loop near the set-point")
    verdict: str = Field(description="the linear limit in one line")
    version: str = Field(description="version of cartpole-ftc that computed this")


def check(request: SimulationRequest, executor: Executor | None = None) -> GainCheck:
    """The gain check (a)–(c) of an ``api`` request; the probe's runs go through
    ``executor`` if one is given, else run on the calling thread."""
    require_api(request)
    beta = request.controller.beta
    nominal = linear_limit(request, "nominal model")
    true = linear_limit(request, "true plant") if plant_differs(request) else None
    return GainCheck(
        ideal_chain=ideal_chain(beta, request.system),
        linear_limit=nominal,
        true_plant_linear_limit=true,
        probe=probe(request, executor),
        verdict=verdict(nominal, true),
        version=cartpole_ftc.__version__,
    )


def require_api(request: SimulationRequest) -> None:
    """Raise ValidationError unless the request's controller is the chapter's law."""
    if request.controller.kind != "api":
        error = field_error(
            ("controller", "kind"),
            "not_api",
            f"the gain check analyses the api law's gains β; this request's controller is "
            f"{request.controller.kind!r}",
            request.controller.kind,
        )
        raise ValidationError.from_exception_data("SimulationRequest", [error])


# (a) ---------------------------------------------------------------------------------------


def ideal_chain(beta: Sequence[float], system: str = "cartpole") -> IdealChain:
    """Routh–Hurwitz of s⁴ + β4 s³ + β4β3 s² + β4β3β2 s + β4β3β2β1, with values."""
    b1, b2, b3, b4 = beta
    coefficients = [1.0, b4, b4 * b3, b4 * b3 * b2, b4 * b3 * b2 * b1]
    conditions = [
        _condition("min(β1, β2, β3, β4) > 0", min(beta), 0.0),
        _condition("β4 > β2", b4, b2),
        _condition("β3(β4 − β2) > β4β1", b3 * (b4 - b2), b4 * b1),
    ]
    stable = all(c.holds for c in conditions)
    return IdealChain(
        coefficients=coefficients,
        conditions=conditions,
        stable=stable,
        meaning=(
            "The law's linear limit (ℓ → ∞, Ĝ = 0) on the ideal chain ż1 = z2, …, ż4 = v is "
            + ("stable" if stable else "unstable")
            + f". The {SYSTEMS[system].TITLE} is not the ideal chain "
            f"({SYSTEMS[system].CHAIN_COUPLING}), "
            "so this test alone says little: see the linear limit below."
        ),
    )


def _condition(text: str, left: float, right: float) -> Condition:
    return Condition(condition=text, left=left, right=right, holds=left > right)


# (b) ---------------------------------------------------------------------------------------


def plant_differs(request: SimulationRequest) -> bool:
    """Whether the true plant's loop differs from the model's: in M, m or l, or by a pole
    inertia or friction the model does not have."""
    return loop_plant(request, "true plant") != loop_plant(request, "nominal model")


def loop_plant(request: SimulationRequest, which: str) -> LoopPlant | tuple[float, ...]:
    """The plant the law acts on: the model's (a point mass without friction), or the true
    plant's with its inertia and friction; an inertia wheel's (J_p, I_w, m̄, g)."""
    if request.system == "inertia_wheel":
        if which == "nominal model":
            return model_parameters(request)
        return tuple(float(value) for value in wheel_parameters(request.plant))
    model, plant = request.nominal, request.plant
    if which == "nominal model":
        return LoopPlant(model.cart_mass, model.pole_mass, model.pole_length, plant.gravity)
    return LoopPlant(*(float(value) for value in plant_parameters(plant)))


def loop_actuator(request: SimulationRequest, which: str) -> Actuator:
    """What stands between the law and the cart: the rig's actuator for the true plant,
    none for the model."""
    if which == "nominal model" or request.rig is None:
        return IDEAL_ACTUATOR
    return actuator_arrays(request.rig.actuator)


def characteristic_polynomial(
    beta: Sequence[float], plant: Sequence[float], l_hat: float
) -> np.ndarray:
    """Coefficients of s⁴ … s⁰ of the cart–pole's linear limit (closed form, see the module
    docstring), 1/s^k; ``plant`` is a :class:`LoopPlant` or its leading fields (M, m, l, g),
    ``l_hat`` the law's l̂ in m."""
    k1, k2, k3, k4 = chain_gains(beta)
    M, m, l, g, J, _, _, c = p = LoopPlant(*plant)
    b = p.cart_damping
    inertia = m * l * l + J  # about the pivot
    gravity = m * g * l
    d = M * m * l * l + (M + m) * J
    return np.array(
        [
            1.0,
            ((b - k2) * inertia + (M + m) * c + m * l * (k4 + l_hat * k2)) / d,
            ((b - k2) * c - k1 * inertia - (M + m) * gravity + m * l * (k3 + l_hat * k1)) / d,
            ((k2 - b) * gravity - k1 * c) / d,
            k1 * gravity / d,
        ]
    )


def closed_loop_rates(
    state: np.ndarray,
    beta: Sequence[float],
    plant: Sequence[float],
    l_hat: float,
    x_ref: float,
    actuator: Actuator = IDEAL_ACTUATOR,
) -> np.ndarray:
    """ṡ = (ẋ, ẍ, θ̇, θ̈) of the plant (8.72) with its inertia and friction under the law's
    linear limit (ℓ → ∞, Ĝ = 0) through ``actuator`` (its amplifier measuring the true ẋ),
    evaluated with the core's own functions."""
    M, m, l, g, J, b, F_c, c = LoopPlant(*plant)
    z = np.array(to_normal_form(state[0], state[1], state[2], state[3], l_hat))
    roots = gain_roots(np.asarray(beta, dtype=float), LINEAR_Q)
    v, _ = virtual_law(z, x_ref, beta[3], roots, LINEAR_Q, LINEAR_S, 0.0)
    u = force(v, pole_input_gain(state[2], M, m, l_hat))
    held, _ = command(u, state[1], *actuator)
    pushed, damping = drive(held, *actuator)
    cart = pushed - damping * state[1]
    x_ddot, theta_ddot = accelerations(state[2], state[3], cart, M, m, l, g, state[1], J, b, F_c, c)
    return np.array([state[1], x_ddot, state[3], theta_ddot])


def jacobian(
    beta: Sequence[float],
    plant: Sequence[float],
    l_hat: float,
    x_ref: float,
    actuator: Actuator = IDEAL_ACTUATOR,
) -> np.ndarray:
    """∂ṡ/∂s at the set-point (x_ref, 0, 0, 0) by central differences, 4×4 in SI units."""
    steps = JACOBIAN_STEP * np.array([max(1.0, abs(x_ref)), 1.0, 1.0, 1.0])
    return central_jacobian(
        lambda s: closed_loop_rates(s, beta, plant, l_hat, x_ref, actuator),
        np.array([x_ref, 0.0, 0.0, 0.0]),
        steps,
    )


def central_jacobian(
    rates: Callable[[np.ndarray], np.ndarray], origin: np.ndarray, steps: np.ndarray
) -> np.ndarray:
    """∂ṡ/∂s of a vector field at ``origin`` by central differences of ``steps`` per state."""
    columns = []
    for i, h in enumerate(steps):
        step = np.zeros(origin.shape[0])
        step[i] = h
        columns.append((rates(origin + step) - rates(origin - step)) / (2 * h))
    return np.column_stack(columns)


def _closed_form_and_jacobian(
    request: SimulationRequest, which: str
) -> tuple[np.ndarray, np.ndarray]:
    """The linear limit's characteristic polynomial and the loop's numerical Jacobian."""
    beta = request.controller.beta
    plant = loop_plant(request, which)
    if request.system == "inertia_wheel":
        model = model_parameters(request)
        return wheel_limit.characteristic_polynomial(beta, plant, model), central_jacobian(
            lambda s: wheel_limit.closed_loop_rates(s, beta, plant, model),
            np.zeros(4),
            np.full(4, JACOBIAN_STEP),
        )
    l_hat = request.nominal.pole_length
    coefficients = characteristic_polynomial(beta, plant, l_hat)
    actuator = loop_actuator(request, which)
    return coefficients, jacobian(beta, plant, l_hat, request.controller.x_ref, actuator)


def linear_limit(request: SimulationRequest, which: str) -> LinearLimit:
    """(b) for the nominal model's loop or the true plant's."""
    coefficients, numerical = _closed_form_and_jacobian(request, which)
    roots = ordered(np.roots(coefficients))
    numeric = ordered(np.linalg.eigvals(numerical))
    stable = bool(np.all(roots.real < 0))
    slowest = mode(roots[np.argmax(roots.real)])
    return LinearLimit(
        plant=which,
        coefficients=coefficients.tolist(),
        eigenvalues=pairs(roots),
        jacobian_eigenvalues=pairs(numeric),
        jacobian_deviation=deviation(roots, numeric),
        stable=stable,
        slowest_mode=slowest,
        meaning=_limit_meaning(which, stable, slowest, request.system),
    )


def _limit_meaning(which: str, stable: bool, slowest: Mode, system: str = "cartpole") -> str:
    true = f"the true plant ({SYSTEMS[system].TRUE_PLANT})"
    loop = "the controller's model" if which == "nominal model" else true
    if stable:
        behaviour = (
            f"stable: near the set-point the state shrinks at least like e^(−t/τ) with "
            f"τ = {slowest.time_constant:.3g} s (slowest mode, damping {slowest.damping:.2g})"
        )
    else:
        behaviour = (
            f"unstable: a mode grows like e^(t/τ) with τ = {slowest.time_constant:.3g} s, so "
            "for large ℓ these gains lose the pole even from tiny initial states"
        )
    return (
        f"The law's linear limit (ℓ → ∞, Ĝ = 0) on {loop}, linearised at the set-point, is "
        f"{behaviour}. It is a guide for large ℓ, not a proof for every ℓ: at ℓ = 1 the "
        "exponents q_m < 1 change the loop near the origin (the probe runs the real one)."
    )


def ordered(values: np.ndarray) -> np.ndarray:
    """The eigenvalues of a real matrix or polynomial sorted by real part (most negative
    first), each complex pair made exactly conjugate and listed + before −."""
    values = np.asarray(values, dtype=complex)
    scale = max(1.0, float(np.max(np.abs(values))))
    real = [complex(v.real, 0.0) for v in values if abs(v.imag) <= 1e-9 * scale]
    upper = [v for v in values if v.imag > 1e-9 * scale]
    listed = real + upper
    listed.sort(key=lambda v: v.real)
    result = []
    for v in listed:
        result += [v, v.conjugate()] if v.imag else [v]
    return np.array(result)


def pairs(values: np.ndarray) -> list[Eigenvalue]:
    """[[re, im], …] of complex values."""
    return [(float(v.real), float(v.imag)) for v in values]


def deviation(exact: np.ndarray, numeric: np.ndarray) -> float:
    """Largest distance between matched roots, relative to max(1, |λ|)."""
    cost = np.abs(exact[:, None] - numeric[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(max(cost[r, c] / max(1.0, abs(exact[r])) for r, c in zip(rows, cols, strict=True)))


def mode(value: complex) -> Mode:
    """The time constant and damping of one eigenvalue."""
    magnitude = abs(value)
    return Mode(
        eigenvalue=(float(value.real), float(value.imag)),
        time_constant=math.inf if value.real == 0 else 1.0 / abs(value.real),
        damping=-value.real / magnitude if magnitude > 0 else 1.0,
    )


# (c) ---------------------------------------------------------------------------------------


def probe_requests(request: SimulationRequest) -> list[SimulationRequest]:
    """The probe's runs: the request without disturbance, from the set-point perturbed by
    :data:`PROBE_STEP` in each state in turn."""
    base = request.model_dump(exclude={"preset"})
    base["disturbance"] = {"kind": "none"}
    names = system_of(request).PROBE_STATES
    setpoint = dict.fromkeys(names, 0.0)
    if "x" in setpoint:
        setpoint["x"] = request.controller.x_ref
    planned = []
    for name in names:
        state = dict(setpoint)
        state[name] += PROBE_STEP
        planned.append(SimulationRequest.model_validate({**base, "initial_state": state}))
    return planned


def probe_run(request: SimulationRequest) -> ProbeRun:
    """One probe run (module-level, so any executor can run it)."""
    outcome = run(request)
    return ProbeRun(
        initial_state=request.initial_state,
        status=outcome.status,
        reason=outcome.reason,
        settling_time=outcome.settling_time,
    )


def probe(request: SimulationRequest, executor: Executor | None = None) -> Probe:
    """(c) the probe's runs and whether all of them settled."""
    planned = probe_requests(request)
    runs = executor.map(probe_run, planned) if executor else [probe_run(r) for r in planned]
    converged = all(r.status == "converged" for r in runs)
    ell = request.controller.ell
    return Probe(
        ell=ell,
        perturbation=PROBE_STEP,
        duration=request.duration,
        runs=runs,
        converged=converged,
        meaning=(
            f"The real sampled loop at ℓ = {ell}, started {PROBE_STEP:g} (m, m/s, rad, rad/s) "
            "away from the set-point in one state at a time, without disturbance, "
            + (
                f"settled every time within {request.duration:g} s."
                if converged
                else "did not settle every time: these settings do not even hold the "
                "set-point against small perturbations."
            )
            + " Evidence for these settings near the set-point, not a proof for larger states."
        ),
    )


# The verdict line --------------------------------------------------------------------------


def verdict(nominal: LinearLimit, true: LinearLimit | None = None) -> str:
    """One line, e.g. ``linear limit: stable, slowest mode −0.12 ± 1.63j (τ = 8.3 s)``."""
    line = f"linear limit: {_summary(nominal)}"
    if true is not None:
        line += f"; true plant: {_summary(true)}"
    return line


def _summary(limit: LinearLimit) -> str:
    if limit.stable:
        slowest = limit.slowest_mode
        tau = slowest.time_constant
        return f"stable, slowest mode {eigenvalue_text(slowest.eigenvalue)} (τ = {tau:.2g} s)"
    unstable = [e for e in limit.eigenvalues if e[0] >= 0 and e[1] >= 0]
    return "unstable, " + ", ".join(eigenvalue_text(e) for e in unstable)


def eigenvalue_text(value: Eigenvalue) -> str:
    """``−0.12 ± 1.63j`` for a pair, ``−96.06`` for a real root (Unicode minus)."""
    re, im = value
    text = _number(re)
    if im != 0:
        text += f" ± {_number(abs(im))}j"
    return text


def _number(value: float) -> str:
    text = f"{value:.2f}" if abs(value) >= 0.1 or value == 0 else f"{value:.2g}"
    return text.replace("-", "−")


def report(result: GainCheck) -> str:
    """The check as lines of plain text (the CLI's output)."""
    chain, limits = result.ideal_chain, [result.linear_limit, result.true_plant_linear_limit]
    lines = [result.verdict, "", f"(a) ideal chain: {'stable' if chain.stable else 'unstable'}"]
    lines += [
        f"    {c.condition}: {c.left:.6g} vs {c.right:.6g} — {'holds' if c.holds else 'fails'}"
        for c in chain.conditions
    ]
    lines.append(f"    {chain.meaning}")
    for limit in filter(None, limits):
        slowest = limit.slowest_mode
        lines += [
            f"(b) linear limit, {limit.plant}: {'stable' if limit.stable else 'unstable'}",
            "    coefficients: " + ", ".join(f"{c:.6g}" for c in limit.coefficients),
            "    eigenvalues: " + ", ".join(_complex_text(e) for e in limit.eigenvalues),
            f"    slowest mode {_complex_text(slowest.eigenvalue)}: τ = "
            f"{slowest.time_constant:.4g} s, damping {slowest.damping:.3g}",
            f"    Jacobian check: largest deviation {limit.jacobian_deviation:.1e}",
            f"    {limit.meaning}",
        ]
    found = result.probe
    lines.append(f"(c) probe at ℓ = {found.ell}: {'converged' if found.converged else 'failed'}")
    for item in found.runs:
        start = item.initial_state
        moved = ", ".join(f"{name} = {getattr(start, name):g}" for name in type(start).model_fields)
        settled = "" if item.settling_time is None else f" at {item.settling_time:.3f} s"
        lines.append(f"    from {moved}: {item.status}{settled}")
    lines.append(f"    {found.meaning}")
    return "\n".join(lines)


def _complex_text(value: Eigenvalue) -> str:
    re, im = value
    return f"{re:.4g}" if im == 0 else f"{re:.4g}{im:+.4g}j"

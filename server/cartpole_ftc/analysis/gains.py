"""The gain check: is a gain set β any good, before it is run? Three answers, three strengths.

(a) **The ideal chain's Routh–Hurwitz test.** With ℓ → ∞ every exponent q_m of (8.26) tends
    to 1 and, with Ĝ = 0, the law (8.27), (8.64) on the ideal chain ż_i = z_{i+1}, ż_4 = v
    is linear, with characteristic polynomial

        s⁴ + β4 s³ + β4β3 s² + β4β3β2 s + β4β3β2β1.

    Its Hurwitz determinants are positive iff β4 > β2 and β3(β4 − β2) > β4β1. The cart–pole
    is not the ideal chain, so passing this test proves little about the cart–pole.

(b) **The cart–pole's linear limit.** The same linear law (u = sign(b4)·v = −v near upright)
    on the cart–pole linearised at the set-point. In the coordinates (8.73) with the model's
    l̂, and a true plant (M, m, l, g), near upright

        ż1 = z2     ż2 = g·z3 + b(l − l̂)·u     ż3 = z4     ż4 = (M+m)g·b·z3 − b·u,

    b = 1/(M l), and u = k1 e1 + k2 z2 + k3 z3 + k4 z4 with k4 = β4, k3 = β3β4, k2 = β2β3β4,
    k1 = β1β2β3β4 and e1 = z1 − x_ref. Eliminating u (the product terms cancel exactly):

        P(s) = s⁴ + b(k4 − (l − l̂)k2) s³ + b(k3 − (l − l̂)k1 − (M+m)g) s² + g b k2 s + g b k1.

    With the model equal to the plant (l̂ = l) this is method.md's polynomial. The law uses
    only l̂ and sign(b4), never the model's masses, so the *nominal* loop is this with the
    model's (M̂, m̂, l̂) as the plant, and the *true plant's* loop is this with the plant's.
    Every root is checked against a numerical Jacobian of the closed-loop vector field built
    from the one copy of the physics (:mod:`~cartpole_ftc.plant`, :mod:`~cartpole_ftc.
    normal_form`, :mod:`~cartpole_ftc.controllers.api`). It is a guide for large ℓ: for
    finite ℓ the law is not linear near the origin and may behave otherwise either way.

(c) **A nonlinear probe.** The actual sampled-data loop at the requested ℓ, γ, Ĝ(0), Ts and
    duration, without disturbance, from the set-point perturbed by 0.01 (SI units) in each
    state in turn: did each run settle? This is evidence for these exact settings near the
    set-point, not a proof for larger initial states.

Units: eigenvalues in 1/s, time constants in s, dampings dimensionless.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import Field, ValidationError
from scipy.optimize import linear_sum_assignment

import cartpole_ftc
from cartpole_ftc.controllers.api import force, gain_roots, virtual_law
from cartpole_ftc.executors import Executor
from cartpole_ftc.normal_form import to_normal_form
from cartpole_ftc.plant import accelerations, pole_input_gain
from cartpole_ftc.schema import InitialState, SimulationRequest, Strict, field_error
from cartpole_ftc.simulator import run

PROBE_STEP = 0.01  # m, m/s, rad, rad/s: the probe's perturbation of each state in turn
PROBE_STATES = ("x", "x_dot", "theta", "theta_dot")
JACOBIAN_STEP = 1e-6  # central differences; the field is smooth at the set-point
# ℓ → ∞ in (8.26): every q_m → 1 and S → 1, so (8.27) and (8.64) become linear.
LINEAR_Q = np.ones(5)
LINEAR_S = 1.0

Eigenvalue = tuple[float, float]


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

    initial_state: InitialState = Field(description="where the run started (m, m/s, rad, rad/s)")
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
        ideal_chain=ideal_chain(beta),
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


def ideal_chain(beta: Sequence[float]) -> IdealChain:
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
            + ". The cart–pole is not the ideal chain (gravity couples z3 into ż2 and ż4), "
            "so this test alone says little: see the linear limit below."
        ),
    )


def _condition(text: str, left: float, right: float) -> Condition:
    return Condition(condition=text, left=left, right=right, holds=left > right)


# (b) ---------------------------------------------------------------------------------------


def plant_differs(request: SimulationRequest) -> bool:
    """Whether the controller's model differs from the true plant in M, m or l."""
    plant, model = request.plant, request.nominal
    return (plant.cart_mass, plant.pole_mass, plant.pole_length) != (
        model.cart_mass,
        model.pole_mass,
        model.pole_length,
    )


def loop_plant(request: SimulationRequest, which: str) -> tuple[float, float, float, float]:
    """(M, m, l, g) of the plant the law acts on: the model's, or the true plant's."""
    g = request.plant.gravity
    source = request.nominal if which == "nominal model" else request.plant
    return source.cart_mass, source.pole_mass, source.pole_length, g


def characteristic_polynomial(
    beta: Sequence[float], plant: Sequence[float], l_hat: float
) -> np.ndarray:
    """Coefficients of s⁴ … s⁰ of the cart–pole's linear limit (closed form, see the module
    docstring); ``plant`` is (M, m, l, g) in kg, kg, m, m/s², ``l_hat`` the law's l̂ in m."""
    b1, b2, b3, b4 = beta
    M, m, l, g = plant
    k4, k3 = b4, b3 * b4
    k2 = b2 * k3
    k1 = b1 * k2
    b = 1.0 / (M * l)
    mismatch = l - l_hat
    return np.array(
        [
            1.0,
            b * (k4 - mismatch * k2),
            b * (k3 - mismatch * k1 - (M + m) * g),
            g * b * k2,
            g * b * k1,
        ]
    )


def closed_loop_rates(
    state: np.ndarray, beta: Sequence[float], plant: Sequence[float], l_hat: float, x_ref: float
) -> np.ndarray:
    """ṡ = (ẋ, ẍ, θ̇, θ̈) of the plant (8.72) under the law's linear limit (ℓ → ∞, Ĝ = 0),
    evaluated with the core's own functions."""
    M, m, l, g = plant
    z = np.array(to_normal_form(state[0], state[1], state[2], state[3], l_hat))
    roots = gain_roots(np.asarray(beta, dtype=float), LINEAR_Q)
    v, _ = virtual_law(z, x_ref, beta[3], roots, LINEAR_Q, LINEAR_S, 0.0)
    u = force(v, pole_input_gain(state[2], M, m, l_hat))
    x_ddot, theta_ddot = accelerations(state[2], state[3], u, M, m, l, g)
    return np.array([state[1], x_ddot, state[3], theta_ddot])


def jacobian(
    beta: Sequence[float], plant: Sequence[float], l_hat: float, x_ref: float
) -> np.ndarray:
    """∂ṡ/∂s at the set-point (x_ref, 0, 0, 0) by central differences, 4×4 in SI units."""
    origin = np.array([x_ref, 0.0, 0.0, 0.0])
    columns = []
    for i in range(4):
        h = JACOBIAN_STEP * (max(1.0, abs(x_ref)) if i == 0 else 1.0)
        step = np.zeros(4)
        step[i] = h
        ahead = closed_loop_rates(origin + step, beta, plant, l_hat, x_ref)
        behind = closed_loop_rates(origin - step, beta, plant, l_hat, x_ref)
        columns.append((ahead - behind) / (2 * h))
    return np.column_stack(columns)


def linear_limit(request: SimulationRequest, which: str) -> LinearLimit:
    """(b) for the nominal model's loop or the true plant's."""
    beta = request.controller.beta
    plant = loop_plant(request, which)
    l_hat = request.nominal.pole_length
    coefficients = characteristic_polynomial(beta, plant, l_hat)
    roots = ordered(np.roots(coefficients))
    numeric = ordered(np.linalg.eigvals(jacobian(beta, plant, l_hat, request.controller.x_ref)))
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
        meaning=_limit_meaning(which, stable, slowest),
    )


def _limit_meaning(which: str, stable: bool, slowest: Mode) -> str:
    loop = "the controller's model" if which == "nominal model" else "the true plant"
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
    setpoint = {"x": request.controller.x_ref, "x_dot": 0.0, "theta": 0.0, "theta_dot": 0.0}
    planned = []
    for name in PROBE_STATES:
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
        moved = ", ".join(f"{name} = {getattr(start, name):g}" for name in PROBE_STATES)
        settled = "" if item.settling_time is None else f" at {item.settling_time:.3f} s"
        lines.append(f"    from {moved}: {item.status}{settled}")
    lines.append(f"    {found.meaning}")
    return "\n".join(lines)


def _complex_text(value: Eigenvalue) -> str:
    re, im = value
    return f"{re:.4g}" if im == 0 else f"{re:.4g}{im:+.4g}j"

"""Time per decade of the error: the ratio of consecutive decades, measured and predicted.

The error max(|x − x_ref|, |θ|) falls one decade (1e-1 → 1e-2, …) in some time; under an
exponential law those times are equal, under a finite-time law they shrink by a constant
ratio. The prediction comes from the law's homogeneity: the closed loop (8.26)–(8.27),
(8.64) is homogeneous of degree τ = −2/(4ℓn + 1) with weights r_m = q_m =
(4ℓn + 3 − 2m)/(4ℓn + 1), so the time to shrink the state's homogeneous size from ρ to ρ/λ
scales as ρ^(−τ)(1 − λ^τ). Near the set-point the error is dominated by θ = z3 (x ≈ z1 − l̂θ
there, and z3's weight q3 is the smaller), which scales as ρ^q3; one decade of it is a factor
10^(1/q3) of ρ, so consecutive decade times shrink by

    ratio = 10^(τ/q3) = 10^(−2/(4ℓn − 3))      (n = 4: 0.702, 0.853, 0.942 for ℓ = 1, 2, 5).

It holds for the continuous law alone (γ = 0): the sign term Ĝ·sign(σ) of the sampled loop
holds the error at a floor instead.
"""

from __future__ import annotations

import itertools

import numpy as np

from cartpole_ftc.schema import CHAIN_ORDER, Metrics

# The decades measured: from 1e-2 (the first one still carries the initial swing) to 1e-7
# (below it the sampled loop's own floor, near 1e-9 with γ = 0 and Ts = 1 ms, slows them).
FIRST_LEVEL, LAST_LEVEL = 1e-2, 1e-7


def predicted_ratio(ell: int, n: int = CHAIN_ORDER) -> float:
    """The ratio of consecutive decade times the law's homogeneity predicts, 10^(−2/(4ℓn−3))."""
    return 10.0 ** (-2.0 / (4 * ell * n - 3))


def decade_times(metrics: Metrics) -> list[float]:
    """Seconds per complete decade of the error from ``FIRST_LEVEL`` to ``LAST_LEVEL``, in
    order, up to the first that did not complete."""
    levels = [
        d
        for d in metrics.error_decades
        if LAST_LEVEL * (1 - 1e-9) <= d.level <= FIRST_LEVEL * (1 + 1e-9)
    ]
    times = []
    for upper, lower in itertools.pairwise(levels):
        if upper.time is None or lower.time is None:
            break
        times.append(lower.time - upper.time)
    return times


def measured_ratio(metrics: Metrics) -> float | None:
    """The ratio of consecutive decade times: exp of the least-squares slope of ln(time) over
    the decades of :func:`decade_times` (one ratio from two decades); None with fewer than
    two complete decades, or one that took no time."""
    times = decade_times(metrics)
    if len(times) < 2 or min(times) <= 0:
        return None
    logs = np.log(times)
    index = np.arange(len(times)) - (len(times) - 1) / 2
    return float(np.exp(index @ (logs - logs.mean()) / (index @ index)))

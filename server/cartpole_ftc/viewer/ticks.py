"""Chart axes computed on the server: fixed ranges, tick positions, tick labels, widths.

uPlot picks ticks itself, but only from the data it has been sent so far, and sizes its
axes without regard to their titles. The page knows every run in full before it plays it,
so each y axis is fixed for the whole run here: its range fits the run (and the reference),
its ticks are round numbers written with just enough digits to tell them apart (a change of
1e-4 N in Ĝ shows), and its width fits the longest label, so that no label overlaps the
axis title. Two scales of one chart can share their zero line (``symmetric_range``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

PAD = 0.06  # share of the span added above and below the data
CHAR_PX = 7.0  # width of one tick-label character at uPlot's 12 px font, px
AXIS_GAP_PX = 14.0  # tick length and gap beside the labels, px
LOG_FLOOR = 1e-12  # the log charts' floor: smaller values (and zeros) are drawn there
LOG_TOP = 10.0


@dataclass(frozen=True)
class Ticks:
    """A y axis: its range, tick positions and labels (same units), and its width (px)."""

    low: float
    high: float
    splits: tuple[float, ...]
    labels: tuple[str, ...]

    @property
    def size(self) -> float:
        """Width of the tick labels plus the ticks, px."""
        return AXIS_GAP_PX + CHAR_PX * max((len(label) for label in self.labels), default=1)


def finite(values: np.ndarray) -> np.ndarray:
    """The finite values of an array, flattened."""
    flat = np.asarray(values, dtype=np.float64).ravel()
    return flat[np.isfinite(flat)]


def fitted_range(values: np.ndarray) -> tuple[float, float]:
    """A range that holds every finite value with a margin; a flat signal gets a span of
    a thousandth of its size (or ±1 about zero), so that its digits still show."""
    found = finite(values)
    if found.size == 0:
        return -1.0, 1.0
    low, high = float(found.min()), float(found.max())
    span = high - low
    if span <= 1e-12 * max(abs(low), abs(high), 1e-300):
        half = abs(high) * 1e-3 if high != 0 else 1.0
        return low - half, high + half
    return low - PAD * span, high + PAD * span


def symmetric_range(values: np.ndarray) -> tuple[float, float]:
    """(−a, a) holding every finite value: two scales drawn so share their zero line."""
    found = finite(values)
    peak = float(np.abs(found).max()) if found.size else 0.0
    peak = peak * (1 + PAD) if peak > 0 else 1.0
    return -peak, peak


def nice_step(span: float, count: int) -> float:
    """1, 2 or 5 × 10^k: the smallest such step that cuts ``span`` into ≤ ``count`` parts."""
    raw = span / max(count, 1)
    decade = 10.0 ** math.floor(math.log10(raw))
    return next(s * decade for s in (1.0, 2.0, 5.0, 10.0) if s * decade >= raw * (1 - 1e-9))


def label(value: float, step: float) -> str:
    """``value`` with the decimals that ``step`` needs: 0.21886, 12000, 1e+06."""
    if value == 0:
        return "0"
    if abs(value) >= 1e6 or step < 1e-9:
        return f"{value:.3g}"
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    return f"{value:.{decimals}f}"


def smaller_step(step: float) -> float:
    """The next round step below ``step``: 5 → 2 → 1 → 0.5 (× 10^k)."""
    decade = 10.0 ** math.floor(math.log10(step) + 1e-9)
    mantissa = round(step / decade)
    return decade * {10: 5.0, 5: 2.0, 2: 1.0}.get(mantissa, 0.5)


def splits_of(low: float, high: float, step: float) -> tuple[float, ...]:
    """The multiples of ``step`` inside [low, high], free of float noise."""
    first = math.ceil(low / step - 1e-9)
    last = math.floor(high / step + 1e-9)
    return tuple(float(f"{k * step:.12g}") for k in range(first, last + 1))


def linear_ticks(low: float, high: float, count: int = 4) -> Ticks:
    """Round ticks inside [low, high], at least three and about ``count``; zero is a tick
    whenever the range holds it."""
    step = nice_step(high - low, count)
    splits = splits_of(low, high, step)
    while len(splits) < 3:
        step = smaller_step(step)
        splits = splits_of(low, high, step)
    return Ticks(low, high, splits, tuple(label(v, step) for v in splits))


def log_ticks(low: float = LOG_FLOOR, high: float = LOG_TOP, every: int = 2) -> Ticks:
    """Decades from ``high`` down to ``low``, every ``every`` decade: 1e0, 1e-2, …"""
    top, bottom = round(math.log10(high)), round(math.log10(low))
    exponents = [e for e in range(bottom, top + 1) if e % every == 0]
    return Ticks(
        low,
        high,
        tuple(10.0**e for e in exponents),
        tuple("1" if e == 0 else f"1e{e}" for e in exponents),
    )


def log_clamped(values: np.ndarray, floor: float = LOG_FLOOR) -> np.ndarray:
    """Values for a log axis: anything below ``floor`` (zeros too) drawn at it; NaN stays."""
    return np.maximum(np.asarray(values, dtype=np.float64), floor)

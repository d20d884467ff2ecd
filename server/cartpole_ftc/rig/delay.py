"""Whole control periods between sampling the sensors and applying the command.

A line of d + 1 slots: the command computed at step k is applied at step k + d; before the
first one arrives (k < d) the actuator applies 0. With d = 0 the command passes unchanged.
"""

from __future__ import annotations

import numpy as np
from numba import njit


def delay_line(periods: int) -> np.ndarray:
    """An empty line for a delay of ``periods`` control periods (zeros: nothing applied)."""
    return np.zeros(periods + 1)


@njit(cache=True, nogil=True)
def delayed(line: np.ndarray, k: int, command: float) -> float:
    """Store step k's command and return the one to apply at step k (from step k − d)."""
    slots = line.shape[0]
    if slots == 1:  # no delay: the commonest case, spared two integer divisions a period
        return command
    line[k % slots] = command
    return line[(k + 1) % slots]

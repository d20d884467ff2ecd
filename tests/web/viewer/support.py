"""Helpers of the viewer tests."""

from __future__ import annotations

import time
from collections.abc import Callable
from types import SimpleNamespace

from cartpole_ftc.results import resolve


def wait_until(condition: Callable[[], object], timeout: float = 60.0) -> None:
    """Wait for ``condition`` to hold, looking every 20 ms (the test fails after ``timeout`` s)."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "the condition did not hold in time"
        time.sleep(0.02)


def picked(preset: str) -> SimpleNamespace:
    """What a panel is told of a tab whose settings became a preset's: their resolved request
    and its system."""
    resolved = resolve({"preset": preset})
    return SimpleNamespace(resolved=resolved, system=resolved.system)

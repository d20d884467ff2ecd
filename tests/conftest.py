"""Fixtures shared by every test package."""

from __future__ import annotations

from pathlib import Path

import pytest

REFERENCE_DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"


@pytest.fixture(scope="session")
def reference_data() -> Path:
    """The folder of independent reference trajectories (../shared/data)."""
    folder = REFERENCE_DATA.resolve()
    if not folder.is_dir():
        pytest.skip(f"reference trajectories not found at {folder}")
    return folder

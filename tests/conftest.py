"""Fixtures shared by every test package."""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from pathlib import Path

import pytest

# Jobs the tests submit are stored in a folder of their own, never in the user's data folder;
# set before any settings are read.
_DATA_DIR = tempfile.mkdtemp(prefix="cartpole-ftc-tests-")
os.environ["CARTPOLE_FTC_DATA_DIR"] = _DATA_DIR
atexit.register(shutil.rmtree, _DATA_DIR, ignore_errors=True)

REFERENCE_DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"


@pytest.fixture(scope="session")
def reference_data() -> Path:
    """The folder of independent reference trajectories (../shared/data)."""
    folder = REFERENCE_DATA.resolve()
    if not folder.is_dir():
        pytest.skip(f"reference trajectories not found at {folder}")
    return folder


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Run the browser tests last, whatever order the paths were given in.

    Playwright's synchronous API keeps an event loop running on the main thread for as long
    as its browser is open, and no asyncio test can start its own loop meanwhile.
    """
    items.sort(key=lambda item: "tests/web/browser/" in item.nodeid.replace("\\", "/"))

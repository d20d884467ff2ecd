"""Fixtures shared by every test package."""

from __future__ import annotations

import atexit
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import AbstractContextManager, contextmanager
from pathlib import Path

import httpx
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


@pytest.fixture
def cli_server(tmp_path: Path) -> Callable[..., AbstractContextManager[str]]:
    """Start ``<command> serve --port <free port>`` as a process, as a user would; a context
    manager yielding its URL once ``/api/health`` answers, stopping it on exit."""
    return lambda command, **kw: _cli_server(command, log=tmp_path / "serve.log", **kw)


@pytest.fixture(scope="session")
def docs_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """One ``cartpole-ftc serve``, as a user starts it, for every document's examples (the
    README's and the guides'): started by the first test that asks, stopped at the end."""
    command = [str(Path(sys.executable).parent / "cartpole-ftc")]
    log = tmp_path_factory.mktemp("docs-server") / "serve.log"
    with _cli_server(command, log=log) as url:
        yield url


@contextmanager
def _cli_server(
    command: Sequence[str],
    *,
    log: Path,
    env: dict[str, str] | None = None,
    cwd: Path | None = None,
    timeout: float = 120,
) -> Iterator[str]:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    url = f"http://127.0.0.1:{port}"
    with log.open("w") as out:
        process = subprocess.Popen(
            [*command, "serve", "--port", str(port)],
            stdout=out,
            stderr=subprocess.STDOUT,
            env=env if env is not None else dict(os.environ),
            cwd=cwd,
        )
        try:
            _wait_for_health(url, process, log, timeout)
            yield url
        finally:
            process.terminate()
            try:
                process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def _wait_for_health(url: str, process: subprocess.Popen, log: Path, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"serve exited with {process.returncode}:\n{log.read_text()}")
        try:
            if httpx.get(f"{url}/api/health", timeout=2).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.2)
    pytest.fail(f"serve did not answer /api/health within {timeout} s:\n{log.read_text()}")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Run the browser tests first, whatever order the paths were given in.

    Chromium keeps about 1.5 cores busy through each of them. Under xdist's work stealing
    the worker that starts on them runs them beside the other worker's tests, whose waits
    (a server starting, a timeout running out) they fill, rather than two browsers
    contending at the end of the run. Playwright's synchronous API keeps an event loop
    running on the main thread while its browser is open, in which no asyncio test could
    start its own: the browser is package-scoped, closed once a worker's next test is
    elsewhere.
    """
    items.sort(key=lambda item: "tests/web/browser/" not in item.nodeid.replace("\\", "/"))

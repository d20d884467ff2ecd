"""A server of its own: ``serve`` in a child process on a free loopback port.

The classroom load starts one unless told of a running server, so that the server's CPU
time, memory and threads are its own, read from /proc apart from the load's; the tests and
benchmarks that need a server in a process of its own start it the same way.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass

import httpx

HOST = "127.0.0.1"
STARTUP_TIMEOUT = 120.0  # s: a cold numba cache and the page processes' start take long
STOP_TIMEOUT = 30.0  # s from SIGTERM to SIGKILL
SERVE = "from cartpole_ftc.service.server import serve; serve({host!r}, {port}, viewer={viewer})"


def free_port() -> int:
    """A TCP port free on loopback now (another program may take it before it is bound)."""
    with socket.socket() as sock:
        sock.bind((HOST, 0))
        return sock.getsockname()[1]


@dataclass(frozen=True)
class ServerProcess:
    """A server answering on loopback: its port and its process."""

    port: int
    process: subprocess.Popen

    @property
    def url(self) -> str:
        """``http://127.0.0.1:<port>``."""
        return f"http://{HOST}:{self.port}"

    @property
    def pid(self) -> int:
        """The server's process id (its page and bulk processes are its children)."""
        return self.process.pid


@contextmanager
def server_process(
    env: Mapping[str, str] | None = None, *, viewer: bool = True, timeout: float = STARTUP_TIMEOUT
) -> Iterator[ServerProcess]:
    """``serve`` (the 3D page with the API, or the API alone without ``viewer``) in a
    process of its own, ``env`` (``CARTPOLE_FTC_*`` settings) added to this process's
    environment; yields it once ``/api/health`` answers, and stops it afterwards (SIGTERM,
    then SIGKILL after STOP_TIMEOUT s). Its access log is dropped; its errors reach this
    process's stderr. RuntimeError if it exits or stays silent for ``timeout`` s."""
    port = free_port()
    code = SERVE.format(host=HOST, port=port, viewer=viewer)
    process = subprocess.Popen(
        [sys.executable, "-c", code],
        env={**os.environ, **(env or {})},
        stdout=subprocess.DEVNULL,  # uvicorn's access log: a line per request of the load
    )
    served = ServerProcess(port, process)
    try:
        _wait_until_healthy(served, timeout)
        yield served
    finally:
        process.terminate()
        try:
            process.wait(timeout=STOP_TIMEOUT)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def _wait_until_healthy(served: ServerProcess, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while not _healthy(served.url):
        if served.process.poll() is not None:
            raise RuntimeError(f"the server exited with {served.process.returncode}")
        if time.monotonic() > deadline:
            raise RuntimeError(f"the server did not answer /api/health within {timeout:g} s")
        time.sleep(0.2)


def _healthy(url: str) -> bool:
    try:
        return httpx.get(f"{url}/api/health", timeout=1).status_code == 200
    except httpx.HTTPError:
        return False

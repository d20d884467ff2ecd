"""Page processes: the tabs drawn by several processes behind the app's one port.

One interpreter does about one core's worth of the page's work (frames, viser's encoding),
so with ``page_processes`` > 1 the app starts that many *page processes*, each the same app
with its own loopback viser server, frame scheduler, worker pool and job runner (the jobs'
SQLite store is shared), and the relay sends each new tab to the process with the fewest
tabs. A page process prints its viser port on its first line and ends when its standard
input closes, so it never outlives the app.

In a page process, a tab's simulations and its panels' jobs run on that process's pool: the
API's fair share covers the REST clients among themselves, and each page process's tabs
among themselves. A tab's job goes through that process's own
:class:`~cartpole_ftc.service.background.JobService` (prepared on its workers, run by its
runner, its progress told to the tab by callback); the app's REST API lists it and reads
its progress and result from the shared store, and ``DELETE`` stops it through the store's
cancel flag, which the page process's heartbeat picks up.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import threading
from dataclasses import dataclass, field

PORT_PREFIX = "viser port "
CHILD = "cartpole_ftc.viewer.page_process"  # what a page process runs
STARTUP_TIMEOUT = 120.0  # s for a page process to load the app and report its port


@dataclass
class PageHost:
    """One page process: its viser port and the tabs it draws."""

    process: subprocess.Popen
    port: int
    tabs: int = 0


@dataclass
class PageHosts:
    """The page processes of one app; thread-safe."""

    hosts: list[PageHost]
    _lock: threading.Lock = field(default_factory=threading.Lock)

    @classmethod
    def start(cls, count: int) -> PageHosts:
        """Start ``count`` page processes and wait for each one's port."""
        processes = [_spawn() for _ in range(count)]
        try:
            return cls([PageHost(process, _port_of(process)) for process in processes])
        except BaseException:
            for process in processes:
                _stop(process)
            raise

    def enter(self) -> PageHost:
        """The process with the fewest tabs, with one more tab counted."""
        with self._lock:
            host = min(self.hosts, key=lambda h: h.tabs)
            host.tabs += 1
            return host

    def leave(self, host: PageHost) -> None:
        """A tab of ``host`` has closed."""
        with self._lock:
            host.tabs -= 1

    def pids(self) -> list[int]:
        """The page processes' ids."""
        return [host.process.pid for host in self.hosts]

    def stop(self) -> None:
        """End every page process (closing its input; killed if it lingers)."""
        for host in self.hosts:
            _stop(host.process)


def _spawn() -> subprocess.Popen:
    env = {**os.environ, "CARTPOLE_FTC_PAGE_PROCESSES": "1"}  # a page process has none
    return subprocess.Popen(
        [sys.executable, "-m", CHILD],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        env=env,
        text=True,
    )


def _port_of(process: subprocess.Popen) -> int:
    """The port a page process reports on its first line."""
    result: list[str] = []
    reader = threading.Thread(target=lambda: result.append(process.stdout.readline()))
    reader.start()
    reader.join(STARTUP_TIMEOUT)
    line = result[0] if result else ""
    if not line.startswith(PORT_PREFIX):
        raise RuntimeError(f"a page process did not start (it said {line.strip()!r})")
    return int(line[len(PORT_PREFIX) :])


def _stop(process: subprocess.Popen) -> None:
    with contextlib.suppress(OSError, ValueError):
        process.stdin.close()
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()

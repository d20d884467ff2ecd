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

A page process that dies (killed, out of memory, a crash) is out of rotation at once (a new
tab goes to a living one; with none alive it is told to try again, 1013) and is replaced:
a supervisor thread looks every :data:`SUPERVISE_PERIOD` s and starts another in its place.
The tabs it drew are lost (their pages reconnect to a living process); the jobs it ran are
reported ``interrupted`` by the store. :meth:`PageHosts.states` says how each process is,
for ``GET /api/health``. A process that is dying still polls as running until its last
thread has ended, which can take a while on a busy machine; a tab the relay sends it fails
to open (refused, or dropped before viser's handshake) and is offered to the next living
process.
"""

from __future__ import annotations

import contextlib
import logging
import os
import subprocess
import sys
import threading
from collections.abc import Collection
from dataclasses import dataclass, field
from typing import Any

log = logging.getLogger(__name__)

PORT_PREFIX = "viser port "
CHILD = "cartpole_ftc.viewer.page_process"  # what a page process runs
STARTUP_TIMEOUT = 120.0  # s for a page process to load the app and report its port
SUPERVISE_PERIOD = 1.0  # s between two looks for a page process that has died


@dataclass(eq=False)  # one host is one process: compared by identity
class PageHost:
    """One page process: its viser port and the tabs it draws."""

    process: subprocess.Popen
    port: int
    tabs: int = 0

    @property
    def alive(self) -> bool:
        """Whether the process is still running."""
        return self.process.poll() is None


@dataclass
class PageHosts:
    """The page processes of one app; thread-safe."""

    hosts: list[PageHost]
    replaced: int = 0  # page processes that died and were replaced
    _lock: threading.Lock = field(default_factory=threading.Lock)
    _stopping: threading.Event = field(default_factory=threading.Event)
    _supervisor: threading.Thread | None = None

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

    def enter(self, excluding: Collection[PageHost] = ()) -> PageHost | None:
        """The living process with the fewest tabs, with one more tab counted; None if
        none is alive (they are being replaced). ``excluding``: hosts already tried."""
        with self._lock:
            alive = [host for host in self.hosts if host.alive and host not in excluding]
            if not alive:
                return None
            host = min(alive, key=lambda h: h.tabs)
            host.tabs += 1
            return host

    def leave(self, host: PageHost) -> None:
        """A tab of ``host`` has closed."""
        with self._lock:
            host.tabs -= 1

    def pids(self) -> list[int]:
        """The page processes' ids."""
        return [host.process.pid for host in self.hosts]

    def states(self) -> list[dict[str, Any]]:
        """Each page process: its pid, its port, whether it is alive, and its tabs."""
        with self._lock:
            return [
                {"pid": h.process.pid, "port": h.port, "alive": h.alive, "tabs": h.tabs}
                for h in self.hosts
            ]

    def supervise(self, period: float = SUPERVISE_PERIOD) -> None:
        """Replace, from now on, every page process that dies (looking every ``period`` s)."""
        self._supervisor = threading.Thread(
            target=self._supervise, args=(period,), name="page-supervisor", daemon=True
        )
        self._supervisor.start()

    def stop(self) -> None:
        """End every page process (closing its input; killed if it lingers)."""
        self._stopping.set()
        with self._lock:
            hosts = list(self.hosts)
        for host in hosts:
            _stop(host.process)
        if self._supervisor is not None:
            self._supervisor.join(timeout=SUPERVISE_PERIOD + 5)

    def _supervise(self, period: float) -> None:
        while not self._stopping.wait(period):
            # Under the lock, as in enter(): Popen.poll answers None ("running") while another
            # thread's poll of the same process is under way, so two must never overlap.
            with self._lock:
                dead = [(i, host) for i, host in enumerate(self.hosts) if not host.alive]
            for index, host in dead:
                if not self._stopping.is_set():
                    self._replace(index, host)

    def _replace(self, index: int, dead: PageHost) -> None:
        """Start a page process in the place of ``dead`` (tried again next look if it fails)."""
        code = dead.process.poll()
        log.warning(
            "page process %d (port %d) ended with %s; starting another",
            dead.process.pid,
            dead.port,
            code,
        )
        process = _spawn()
        try:
            port = _port_of(process)
        except Exception:
            log.exception("a page process to replace %d did not start", dead.process.pid)
            _stop(process)
            return
        if self._stopping.is_set():  # the app stopped while it started
            _stop(process)
            return
        with self._lock:
            self.hosts[index] = PageHost(process, port)
            self.replaced += 1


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

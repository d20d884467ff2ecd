"""Benchmark of a class of tabs: ``python -m cartpole_ftc.viewer.bench --tabs 1,25,50``.

It starts ``cartpole-ftc serve`` as a process of its own on a free loopback port (so that
its CPU time and threads are its own), opens N tabs with
:class:`~cartpole_ftc.viewer.tabclient.Tab` (viser's protocol without a browser), presses
Run in every one at 1× speed and, while they all play, counts each tab's pose updates per
second and times ``GET /api/health`` ten times a second. It prints per N: pose rate min and
median over the tabs (goal ≥ 24 /s each), health p50/p99/max (goal < 100 ms), the server's
CPU (% of one core, all its processes) and its threads; then the same for idle tabs.

The tabs' own client runs on the same machine and takes some of its CPU; on a shared
machine the numbers are noisy: re-run on a quiet one.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import socket
import statistics
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from cartpole_ftc.viewer.tabclient import Tab

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")
HEALTH_PERIOD = 0.1  # s between health probes
OPEN_AT_ONCE = 10  # tabs connecting at the same time (a class does not click in one ms)
SERVE = "import sys; from cartpole_ftc.cli import main; sys.exit(main(sys.argv[1:]))"


@dataclass(frozen=True)
class Sample:
    """What the server did while ``tabs`` tabs played (or idled) for ``seconds``."""

    tabs: int
    playing: bool
    seconds: float
    rates: list[float]  # pose updates per second of each tab
    health_ms: list[float]
    health_failures: int
    cpu_percent: float  # of one core, summed over the server's processes
    threads: int
    refused: int  # tabs the server closed (e.g. the class is full)
    client_cpu_percent: float  # of one core: this benchmark's own tabs
    cpu_ms_per_pose: float  # server CPU per pose update delivered (robust to a busy machine)
    megabytes_per_second: float  # received by all tabs

    def line(self) -> str:
        """One row of the table."""
        rates = sorted(self.rates) or [0.0]
        health = sorted(self.health_ms) or [float("nan")]
        p99 = health[min(len(health) - 1, int(0.99 * len(health)))]
        state = "playing" if self.playing else "idle"
        return (
            f"{self.tabs:4d} {state:7} | pose/s min {rates[0]:5.1f} median "
            f"{statistics.median(rates):5.1f} | health ms p50 {statistics.median(health):6.1f} "
            f"p99 {p99:6.1f} max {health[-1]:6.1f} fail {self.health_failures} | CPU "
            f"{self.cpu_percent:5.0f} % = {self.cpu_ms_per_pose:5.2f} ms/pose | threads "
            f"{self.threads:4d} | refused {self.refused} | "
            f"tabs' client CPU {self.client_cpu_percent:3.0f} %, "
            f"{self.megabytes_per_second:.1f} MB/s"
        )


# The server process ------------------------------------------------------------------------


def free_port() -> int:
    """A free TCP port on loopback."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@contextlib.contextmanager
def server_process(port: int, env: dict[str, str] | None = None) -> Iterator[subprocess.Popen]:
    """``cartpole-ftc serve`` on 127.0.0.1:``port``, stopped (SIGTERM) afterwards."""
    process = subprocess.Popen(
        [sys.executable, "-c", SERVE, "serve", "--port", str(port)],
        env={**os.environ, **(env or {})},
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        asyncio.run(_wait_up(port, process))
        yield process
    finally:
        process.terminate()
        try:
            process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            process.kill()


async def _wait_up(port: int, process: subprocess.Popen, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError("the server exited while starting")
        with contextlib.suppress(OSError):
            await health_ms(port)
            return
        await asyncio.sleep(0.2)
    raise RuntimeError("the server did not start")


def stat_fields(pid: int) -> list[str]:
    """The fields of /proc/``pid``/stat after the command's name (which may hold spaces and
    parentheses): state, parent, …; OSError if there is no such process."""
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()


def running(pid: int) -> bool:
    """Whether process ``pid`` exists and has not ended (a zombie has: it waits only for its
    parent to read its exit status)."""
    with contextlib.suppress(OSError, IndexError):
        return stat_fields(pid)[0] != "Z"
    return False


def process_tree(pid: int) -> list[int]:
    """``pid`` and all its descendants (from /proc)."""
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError, IndexError, ValueError):
                parent = int(stat_fields(int(entry.name))[1])
                children.setdefault(parent, []).append(int(entry.name))
    found, todo = [], [pid]
    while todo:
        current = todo.pop()
        found.append(current)
        todo.extend(children.get(current, []))
    return found


def cpu_seconds(pid: int) -> float:
    """User + system CPU time (s) of ``pid`` and its descendants."""
    total = 0
    for each in process_tree(pid):
        with contextlib.suppress(OSError, IndexError):
            fields = stat_fields(each)
            total += int(fields[11]) + int(fields[12])
    return total / CLOCK_TICKS


def thread_count(pid: int) -> int:
    """Threads of ``pid`` and its descendants."""
    return _status_sum(pid, "Threads:")


def rss_bytes(pid: int) -> int:
    """Resident memory of ``pid`` and its descendants, bytes."""
    return _status_sum(pid, "VmRSS:") * 1024  # /proc gives kB


def pss_bytes(pid: int) -> int:
    """Proportional memory of ``pid`` and its descendants, bytes: each shared page (a
    library the processes share) counted once over them all, not once per process."""
    return _status_sum(pid, "Pss:", file="smaps_rollup") * 1024


def peak_rss_bytes(pid: int) -> int:
    """The peak resident memory of ``pid`` alone (VmHWM), bytes."""
    return _status_sum(pid, "VmHWM:", tree=False) * 1024


def _status_sum(pid: int, key: str, tree: bool = True, file: str = "status") -> int:
    """The sum of one field of /proc/<pid>/``file`` over ``pid`` and its descendants (or
    over ``pid`` alone, without ``tree``)."""
    total = 0
    for each in process_tree(pid) if tree else [pid]:
        with contextlib.suppress(OSError):
            for line in Path(f"/proc/{each}/{file}").read_text().splitlines():
                if line.startswith(key):
                    total += int(line.split()[1])
    return total


async def health_ms(port: int, timeout: float = 5.0) -> float:
    """One ``GET /api/health`` on a new connection: ms until the whole answer arrived."""
    start = time.perf_counter()

    async def ask() -> None:
        reader, writer = await asyncio.open_connection("127.0.0.1", port)
        writer.write(b"GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")
        await writer.drain()
        answer = await reader.read()
        writer.close()
        if b" 200 " not in answer.split(b"\r\n", 1)[0]:
            raise OSError(answer[:80])

    await asyncio.wait_for(ask(), timeout)
    return 1000 * (time.perf_counter() - start)


# A class of tabs ---------------------------------------------------------------------------


def student(index: int) -> str:
    """The loopback address tab ``index`` connects from: each tab is a client of its own,
    as each student's machine is, for the server's per-client limits."""
    return f"127.0.{1 + index // 250}.{1 + index % 250}"


async def open_tabs(port: int, count: int) -> list[Tab]:
    """``count`` tabs, at most OPEN_AT_ONCE connecting at a time; refused ones included."""
    tabs = [Tab(f"ws://127.0.0.1:{port}/", source=student(i)) for i in range(count)]
    gate = asyncio.Semaphore(OPEN_AT_ONCE)

    async def one(tab: Tab) -> None:
        async with gate:
            with contextlib.suppress(OSError, TimeoutError, ConnectionError):
                await tab.open()

    await asyncio.gather(*(one(tab) for tab in tabs))
    return tabs


async def measure(
    port: int, pid: int, count: int, *, playing: bool, seconds: float, settle: float = 2.0
) -> Sample:
    """Open ``count`` tabs, press Run in each if ``playing``, and measure for ``seconds``."""
    tabs = await open_tabs(port, count)
    try:
        live = [tab for tab in tabs if "Run" in tab.controls and tab.closed is None]
        await asyncio.sleep(settle)
        if playing:
            for tab in live:
                await tab.press()
            await asyncio.sleep(1.0)  # every tab has simulated its run and is playing
        cpu0, own0, start = cpu_seconds(pid), time.process_time(), time.perf_counter()
        received0 = sum(tab.received for tab in live)
        latencies, failures = await _probe_health(port, seconds)
        cpu1, own1, end = cpu_seconds(pid), time.process_time(), time.perf_counter()
        received1 = sum(tab.received for tab in live)
        threads = thread_count(pid)
        poses = sum(sum(1 for t in tab.poses if start <= t < end) for tab in live)
        return Sample(
            tabs=count,
            playing=playing,
            seconds=end - start,
            rates=[tab.rate(start, end) for tab in live],
            health_ms=latencies,
            health_failures=failures,
            cpu_percent=100 * (cpu1 - cpu0) / (end - start),
            threads=threads,
            refused=sum(1 for tab in tabs if tab not in live),
            client_cpu_percent=100 * (own1 - own0) / (end - start),
            cpu_ms_per_pose=1000 * (cpu1 - cpu0) / max(1, poses),
            megabytes_per_second=(received1 - received0) / 1e6 / (end - start),
        )
    finally:
        await asyncio.gather(*(tab.close() for tab in tabs))


async def _probe_health(port: int, seconds: float) -> tuple[list[float], int]:
    latencies: list[float] = []
    failures = 0
    deadline = time.perf_counter() + seconds
    while time.perf_counter() < deadline:
        began = time.perf_counter()
        try:
            latencies.append(await health_ms(port))
        except (OSError, TimeoutError):
            failures += 1
        await asyncio.sleep(max(0.0, HEALTH_PERIOD - (time.perf_counter() - began)))
    return latencies, failures


def run(tab_counts: list[int], idle: int, seconds: float, env: dict[str, str] | None = None):
    """Measure each playing class in ``tab_counts``, then ``idle`` idle tabs; print rows.
    The server's tab limit is raised to hold them all, unless ``env`` sets it."""
    env = {"CARTPOLE_FTC_MAX_TABS": str(max([idle, *tab_counts])), **(env or {})}
    port = free_port()
    with server_process(port, env) as process:
        print(f"server pid {process.pid}, threads at rest {thread_count(process.pid)}")
        for count in tab_counts:
            sample = asyncio.run(measure(port, process.pid, count, playing=True, seconds=seconds))
            print(sample.line(), flush=True)
            time.sleep(2.0)  # the closed tabs have gone
        if idle:
            sample = asyncio.run(measure(port, process.pid, idle, playing=False, seconds=seconds))
            print(sample.line(), flush=True)

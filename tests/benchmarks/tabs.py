"""Benchmark of a class of tabs: ``python -m tests.benchmarks.tabs --tabs 1,25,50 [--idle N]``.

It starts ``serve`` as a process of its own on a free loopback port (so that its CPU time
and threads are its own), opens N tabs with :class:`~cartpole_ftc.classroom.tab.Tab`
(viser's protocol without a browser), presses Run in every one at 1× speed and, while they
all play, counts each tab's pose updates per second and times ``GET /api/health`` ten times
a second. It prints per N: pose rate min and median over the tabs (goal ≥ 24 /s each),
health p50/p99/max (goal < 100 ms), the server's CPU (% of one core, all its processes)
and its threads; then the same for ``--idle`` idle tabs. The server's tab limit is raised
to hold them all, unless ``CARTPOLE_FTC_MAX_TABS`` is set.

The tabs' own client runs on the same machine and takes some of its CPU; on a shared
machine the numbers are noisy: re-run on a quiet one. ``cartpole-ftc classroom`` plays a
whole class (REST users and attacks too) for a teacher.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import os
import statistics
import time
from dataclasses import dataclass

from cartpole_ftc.classroom.server import server_process
from cartpole_ftc.classroom.tab import Tab
from cartpole_ftc.classroom.usage import cpu_seconds
from tests.benchmarks.arguments import benchmark_parser
from tests.support.processes import thread_count

HEALTH_PERIOD = 0.1  # s between health probes
OPEN_AT_ONCE = 10  # tabs connecting at the same time (a class does not click in one ms)
SETTLE = 2.0  # s from the tabs' pages being built to the first press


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


# The health probe --------------------------------------------------------------------------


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
    port: int, pid: int, count: int, *, playing: bool, seconds: float, settle: float = SETTLE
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
        cpu0, own0, start = cpu_seconds(pid), time.process_time(), time.monotonic()
        received0 = sum(tab.received for tab in live)
        latencies, failures = await _probe_health(port, seconds)
        cpu1, own1, end = cpu_seconds(pid), time.process_time(), time.monotonic()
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


def run(tab_counts: list[int], idle: int, seconds: float) -> None:
    """Measure each playing class in ``tab_counts``, then ``idle`` idle tabs; print rows."""
    limit = os.environ.get("CARTPOLE_FTC_MAX_TABS", str(max([idle, *tab_counts])))
    with server_process({"CARTPOLE_FTC_MAX_TABS": limit}) as served:
        print(f"server pid {served.pid}, threads at rest {thread_count(served.pid)}")
        for count in tab_counts:
            print(measure_line(served.port, served.pid, count, True, seconds), flush=True)
            time.sleep(2.0)  # the closed tabs have gone
        if idle:
            print(measure_line(served.port, served.pid, idle, False, seconds), flush=True)


def measure_line(port: int, pid: int, count: int, playing: bool, seconds: float) -> str:
    """One row: ``count`` tabs, playing or idle, measured for ``seconds``."""
    return asyncio.run(measure(port, pid, count, playing=playing, seconds=seconds)).line()


def tab_counts(text: str) -> list[int]:
    """``1,25,50`` as [1, 25, 50]; argparse's error names the option otherwise."""
    try:
        counts = [int(part) for part in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected counts such as 1,25,50") from None
    if any(count < 1 for count in counts):
        raise argparse.ArgumentTypeError(f"{text!r}: each count must be 1 or more")
    return counts


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its rows."""
    parser = benchmark_parser("tests.benchmarks.tabs", __doc__)
    parser.add_argument(
        "--tabs", type=tab_counts, default=[1, 25, 50], help="classes of playing tabs (1,25,50)"
    )
    parser.add_argument("--idle", type=int, default=0, help="idle tabs measured last (none)")
    parser.add_argument("--seconds", type=float, default=8.0, help="each window, s (default 8)")
    args = parser.parse_args(argv)
    run(args.tabs, args.idle, args.seconds)


if __name__ == "__main__":
    main()

"""A classroom under load, played before class: ``cartpole-ftc classroom``.

It starts the whole app in a process of its own (or targets a running server, given its
URL and process id) and plays, for a window of ``seconds``, a class at once, each member
from an address of its own on the loopback network (:mod:`~cartpole_ftc.classroom.members`):

- ``tabs`` tabs of the 3D page, spoken as viser's websocket protocol instead of browsers
  (:class:`~cartpole_ftc.classroom.tab.Tab`): each presses Run and counts its *pose
  updates* (the messages that move the cart);
- ``users`` REST users, each simulating a preset in a loop;
- one abusive client doing the attacks of a bad student
  (:mod:`~cartpole_ftc.classroom.attacks`), each timed with its answer's size;
- a health probe every 50 ms.

It prints the tabs' pose rates (min / median / max), health latency (p50 / p99 / max),
each REST user's latencies and 503s, each attack's outcome, the server's peak memory (and
each process's) and CPU, the machine's steal time and speed, and the load's own CPU.
"""

from __future__ import annotations

import multiprocessing
import os
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from cartpole_ftc.classroom.members import (
    Played,
    Recorder,
    Seen,
    Window,
    member,
    play_probe,
    play_tabs,
    play_users,
)
from cartpole_ftc.classroom.server import server_process
from cartpole_ftc.classroom.usage import SPEED_LOOP, Usage, loop_seconds

WARMUP = 8.0  # s from the start to the window: member processes up, the tabs' pages built
SAMPLE_PERIOD = 0.2  # s between two readings of the server's usage
LATE = 0.5  # s: a member process beginning later than this after the window's start is said


def play_class(url: str, pid: int, tabs: int, users: int, seconds: float) -> None:
    """Play the class against the server at ``url`` (process ``pid``) for ``seconds`` and
    print what it saw."""
    speed = loop_seconds()  # before the class: the machine as it is, idle
    # Forked, the member processes are ready at once: spawned, each would first import the
    # command's modules again (the console script imports the whole CLI), which on a busy
    # 2-core machine made them begin 18 s late. Nothing here runs a thread yet.
    context = multiprocessing.get_context("fork")
    sys.stdout.flush()  # or the members would print again what is still buffered
    now = time.monotonic()
    window = Window(now + WARMUP, now + WARMUP + seconds)
    with ProcessPoolExecutor(3, mp_context=context) as members:
        played_tabs = members.submit(member, play_tabs, window, url, tabs)
        played_users = members.submit(member, play_users, window, url, users)
        played_probe = members.submit(member, play_probe, window, url)
        time.sleep(max(0.0, window.start - time.monotonic()))
        usage = Usage(pid)
        while time.monotonic() < window.end:
            usage.sample()
            time.sleep(SAMPLE_PERIOD)
        usage.sample()
        loads = (played_tabs.result(), played_users.result(), played_probe.result())
    for line in [*report(window, *loads), *costs(usage, *loads, speed)]:
        print(line)


def play_class_on_own_server(tabs: int, users: int, seconds: float) -> None:
    """Start the whole app in a process of its own and play the class against it."""
    with server_process() as served:
        play_class(served.url, served.pid, tabs, users, seconds)


def report(
    window: Window,
    tabs: Played[list[Seen]],
    users: Played[Recorder],
    probe: Played[list[float]],
) -> list[str]:
    """The lines on the tabs' rates, health, the REST users' outcomes and the attacks'."""
    record = users.result
    rates = sorted(tab.rate(window.start, window.end) for tab in tabs.result)
    failed = [tab.failure for tab in tabs.result if tab.failure]
    lines = [f"measured over {window.end - window.start:.0f} s"]
    for name, played in (("tabs", tabs), ("REST users", users), ("health probe", probe)):
        if played.late > LATE:
            lines.append(
                f"warning: {name}: began {played.late:.1f} s into the window (its process "
                "started late: the machine is busy), so its figures cover less than the window"
            )
    if rates:
        lines.append(
            f"tabs: {len(rates)}, pose updates/s per tab: min {rates[0]:.1f}, "
            f"median {statistics.median(rates):.1f}, max {rates[-1]:.1f}"
            + (f"; {len(failed)} failed ({failed[0]})" if failed else "")
        )
    health = sorted(probe.result) or [0.0]
    lines.append(
        f"health: {len(probe.result)} probes, p50 {_ms(_pct(health, 50))}, "
        f"p99 {_ms(_pct(health, 99))}, max {_ms(health[-1])}"
    )
    for source, outcomes in sorted(record.rest.items()):
        ok = sorted(t for status, t in outcomes if status == 200)
        busy = sum(1 for status, _ in outcomes if status == 503)
        other = sum(1 for status, _ in outcomes if status not in (200, 503))
        latency = f"p50 {_ms(_pct(ok, 50))}, max {_ms(ok[-1])}" if ok else "none answered"
        lines.append(f"REST {source}: {len(ok)} ok ({latency}), {busy} x 503, {other} other")
    for name, outcome, seconds, size in record.attacks.done:
        lines.append(f"attack {name}: {outcome} in {seconds:.2f} s, {size / 1e3:.1f} kB")
    for name, age in record.attacks.unanswered:
        lines.append(f"attack {name}: no answer after {age:.0f} s")
    return lines


def costs(
    usage: Usage,
    tabs: Played[list[Seen]],
    users: Played[Recorder],
    probe: Played[list[float]],
    speed: float,
) -> list[str]:
    """The lines on what the server and the load generator spent, and the machine."""
    return [
        f"server: peak memory {usage.peak_pss / 1e6:.0f} MB (PSS: shared libraries counted "
        f"once); peak RSS {usage.peak_rss / 1e6:.0f} MB (summed over processes; each one's: "
        f"{usage.breakdown()} MB); CPU {usage.cpu_percent:.0f} %; the machine's steal time "
        f"{usage.steal_percent:.0f} %",
        f"load generator: CPU {tabs.cpu_percent:.0f} % of a core for the tabs, "
        f"{users.cpu_percent:.0f} % for the users, {probe.cpu_percent:.0f} % for the probe; "
        f"machine load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; "
        f"its speed before the class: {SPEED_LOOP:,} steps of a Python loop in {speed:.2f} s",
    ]


def _pct(values: list[float], q: float) -> float:
    return values[min(len(values) - 1, int(len(values) * q / 100))] if values else 0.0


def _ms(seconds: float) -> str:
    return f"{seconds * 1000:.0f} ms"

"""What a server and its machine use, read from Linux's /proc: a process tree's CPU time
(s) and memory (bytes), the machine's steal time (%), and the speed of one of its cores.

A server's tree is its own process and its descendants: the bulk process and the page
processes count as the server's, as they would on the teacher's machine.
"""

from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path

CLOCK_TICKS = os.sysconf("SC_CLK_TCK")  # /proc's CPU times are in these, per second
SPEED_LOOP = 10_000_000  # steps of the loop that measures the machine's speed


def stat_fields(pid: int) -> list[str]:
    """The fields of /proc/``pid``/stat after the command's name (which may hold spaces and
    parentheses): state, parent, …; OSError if there is no such process."""
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()


def process_tree(pid: int) -> list[int]:
    """``pid`` and all its descendants, ``pid`` first."""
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


def rss_bytes(pid: int) -> int:
    """Resident memory of ``pid`` and its descendants, bytes."""
    return status_sum(pid, "VmRSS:") * 1024  # /proc gives kB


def pss_bytes(pid: int) -> int:
    """Proportional memory of ``pid`` and its descendants, bytes: each shared page (a
    library the processes share) counted once over them all, not once per process."""
    return status_sum(pid, "Pss:", file="smaps_rollup") * 1024


def peak_rss_bytes(pid: int) -> int:
    """The peak resident memory of ``pid`` alone (VmHWM), bytes."""
    return status_sum(pid, "VmHWM:", tree=False) * 1024


def status_sum(pid: int, key: str, tree: bool = True, file: str = "status") -> int:
    """The sum of one numeric field (its line starts with ``key``) of /proc/<pid>/``file``
    over ``pid`` and its descendants (or over ``pid`` alone, without ``tree``); a process
    that has gone counts 0."""
    total = 0
    for each in process_tree(pid) if tree else [pid]:
        with contextlib.suppress(OSError):
            for line in Path(f"/proc/{each}/{file}").read_text().splitlines():
                if line.startswith(key):
                    total += int(line.split()[1])
    return total


def machine_ticks() -> list[int]:
    """The machine's CPU time by kind (user, nice, system, idle, iowait, irq, softirq,
    steal), clock ticks since boot."""
    return [int(field) for field in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:9]]


def loop_seconds() -> float:
    """CPU seconds one core takes for SPEED_LOOP steps of a Python loop: a virtual machine's
    host may slow its cores without counting it as steal time, and every figure follows."""
    start = time.process_time()
    total = 0
    for step in range(SPEED_LOOP):
        total += step
    return time.process_time() - start


class Usage:
    """A server's peak memory and its CPU (its child processes' included) since this was
    made, and the machine's steal time (CPU taken by the host of a virtual machine), from
    samples of /proc."""

    def __init__(self, pid: int) -> None:
        self.pid = pid
        self.peak_rss = 0  # bytes, summed over the processes
        self.peak_pss = 0  # bytes, shared pages counted once
        self.peaks: dict[int, int] = {}  # each process's own peak (VmHWM), bytes
        self.start_cpu = cpu_seconds(pid)
        self.start_ticks = machine_ticks()
        self.start = time.monotonic()
        self.cpu_percent = 0.0  # of one core
        self.steal_percent = 0.0  # of the machine's CPU time

    def sample(self) -> None:
        """Read /proc once more: peaks kept, CPU and steal since the start."""
        self.peak_rss = max(self.peak_rss, rss_bytes(self.pid))
        self.peak_pss = max(self.peak_pss, pss_bytes(self.pid))
        for each in process_tree(self.pid):
            self.peaks[each] = max(self.peaks.get(each, 0), peak_rss_bytes(each))
        spent = cpu_seconds(self.pid) - self.start_cpu
        self.cpu_percent = 100 * spent / max(time.monotonic() - self.start, 1e-9)
        ticks = [now - then for now, then in zip(machine_ticks(), self.start_ticks, strict=True)]
        self.steal_percent = 100 * ticks[7] / max(sum(ticks), 1)

    def breakdown(self) -> str:
        """Each process's peak, MB: the server's first."""
        return ", ".join(f"{peak / 1e6:.0f}" for peak in self.peaks.values())

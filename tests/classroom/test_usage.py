"""Facts about what the classroom reads from /proc: a process tree, its CPU time and memory,
and the fields of /proc/<pid>/stat whatever the command's name."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager

from cartpole_ftc.classroom.usage import (
    Usage,
    cpu_seconds,
    process_tree,
    pss_bytes,
    rss_bytes,
    stat_fields,
)

# A child that names itself with spaces and parentheses, spends CPU_SECONDS of CPU, says
# so and waits until its stdin closes.
CPU_SECONDS = 0.3
CHILD = f"""
import sys, time
with open("/proc/self/comm", "w") as comm:
    comm.write("a) b (c")
while time.process_time() < {CPU_SECONDS}:
    pass
print("spent", flush=True)
sys.stdin.read()
"""


@contextmanager
def busy_child() -> Iterator[int]:
    """The pid of a running child that has spent CPU_SECONDS of CPU time."""
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    try:
        assert child.stdout is not None and child.stdout.readline() == "spent\n"
        yield child.pid
    finally:
        child.communicate()


def test_a_command_named_with_parentheses_still_gives_its_state_and_parent():
    with busy_child() as pid:
        state, parent = stat_fields(pid)[:2]
    assert state in "RS"  # running or sleeping on its stdin
    assert int(parent) == os.getpid()


def test_a_tree_holds_a_running_child_and_no_longer_the_child_once_it_is_gone():
    with busy_child() as pid:
        tree = process_tree(os.getpid())
        assert tree[0] == os.getpid() and pid in tree
    assert pid not in process_tree(os.getpid())


def test_a_tree_s_cpu_time_counts_its_child_s_and_its_shared_memory_once():
    before = cpu_seconds(os.getpid())
    with busy_child() as pid:
        assert cpu_seconds(pid) >= CPU_SECONDS - 0.02  # /proc counts in ticks of 10 ms
        assert cpu_seconds(os.getpid()) - before >= CPU_SECONDS - 0.02
        assert 0 < pss_bytes(os.getpid()) < rss_bytes(os.getpid())  # the child shares libraries


def test_usage_keeps_each_process_s_peak_memory_the_server_s_first():
    with busy_child() as pid:
        usage = Usage(os.getpid())
        usage.sample()
    assert next(iter(usage.peaks)) == os.getpid() and pid in usage.peaks
    assert usage.peak_pss > 0 and usage.peak_rss >= usage.peak_pss
    assert usage.cpu_percent >= 0 and 0 <= usage.steal_percent <= 100
    assert len(usage.breakdown().split(", ")) == len(usage.peaks)

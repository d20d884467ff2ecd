"""The bulk process: calls run in one child, in parallel, errors come back as raised, a lost
child is replaced, and the child never outlives the server, however the server ends."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

from cartpole_ftc.service.bulk_process import (
    BulkProcess,
    BulkProcessLostError,
    Packed,
    call_packed,
)
from tests.support.processes import running

from .support import wait_until


def stamped_nap(seconds: float) -> tuple[int, float, float]:
    """The process a call ran in, and when it began and ended (s, the epoch)."""
    start = time.time()
    time.sleep(seconds)
    return os.getpid(), start, time.time()


def marked(items: list) -> int:
    """Mark the list the call was given, and say how long it has grown."""
    items.append(None)
    return len(items)


@pytest.fixture
def bulk():
    process = BulkProcess()
    yield process
    process.close()


def test_a_call_runs_in_a_child_and_its_exception_is_raised_here(bulk: BulkProcess) -> None:
    assert bulk.run(divmod, (7, 2)) == (3, 1)
    assert bulk.pid not in (None, os.getpid())
    with pytest.raises(ValueError, match="invalid literal"):
        bulk.run(int, ("seven",))
    with pytest.raises(FileNotFoundError):  # the call's own OSError, not a lost process
        bulk.run(open, ("/nonexistent/file",))
    assert bulk.run(divmod, (9, 4)) == (2, 1)  # the same child serves on


def test_a_packed_argument_is_unpickled_once_in_the_child_not_once_a_call(
    bulk: BulkProcess,
) -> None:
    packed = Packed(list(range(100_000)))  # as a batch is, sent with each of its chunks
    assert [bulk.run(call_packed, (marked, packed)) for _ in range(3)] == [
        100_001,
        100_002,
        100_003,
    ]  # one object in the child, marked by each call; a copy a call would give 100_001
    assert call_packed(marked, packed) == 100_001  # here it is the object itself
    assert len(packed.value) == 100_001


def test_calls_from_two_threads_run_at_once_in_one_child(bulk: BulkProcess) -> None:
    bulk.run(os.getpid, ())  # started
    results: list[tuple[int, float, float]] = []
    threads = [
        threading.Thread(target=lambda: results.append(bulk.run(stamped_nap, (1.0,))))
        for _ in range(2)
    ]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(10)
    (one, start_1, end_1), (other, start_2, end_2) = results
    assert one == other == bulk.pid
    assert max(start_1, start_2) < min(end_1, end_2)  # they overlapped


def test_a_lost_child_fails_its_call_and_the_next_starts_another(bulk: BulkProcess) -> None:
    first = bulk.run(os.getpid, ())
    killer = threading.Timer(0.5, os.kill, (first, signal.SIGKILL))
    killer.start()
    with pytest.raises(BulkProcessLostError, match="retry after 1 s") as lost:
        bulk.run(time.sleep, (5,))
    assert lost.value.retry_after == 1
    second = bulk.run(os.getpid, ())
    assert second != first
    assert not running(first)


def test_a_child_lost_while_idle_is_replaced_before_the_next_call(bulk: BulkProcess) -> None:
    first = bulk.run(os.getpid, ())
    os.kill(first, signal.SIGKILL)
    wait_until(lambda: not bulk.alive, 5)  # all its threads gone: a zombie may still have some
    assert bulk.run(os.getpid, ()) not in (first, None)  # not a 503 for a call never sent


def test_a_closed_bulk_process_refuses_calls() -> None:
    bulk = BulkProcess()
    child = bulk.run(os.getpid, ())
    bulk.close()
    wait_until(lambda: not running(child), 5)
    with pytest.raises(BulkProcessLostError, match="closed"):
        bulk.run(os.getpid, ())


@pytest.mark.parametrize("how", [signal.SIGKILL, signal.SIGTERM])
def test_the_child_ends_with_its_parent_however_it_ends(how: signal.Signals) -> None:
    parent = subprocess.Popen(
        [
            sys.executable,
            "-c",
            textwrap.dedent(
                """
                import os, time
                from cartpole_ftc.service.bulk_process import BulkProcess
                bulk = BulkProcess()  # held: a manager collected ends its process
                print(bulk.run(os.getpid, ()), flush=True)
                time.sleep(60)
                """
            ),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        child = int(parent.stdout.readline())
        assert running(child)
        parent.send_signal(how)
        parent.wait(10)
        wait_until(lambda: not running(child), 5)
    finally:
        parent.kill()
        parent.wait()

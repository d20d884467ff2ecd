"""The local executor: order, progress, cancellation and a borrowed pool."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from cartpole_ftc.executors import CancelledError, LocalExecutor, Progress


def square(x: int) -> int:
    return x * x


def slow(x: float) -> float:
    time.sleep(x)
    return x


def test_results_come_in_the_items_order_whatever_finishes_first():
    executor = LocalExecutor(workers=2)
    try:
        assert executor.map(slow, [0.05, 0.0, 0.02, 0.0]) == [0.05, 0.0, 0.02, 0.0]
    finally:
        executor.close()


def test_on_done_is_called_once_per_item():
    seen: list[tuple[int, int]] = []
    executor = LocalExecutor(workers=2)
    try:
        executor.map(square, range(10), on_done=lambda i, r: seen.append((i, r)))
    finally:
        executor.close()
    assert sorted(seen) == [(i, i * i) for i in range(10)]


def test_cancel_stops_before_the_remaining_items_start():
    cancel = threading.Event()
    started: list[int] = []

    def work(i: int) -> int:
        started.append(i)
        if i == 1:
            cancel.set()
        time.sleep(0.01)
        return i

    executor = LocalExecutor(workers=1)
    try:
        with pytest.raises(CancelledError):
            executor.map(work, range(100), cancel=cancel)
    finally:
        executor.close()
    assert len(started) <= 3


def test_a_borrowed_submit_runs_every_item_there():
    threads: set[str] = set()

    def where(i: int) -> int:
        threads.add(threading.current_thread().name)
        return i

    with ThreadPoolExecutor(2, thread_name_prefix="borrowed") as pool:
        executor = LocalExecutor(workers=2, submit=pool.submit)
        assert executor.map(where, range(8)) == list(range(8))
    assert threads and all(name.startswith("borrowed") for name in threads)


def test_an_error_in_an_item_is_raised_to_the_caller():
    executor = LocalExecutor(workers=2)
    try:
        with pytest.raises(ZeroDivisionError):
            executor.map(lambda x: 1 / x, [1, 0, 2])
    finally:
        executor.close()


def test_progress_reports_fraction_and_eta():
    progress = Progress(total=4)
    assert progress.eta is None
    progress.done = 2
    assert progress.fraction == 0.5
    assert progress.eta is not None and progress.eta >= 0

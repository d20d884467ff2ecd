"""The fair worker pool: per-client queues served in turn, per-client limits, cancellation,
jobs that hold their place until their calls end, and 503-worthy errors at shutdown."""

from __future__ import annotations

import asyncio
import os
import sys
import threading
import time
from concurrent.futures import Future, wait
from functools import partial

import pytest

from cartpole_ftc.executors import CancelledError, LocalExecutor
from cartpole_ftc.service.bulk_process import BulkProcess
from cartpole_ftc.service.pool import (
    ClientBusyError,
    ClientQueueFullError,
    FairPool,
    PoolClosedError,
    PoolFullError,
)
from tests.support.processes import running

from .support import wait_until

pytestmark = pytest.mark.anyio


class Gate:
    """Holds the pool's workers until opened, and records the order calls ran in."""

    def __init__(self) -> None:
        self.opened = threading.Event()
        self.order: list[str] = []
        self.lock = threading.Lock()

    def hold(self) -> None:
        self.opened.wait(10)

    def record(self, label: str) -> str:
        with self.lock:
            self.order.append(label)
        return label


def occupy(pool: FairPool, gate: Gate) -> list[Future]:
    """Put one held call on every worker (client "holder") and wait until all run."""
    started = threading.Barrier(pool.workers + 1)

    def held() -> None:
        started.wait(5)
        gate.hold()

    futures = [pool.submit("holder", held) for _ in range(pool.workers)]
    started.wait(5)
    return futures


def test_calls_run_on_the_pools_worker_threads() -> None:
    pool = FairPool(workers=2)
    try:
        name = pool.submit("a", lambda: threading.current_thread().name).result(5)
    finally:
        pool.shutdown()
    assert name.startswith("cartpole-ftc-worker")


def own_niceness() -> int:
    """The calling thread's niceness (Linux gives each thread its own)."""
    return os.getpriority(os.PRIO_PROCESS, threading.get_native_id())


def where_and_how_nice() -> tuple[int, int]:
    """The calling process and its thread's niceness (a bulk call: module-level)."""
    return os.getpid(), own_niceness()


def test_bulk_calls_run_in_the_nicer_bulk_process_and_others_here() -> None:
    # The event loop, the page's frames and the calls someone waits for keep this process's
    # interpreter and get the cores first when they are short; bulk work takes what is left.
    server = own_niceness()
    pool = FairPool(workers=2, bulk=BulkProcess(nice=5))
    try:
        bulk = {pool.submit("a", where_and_how_nice, bulk=True).result(30) for _ in range(4)}
        watched = {pool.submit("a", where_and_how_nice).result(5) for _ in range(4)}
    finally:
        pool.shutdown()
    [(child, niceness)] = bulk
    assert child != os.getpid()
    if sys.platform.startswith("linux"):
        assert niceness == min(server + 5, 19)
    assert watched == {(os.getpid(), server)}
    assert own_niceness() == server  # the caller's own priority is left alone


def test_without_a_bulk_process_bulk_calls_share_the_workers() -> None:
    pool = FairPool(workers=1)
    try:
        bulk = pool.submit("a", lambda: threading.current_thread().name, bulk=True).result(5)
    finally:
        pool.shutdown()
    assert bulk == "cartpole-ftc-worker-0"


def test_a_watched_call_does_not_wait_for_bulk_calls() -> None:
    pool = FairPool(workers=1, bulk=BulkProcess())
    try:
        pool.submit("bulk", os.getpid, bulk=True).result(30)  # the bulk process started
        held = [pool.submit("bulk", time.sleep, 3, bulk=True) for _ in range(3)]
        alone = pool.submit("someone", lambda: "done").result(2)  # the bulk lane is held
        assert alone == "done"
        assert not any(future.done() for future in held)
    finally:
        pool.shutdown()


def test_shutdown_ends_the_bulk_process() -> None:
    bulk = BulkProcess()
    pool = FairPool(workers=1, bulk=bulk)
    child = pool.submit("a", os.getpid, bulk=True).result(30)
    pool.shutdown()
    assert bulk.pid is None
    wait_until(lambda: not running(child), 5)


def test_clients_are_served_in_turn_not_first_come_first_served() -> None:
    pool = FairPool(workers=1)
    gate = Gate()
    try:
        held = occupy(pool, gate)
        futures = [pool.submit("a", gate.record, f"a{i}") for i in range(4)]
        futures += [pool.submit("b", gate.record, f"b{i}") for i in range(2)]
        futures += [pool.submit("c", gate.record, "c0")]
        gate.opened.set()
        wait(held + futures, timeout=5)
    finally:
        pool.shutdown()
    assert gate.order == ["a0", "b0", "c0", "a1", "b1", "a2", "a3"]


def test_a_client_with_many_queued_jobs_delays_another_by_the_running_calls_only() -> None:
    # Ten long jobs of one client, two calls each in flight as a batch keeps them, then one
    # call of another client: at most the calls already running go before it.
    pool = FairPool(workers=2, client_queue=100)
    gate = Gate()
    started: list[str] = []

    def chunk(label: str) -> None:
        started.append(label)
        time.sleep(0.005)

    try:
        held = occupy(pool, gate)
        batches = [pool.submit("a", chunk, f"a{i}") for i in range(20)]
        gate.opened.set()
        while len(started) < 3:
            time.sleep(0.001)
        neighbour = pool.submit("b", chunk, "b")
        position = len(started)
        neighbour.result(5)
        wait(held + batches, timeout=10)
    finally:
        pool.shutdown()
    assert started.index("b") - position <= pool.workers
    assert len(started) == 21


def test_submit_is_safe_from_many_threads() -> None:
    pool = FairPool(workers=2, client_queue=1000)
    futures: list[Future] = []
    lock = threading.Lock()

    def submit_many(client: str) -> None:
        for i in range(200):
            future = pool.submit(client, pow, i, 2)
            with lock:
                futures.append(future)

    threads = [threading.Thread(target=submit_many, args=(f"c{n}",)) for n in range(4)]
    try:
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        results = sorted(future.result(5) for future in futures)
    finally:
        pool.shutdown()
    assert results == sorted(i * i for i in range(200) for _ in range(4))


def test_a_full_client_queue_refuses_that_client_only_naming_its_limit() -> None:
    pool = FairPool(workers=1, client_queue=3, retry_after=7)
    gate = Gate()
    try:
        held = occupy(pool, gate)
        queued = [pool.submit("10.0.0.1", gate.record, "x") for _ in range(3)]
        with pytest.raises(ClientQueueFullError) as refused:
            pool.submit("10.0.0.1", gate.record, "x")
        assert isinstance(refused.value, PoolFullError)
        assert refused.value.retry_after == 7
        assert "10.0.0.1" in str(refused.value)
        assert "3 calls" in str(refused.value)
        assert "CARTPOLE_FTC_MAX_CLIENT_QUEUE" in str(refused.value)
        other = pool.submit("10.0.0.2", gate.record, "y")  # a neighbour is not refused
        gate.opened.set()
        wait([*held, *queued, other], timeout=5)
    finally:
        pool.shutdown()
    assert other.result() == "y"


def test_a_cancelled_waiting_call_gives_its_place_back_and_never_runs() -> None:
    pool = FairPool(workers=1, client_queue=1)
    gate = Gate()
    try:
        held = occupy(pool, gate)
        doomed = pool.submit("a", gate.record, "doomed")
        assert doomed.cancel()
        assert pool.waiting("a") == 0
        kept = pool.submit("a", gate.record, "kept")  # the place is free again
        gate.opened.set()
        wait([*held, kept], timeout=5)
    finally:
        pool.shutdown()
    assert gate.order == ["kept"]


def test_a_cancelled_waiting_call_ends_a_wait_for_it_at_once() -> None:
    # concurrent.futures.wait counts a cancelled future done only once it has been told it
    # will never run; a job's executor waits so for the chunks it cancels when it stops.
    pool = FairPool(workers=1)
    gate = Gate()
    try:
        held = occupy(pool, gate)
        doomed = pool.submit("a", gate.record, "doomed")
        assert doomed.cancel()
        done, pending = wait([doomed], timeout=2)
        assert (done, pending) == ({doomed}, set())
        gate.opened.set()
        wait(held, timeout=5)
    finally:
        pool.shutdown()
    assert gate.order == []


def test_a_job_cancelled_while_its_chunks_wait_for_busy_workers_stops_at_once() -> None:
    # A job's chunks queued behind others' work, then the job cancelled (a DELETE, or the
    # app stopping): its executor drops them and must not wait for them forever.
    pool = FairPool(workers=1)
    gate = Gate()
    executor = LocalExecutor(2, submit=partial(pool.submit, "job"))
    cancel = threading.Event()
    try:
        held = occupy(pool, gate)
        threading.Timer(0.2, cancel.set).start()
        started = time.monotonic()
        with pytest.raises(CancelledError):
            executor.map(gate.record, ["a", "b", "c"], cancel=cancel)
        assert time.monotonic() - started < 5
        gate.opened.set()
        wait(held, timeout=5)
    finally:
        gate.opened.set()
        pool.shutdown()
    assert gate.order == []


def test_shutdown_fails_waiting_calls_with_pool_closed_and_lets_running_ones_finish() -> None:
    pool = FairPool(workers=1)
    gate = Gate()
    (running,) = occupy(pool, gate)
    waiting = pool.submit("a", gate.record, "never")
    closer = threading.Thread(target=pool.shutdown)
    closer.start()
    with pytest.raises(PoolClosedError):
        waiting.result(5)
    gate.opened.set()
    closer.join(5)
    assert running.done() and running.exception() is None
    assert gate.order == []
    with pytest.raises(PoolClosedError):
        pool.submit("a", gate.record, "late")


async def test_a_client_at_its_job_limit_is_refused_others_are_admitted() -> None:
    pool = FairPool(workers=1, client_jobs=2, retry_after=3)
    release = threading.Event()
    held = [asyncio.create_task(pool.run("a", release.wait, 10)) for _ in range(2)]
    await asyncio.sleep(0.05)
    try:
        with pytest.raises(ClientBusyError) as refused:
            await pool.run("a", time.sleep, 0)
        assert refused.value.retry_after == 3
        assert "CARTPOLE_FTC_MAX_CLIENT_JOBS" in str(refused.value)
        neighbour = asyncio.create_task(pool.run("b", lambda: "served"))
        await asyncio.sleep(0.05)
        release.set()
        assert await neighbour == "served"
        assert await pool.run("a", lambda: 1, limited=False) == 1
    finally:
        release.set()
        await asyncio.gather(*held)
        pool.shutdown()
    assert pool.in_flight == 0


async def test_a_cancelled_job_keeps_its_place_until_its_call_finishes() -> None:
    pool = FairPool(workers=1)
    release = threading.Event()
    job = asyncio.create_task(pool.run("a", release.wait, 10))
    await asyncio.sleep(0.05)
    job.cancel()
    await asyncio.sleep(0.05)
    assert pool.jobs == {"a": 1}  # the thread still runs: the place stays taken
    release.set()
    await asyncio.sleep(0.05)
    assert pool.in_flight == 0
    pool.shutdown()


async def test_cancelling_a_job_drops_its_calls_not_started() -> None:
    pool = FairPool(workers=1)
    release = threading.Event()
    started = []
    blocker = asyncio.create_task(pool.run("other", release.wait, 10))
    await asyncio.sleep(0.05)
    queued = asyncio.create_task(pool.run("a", started.append, "queued"))
    await asyncio.sleep(0.05)
    queued.cancel()
    await asyncio.sleep(0.05)
    assert pool.waiting("a") == 0
    release.set()
    await blocker
    await asyncio.sleep(0.05)
    assert started == []
    assert pool.in_flight == 0
    pool.shutdown()


async def test_map_keeps_order_and_a_bounded_window() -> None:
    pool = FairPool(workers=2)
    running, peak = 0, 0
    lock = threading.Lock()

    def square(x: int) -> int:
        nonlocal running, peak
        with lock:
            running += 1
            peak = max(peak, running)
        time.sleep(0.002)
        with lock:
            running -= 1
        return x * x

    async with pool.job("a") as job:
        squares = await job.map(square, range(40), window=2)
    pool.shutdown()
    assert squares == [x * x for x in range(40)]
    assert peak <= 2
    assert pool.in_flight == 0


async def test_an_error_in_a_call_reaches_the_caller_and_frees_the_place() -> None:
    pool = FairPool(workers=1)
    with pytest.raises(ZeroDivisionError):
        await pool.run("a", lambda: 1 / 0)
    assert pool.in_flight == 0
    assert await pool.run("a", lambda: 2) == 2
    pool.shutdown()


async def test_a_job_after_shutdown_is_refused_as_closed() -> None:
    pool = FairPool(workers=1)
    pool.shutdown()
    with pytest.raises(PoolClosedError):
        await pool.run("a", lambda: 1)

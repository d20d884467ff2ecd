"""The bounded worker pool: admission, 503 when full, slots held until work has finished."""

from __future__ import annotations

import asyncio
import threading
import time

import pytest

from cartpole_ftc.service.jobs import JobPool, PoolFullError

pytestmark = pytest.mark.anyio


async def test_a_call_runs_on_a_worker_thread_not_the_loop() -> None:
    pool = JobPool(workers=2, max_pending=0)
    try:
        name = await pool.run(lambda: threading.current_thread().name)
    finally:
        pool.shutdown()
    assert name.startswith("cartpole-ftc-worker")


async def test_it_admits_workers_plus_pending_jobs_then_refuses() -> None:
    pool = JobPool(workers=2, max_pending=3, retry_after=7)
    release = threading.Event()
    held = [asyncio.create_task(pool.run(release.wait, 10)) for _ in range(5)]
    await asyncio.sleep(0.05)
    try:
        assert pool.in_flight == 5
        with pytest.raises(PoolFullError) as refused:
            await pool.run(time.sleep, 0)
        assert refused.value.retry_after == 7
    finally:
        release.set()
        await asyncio.gather(*held)
        pool.shutdown()
    assert pool.in_flight == 0


async def test_a_waiting_job_gets_the_next_free_slot() -> None:
    pool = JobPool(workers=1, max_pending=0)
    release = threading.Event()
    blocker = asyncio.create_task(pool.run(release.wait, 10))
    await asyncio.sleep(0.05)
    waiter = asyncio.create_task(pool.run(lambda: "ran", wait=True))
    await asyncio.sleep(0.05)
    assert not waiter.done()
    release.set()
    assert await waiter == "ran"
    await blocker
    pool.shutdown()


async def test_a_cancelled_job_keeps_its_slot_until_its_call_finishes() -> None:
    pool = JobPool(workers=1, max_pending=0)
    release = threading.Event()
    job = asyncio.create_task(pool.run(release.wait, 10))
    await asyncio.sleep(0.05)
    job.cancel()
    await asyncio.sleep(0.05)
    assert pool.in_flight == 1  # the thread still runs: the slot stays taken
    release.set()
    await asyncio.sleep(0.05)
    assert pool.in_flight == 0
    pool.shutdown()


async def test_cancelling_drops_calls_not_started() -> None:
    pool = JobPool(workers=1, max_pending=5)
    release = threading.Event()
    started = []
    blocker = asyncio.create_task(pool.run(release.wait, 10))
    await asyncio.sleep(0.05)
    queued = asyncio.create_task(pool.run(started.append, "queued"))
    await asyncio.sleep(0.05)
    queued.cancel()
    await asyncio.sleep(0.05)
    assert pool.in_flight == 1
    release.set()
    await blocker
    await asyncio.sleep(0.05)
    assert started == []
    assert pool.in_flight == 0
    pool.shutdown()


async def test_map_keeps_order_and_a_bounded_window() -> None:
    pool = JobPool(workers=2, max_pending=0)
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

    async with pool.job() as job:
        squares = await job.map(square, range(40), window=2)
    pool.shutdown()
    assert squares == [x * x for x in range(40)]
    assert peak <= 2
    assert pool.in_flight == 0


async def test_an_error_in_a_call_reaches_the_caller_and_frees_the_slot() -> None:
    pool = JobPool(workers=1, max_pending=0)
    with pytest.raises(ZeroDivisionError):
        await pool.run(lambda: 1 / 0)
    assert pool.in_flight == 0
    assert await pool.run(lambda: 2) == 2
    pool.shutdown()

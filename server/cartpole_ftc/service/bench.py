"""Benchmark of the service under load: ``python -m cartpole_ftc.service.bench``.

Starts ``serve`` (the API alone) in a process of its own on a free loopback port, posts a
batch of 1,000 ``scenario-1`` runs (40 s each) and, while it executes, times
``GET /api/health`` every 20 ms (goal: every answer < 100 ms). Needs httpx (the test extra).
"""

from __future__ import annotations

import argparse
import asyncio
import os
import signal
import socket
import statistics
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import httpx


@contextmanager
def server_process(**limits: Any) -> Iterator[str]:
    """``serve`` (the API alone) in a process of its own on a free loopback port; yields
    ``http://host:port`` once it answers. ``limits`` become CARTPOLE_FTC_* variables."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    env = {**os.environ, **{f"CARTPOLE_FTC_{k.upper()}": str(v) for k, v in limits.items()}}
    code = (
        f"from cartpole_ftc.service.server import serve; serve('127.0.0.1', {port}, viewer=False)"
    )
    process = subprocess.Popen([sys.executable, "-c", code], env=env)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while not _answers(url):
            if process.poll() is not None:
                raise RuntimeError(f"the server exited with {process.returncode}")
            if time.monotonic() > deadline:
                raise RuntimeError("the server did not answer within 60 s")
            time.sleep(0.1)
        yield url
    finally:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def _answers(url: str) -> bool:
    try:
        return httpx.get(f"{url}/api/health", timeout=1).status_code == 200
    except httpx.HTTPError:
        return False


async def health_during_batch(url: str, runs: int) -> tuple[list[float], float]:
    """(latencies in s of the health answers received while the batch ran, batch wall time)."""
    grid = {"initial_state.theta": [0.1 + 0.9 * i / max(runs - 1, 1) for i in range(runs)]}
    body = {"base": {"preset": "scenario-1"}, "grid": grid}
    async with httpx.AsyncClient(base_url=url, timeout=300) as client:
        start = time.perf_counter()
        batch = asyncio.create_task(client.post("/api/batch", json=body))
        await asyncio.sleep(0.2)  # the batch is under way
        latencies = []
        while not batch.done():
            sent = time.perf_counter()
            response = await client.get("/api/health")
            if batch.done():
                break  # this answer may have come after the batch: it proves nothing
            response.raise_for_status()
            latencies.append(time.perf_counter() - sent)
            await asyncio.sleep(0.02)
        (await batch).raise_for_status()
        return latencies, time.perf_counter() - start


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its numbers."""
    parser = argparse.ArgumentParser(prog="python -m cartpole_ftc.service.bench")
    parser.add_argument("--runs", type=int, default=1000, help="runs in the batch")
    args = parser.parse_args(argv)
    with server_process() as url:
        latencies, elapsed = asyncio.run(health_during_batch(url, args.runs))
    ms = sorted(1e3 * s for s in latencies)
    print(
        f"batch of {args.runs} scenario-1 runs: {elapsed:.2f} s; GET /api/health meanwhile: "
        f"{len(ms)} answers, median {statistics.median(ms):.1f} ms, "
        f"p95 {ms[int(0.95 * (len(ms) - 1))]:.1f} ms, max {ms[-1]:.1f} ms   [goal < 100 ms]"
    )


if __name__ == "__main__":
    main()

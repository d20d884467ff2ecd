"""The service's health answers timed while a batch executes on it: what the service
benchmark reports and the load test checks (the loop stays free during a batch)."""

from __future__ import annotations

import asyncio
import time

import httpx

PROBE_PERIOD = 0.02  # s between an answer and the next probe


async def health_during_batch(url: str, runs: int) -> tuple[list[float], float]:
    """(latencies in s of the health answers received while a batch of ``runs``
    ``scenario-1`` runs executed on the server at ``url``, the batch's wall time in s)."""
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
            await asyncio.sleep(PROBE_PERIOD)
        (await batch).raise_for_status()
        return latencies, time.perf_counter() - start

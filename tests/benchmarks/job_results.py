"""Benchmark of serving a large job result: ``python -m tests.benchmarks.job_results
[--mb 129] [--readers 4]``.

Puts a finished batch job with a result of about ``--mb`` MB of JSON in a fresh job store,
starts ``serve`` (the API alone) on it in a process of its own, and has ``--readers``
clients (curl) read the result at once (``GET /api/jobs/{id}`` with its token) while
``GET /api/health`` is timed every 20 ms (goal: every answer < 100 ms, the result streamed
from a worker thread and never whole in memory). Prints the health answers' median, p95
and max, the readers' wall time and the server's peak memory growth (VmHWM), and, for
comparison on a shared machine, the same answers before the readers start.
"""

from __future__ import annotations

import asyncio
import json
import statistics
import tempfile
import time
from pathlib import Path

import httpx

from cartpole_ftc.classroom.server import server_process
from cartpole_ftc.jobs.owner import new_token, token_hash
from cartpole_ftc.jobs.store import JobStore
from cartpole_ftc.service.background import STORE_FILE
from tests.benchmarks.arguments import benchmark_parser
from tests.support.health import PROBE_PERIOD

RUN = {  # one run's summary with a trajectory of 1,000 samples: about 130 kB of JSON
    "overrides": {"controller.gamma": 0.5},
    "status": "converged",
    "reason": None,
    "metrics": {"settling_time": 3.2},
    "trajectory": {"t": [i * 0.0123456789 for i in range(1000)]},
}


def stored_result(folder: Path, mb: float) -> tuple[str, str]:
    """A done job whose result is about ``mb`` MB, in the store of ``folder``: (id, token)."""
    run = json.dumps(RUN)
    runs = max(1, int(mb * 1e6 / len(run)))
    result = f'{{"count":{runs},"runs":[{",".join([run] * runs)}]}}'
    store = JobStore(folder / STORE_FILE)
    token = new_token()
    job_id = store.add("batch", "{}", total=runs, client="127.0.0.1", owner=token_hash(token)).id
    store.start(job_id)
    store.finish(job_id, "done", done=runs, result=result)
    store.close()
    return job_id, token


async def probed(url: str, count: int = 50) -> list[float]:
    """``count`` health latencies in s, with nothing else asked of the server."""
    async with httpx.AsyncClient(base_url=url, timeout=60) as client:
        latencies = []
        for _ in range(count):
            sent = time.perf_counter()
            (await client.get("/api/health")).raise_for_status()
            latencies.append(time.perf_counter() - sent)
            await asyncio.sleep(PROBE_PERIOD)
        return latencies


def spread(latencies: list[float]) -> str:
    """Median, p95 and max of latencies in s, in ms."""
    ms = sorted(1e3 * s for s in latencies)
    return (
        f"{len(ms)} answers, median {statistics.median(ms):.1f} ms, "
        f"p95 {ms[int(0.95 * (len(ms) - 1))]:.1f} ms, max {ms[-1]:.1f} ms"
    )


async def read_while_probing(url: str, job_id: str, token: str, readers: int) -> tuple:
    """(health latencies in s while the readers read, the readers' wall time in s, bytes
    each read). The readers are curl processes, so that reading hundreds of MB does not
    slow this process's own probes."""
    command = ["curl", "-sf", "-o", "/dev/null", "-w", "%{size_download}"]
    command += ["-H", f"X-Job-Token: {token}", f"{url}/api/jobs/{job_id}"]
    async with httpx.AsyncClient(base_url=url, timeout=600) as client:
        start = time.perf_counter()
        processes = [
            await asyncio.create_subprocess_exec(*command, stdout=asyncio.subprocess.PIPE)
            for _ in range(readers)
        ]
        reading = asyncio.gather(*(process.communicate() for process in processes))
        latencies = []
        while not reading.done():
            sent = time.perf_counter()
            (await client.get("/api/health")).raise_for_status()
            if not reading.done():
                latencies.append(time.perf_counter() - sent)
            await asyncio.sleep(PROBE_PERIOD)
        outputs = await reading
        if any(process.returncode for process in processes):
            raise SystemExit("a reader failed")
        return latencies, time.perf_counter() - start, int(outputs[0][0])


def peak_kb(pid: int) -> int:
    """The process's peak resident memory, kB (VmHWM)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1])
    return 0


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its numbers."""
    parser = benchmark_parser("tests.benchmarks.job_results", __doc__)
    parser.add_argument("--mb", type=float, default=129.0, help="the result's size, MB (129)")
    parser.add_argument("--readers", type=int, default=4, help="clients reading it (4)")
    args = parser.parse_args(argv)
    if args.mb <= 0 or args.readers < 1:
        parser.error("--mb must be positive and --readers 1 or more")
    with tempfile.TemporaryDirectory() as folder:
        job_id, token = stored_result(Path(folder), args.mb)
        env = {
            "CARTPOLE_FTC_DATA_DIR": folder,
            "CARTPOLE_FTC_JOB_STORE_MAX_MB": str(4 * args.mb),
            "CARTPOLE_FTC_JOB_CLIENT_STORE_MB": str(2 * args.mb),
        }
        with server_process(env, viewer=False) as served:
            idle = asyncio.run(probed(served.url))
            before = peak_kb(served.process.pid)
            probe = read_while_probing(served.url, job_id, token, args.readers)
            latencies, elapsed, size = asyncio.run(probe)
            grown = peak_kb(served.process.pid) - before
    if not latencies:
        raise SystemExit("the readers were done before health was asked")
    print(
        f"{args.readers} readers of a {size / 1e6:.0f} MB result: {elapsed:.2f} s; server peak "
        f"memory +{grown / 1024:.0f} MB; GET /api/health meanwhile: {spread(latencies)}   "
        f"[goal < 100 ms]; before, idle: {spread(idle)}"
    )


if __name__ == "__main__":
    main()

"""A classroom under load: ``python -m cartpole_ftc.service.classroom``.

Starts the whole app (or targets ``--url``, with ``--pid`` for its memory and CPU) and
plays, for ``--seconds``, a class at once, each member from an address of its own on the
loopback network (127.0.x.y), so that the server sees them as distinct clients:

- ``--tabs`` (50) tabs of the 3D page, spoken as viser's websocket protocol (msgpack +
  zstd) instead of browsers: each presses Run and counts its *pose updates* (the messages
  that move the cart);
- ``--users`` (10) REST users, each simulating a preset in a loop;
- one abusive client doing the attacks of a bad student, each timed with its answer's
  size: a body of a million gains, a batch of 100,000 runs, a 1 MB websocket message, a
  100 MB header, websockets from a foreign origin, ten maximal batches at once, and (from
  a second address) ten legal batches at once whose trajectories weigh ~100 MB each;
- a health probe every 50 ms.

The tabs, the users (REST and abusive) and the probe are three processes, so that none
delays another's measurement; they share the server's cores as equals. It prints the tabs'
pose rates (min / median), health latency (p50 / p99 / max), each REST user's latencies
and 503s, each attack's outcome, the server's peak RSS (and each process's) and CPU, the
machine's steal time and speed, and the load generator's own CPU.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import multiprocessing
import os
import socket
import statistics
import subprocess
import sys
import time
from collections.abc import Awaitable, Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TypeVar

import httpx
import msgspec
import zstandard
from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed, InvalidHandshake, InvalidStatus
from websockets.typing import Origin

from cartpole_ftc.viewer.tabclient import CAMERA, SUBPROTOCOL, decode_window, press
from cartpole_ftc.viewer.tabsbench import (
    cpu_seconds,
    peak_rss_bytes,
    process_tree,
    pss_bytes,
    rss_bytes,
)

T = TypeVar("T")

POSE_MESSAGES = {"SetPositionMessage", "SetOrientationMessage"}
HEALTH_PERIOD = 0.05  # s between two health probes
SPEED_LOOP = 10_000_000  # steps of the loop that measures the machine's speed
SETTLE = 2.0  # s from a tab's Run button arriving to its first press
IDLE_RATE = 5.0  # pose updates/s below which a tab is not playing
WARMUP = 8.0  # s from the start to the window: member processes up, the tabs' pages built
ANSWER_WAIT = 30.0  # s after the window for answers under way
JSON = {"content-type": "application/json"}
ATTACKER = "127.0.9.9"
ACCOMPLICE = "127.0.9.10"
HEAVY_ANSWERS = 10  # at once
MAXIMAL_BATCH = {"base": {"duration": 40.0}, "grid": {"initial_state.x": [0.5] * 10_000}}
HEAVY_ANSWER = {  # ~1 kB asking for ~500,000 samples of trajectories
    "base": {"duration": 10.0, "output_period": 0.001},
    "grid": {"controller.gamma": [1.0 + i / 100 for i in range(49)]},
    "include_trajectories": True,
}


def address(group: int, index: int) -> str:
    """The loopback address of member ``index`` of a group (tabs 1, users 2)."""
    return f"127.0.{group}.{index + 1}"


@dataclass
class Recorder:
    """What the class saw: health latencies, REST outcomes per user, attack outcomes."""

    health: list[float] = field(default_factory=list)
    rest: dict[str, list[tuple[int, float]]] = field(default_factory=dict)
    attacks: list[tuple[str, str, float, int]] = field(default_factory=list)
    pending: dict[int, tuple[str, float]] = field(default_factory=dict)  # attacks under way
    unanswered: list[tuple[str, float]] = field(default_factory=list)  # (name, s waited)


@dataclass
class Tab:
    """One tab: its pose updates' times and why it ended, if it did."""

    poses: list[float] = field(default_factory=list)
    failure: str | None = None

    def rate(self, start: float, end: float) -> float:
        return sum(1 for t in self.poses if start <= t < end) / (end - start)


async def play_tab(ws_url: str, origin: str, source: str, tab: Tab, stop: asyncio.Event) -> None:
    """Open the page's websocket as ``source``, press Run, count pose updates until stopped."""
    try:
        async with connect(
            ws_url,
            subprotocols=[SUBPROTOCOL],
            origin=Origin(origin),
            max_size=None,
            compression=None,
            open_timeout=60,
            local_addr=(source, 0),
        ) as ws:
            await ws.send(msgspec.msgpack.encode(CAMERA))
            decompressor = zstandard.ZstdDecompressor()
            pressed, shown, run = 0.0, 0.0, None
            reader = asyncio.ensure_future(ws.recv())
            waiter = asyncio.ensure_future(stop.wait())
            while not stop.is_set():
                done, _ = await asyncio.wait(
                    {reader, waiter}, timeout=0.5, return_when="FIRST_COMPLETED"
                )
                if waiter in done:
                    break
                now = time.monotonic()
                if reader in done:
                    messages = _window(reader.result(), decompressor)
                    reader = asyncio.ensure_future(ws.recv())
                    if run is None:
                        run = next((m["uuid"] for m in messages if _is_run_button(m)), None)
                        shown = now
                    if any(m.get("type") in POSE_MESSAGES for m in messages):
                        tab.poses.append(now)
                # Run is pressed once the page has settled (a press while it is still being
                # built is lost), and again whenever poses have slowed below IDLE_RATE for
                # 2 s (the run has ended, or a press was lost).
                recent = sum(1 for t in tab.poses[-100:] if now - t < 2) / 2
                idle = recent < IDLE_RATE
                if run is not None and now - shown > SETTLE and now - pressed > 4 and idle:
                    await ws.send(press(run))
                    pressed = now
            reader.cancel()
            waiter.cancel()
    except (OSError, InvalidHandshake, ConnectionClosed, TimeoutError) as error:
        tab.failure = f"{type(error).__name__}: {error}"[:120]


def _window(raw: Any, decompressor: zstandard.ZstdDecompressor) -> list[dict]:
    """The messages of one server message; none for a text or truncated one."""
    if not isinstance(raw, bytes) or len(raw) < 16:
        return []
    return decode_window(raw, decompressor)


def _is_run_button(message: dict) -> bool:
    props = message.get("props")
    return (
        message.get("type") == "GuiButtonMessage"
        and isinstance(props, dict)
        and props.get("label") == "Run"
    )


async def probe_health(url: str, record: Recorder, stop: asyncio.Event) -> None:
    """GET /api/health every HEALTH_PERIOD s; a probe unanswered in 10 s counts as 10 s."""
    transport = httpx.AsyncHTTPTransport(local_address="127.0.8.1")
    async with httpx.AsyncClient(transport=transport, timeout=10) as client:
        while not stop.is_set():
            start = time.monotonic()
            with contextlib.suppress(httpx.HTTPError):
                await client.get(url + "/api/health")
            record.health.append(time.monotonic() - start)
            await asyncio.sleep(HEALTH_PERIOD)


async def rest_user(url: str, source: str, record: Recorder, stop: asyncio.Event) -> None:
    """Simulate scenario-1 (40 s, 40,000 steps) again and again, a second apart."""
    outcomes = record.rest.setdefault(source, [])
    transport = httpx.AsyncHTTPTransport(local_address=source)
    async with httpx.AsyncClient(transport=transport, timeout=60) as client:
        while not stop.is_set():
            start = time.monotonic()
            try:
                answer = await client.post(url + "/api/simulate", json={"preset": "scenario-1"})
                status = answer.status_code
            except httpx.HTTPError:
                status = 0
            outcomes.append((status, time.monotonic() - start))
            await asyncio.sleep(1.0)


async def attack(record: Recorder, name: str, action: Callable[[], Awaitable[tuple[str, int]]]):
    """Run one attack; record its outcome, seconds and answer size."""
    start = time.monotonic()
    key = id(action)
    record.pending[key] = (name, start)
    try:
        outcome, size = await action()
    except Exception as error:  # an attack may end in any way; the record says how
        outcome, size = f"{type(error).__name__}", 0
    finally:
        record.pending.pop(key, None)
    record.attacks.append((name, outcome, time.monotonic() - start, size))


async def abuse(url: str, record: Recorder, stop: asyncio.Event) -> None:
    """The bad student's attacks, one after another, while ten maximal batches run."""
    transport = httpx.AsyncHTTPTransport(local_address=ATTACKER)
    host = url.removeprefix("http://")
    async with httpx.AsyncClient(transport=transport, timeout=120) as client:

        async def post(path: str, body: Any) -> tuple[str, int]:
            text = json.dumps(body, separators=(",", ":"))
            answer = await client.post(url + path, content=text, headers=JSON)
            return str(answer.status_code), len(answer.content)

        batches = [
            asyncio.create_task(
                attack(record, "maximal batch", lambda: post("/api/batch", MAXIMAL_BATCH))
            )
            for _ in range(10)
        ]
        await asyncio.sleep(1)
        gains = {"controller": {"beta": [0] * 900_000}}  # 1.8 MB
        await attack(record, "900,000 gains (1.8 MB)", lambda: post("/api/simulate", gains))
        runs = {"runs": [{}] * 100_000}
        await attack(record, "batch of 100,000 runs", lambda: post("/api/batch", runs))
        await attack(record, "1 MB stream message", lambda: big_message(host))
        await attack(record, "100 MB header", lambda: big_header(host))
        await attack(record, "stream from Origin evil", lambda: foreign(host, "/api/stream"))
        await attack(record, "page socket from Origin evil", lambda: foreign(host, "/"))
        await asyncio.gather(*(heavy(url, record) for _ in range(HEAVY_ANSWERS)))
        await stop.wait()
        for task in batches:
            task.cancel()


async def heavy(url: str, record: Recorder) -> None:
    """A legal ~1 kB batch whose trajectories weigh ~100 MB, read and thrown away, from a
    second address (the first is at its limit with its maximal batches)."""

    async def read() -> tuple[str, int]:
        size = 0
        transport = httpx.AsyncHTTPTransport(local_address=ACCOMPLICE)
        async with (
            httpx.AsyncClient(transport=transport, timeout=300) as client,
            client.stream("POST", url + "/api/batch", json=HEAVY_ANSWER) as answer,
        ):
            async for chunk in answer.aiter_bytes():
                size += len(chunk)
        return str(answer.status_code), size

    await attack(record, "~100 MB of trajectories", read)


async def big_message(host: str) -> tuple[str, int]:
    """A start message of 1 MB on /api/stream: what comes back."""
    async with connect(f"ws://{host}/api/stream", max_size=None, local_addr=(ATTACKER, 0)) as ws:
        body = {"type": "start", "request": {"controller": {"beta": [0] * 500_000}}}
        try:
            await ws.send(json.dumps(body))
            answer = await asyncio.wait_for(ws.recv(), 30)
        except ConnectionClosed as closed:
            return f"closed {closed.rcvd.code if closed.rcvd else '?'}", 0
        return json.loads(answer)["type"], len(answer)


async def big_header(host: str) -> tuple[str, int]:
    """A request whose one header is 100 MB: how the server answers, and when."""
    name, port = host.rsplit(":", 1)
    reader, writer = await asyncio.open_connection(name, int(port), local_addr=(ATTACKER, 0))
    writer.write(b"GET /api/health HTTP/1.1\r\nHost: " + host.encode() + b"\r\nX-Big: ")
    chunk = b"a" * (1 << 20)
    answer = b""
    try:
        for _ in range(100):
            writer.write(chunk)
            await writer.drain()
            with contextlib.suppress(TimeoutError):
                answer += await asyncio.wait_for(reader.read(65536), 0.001)
            if answer:
                break
        else:
            writer.write(b"\r\n\r\n")
            await writer.drain()
            answer = await asyncio.wait_for(reader.read(65536), 60)
    except (ConnectionError, OSError):
        pass
    finally:
        writer.close()
    status = answer.split(b"\r\n", 1)[0].decode(errors="replace") or "connection closed"
    return status, len(answer)


async def foreign(host: str, path: str) -> tuple[str, int]:
    """A websocket opened by a page of another site: accepted or refused."""
    protocols = [SUBPROTOCOL] if path == "/" else None
    try:
        async with connect(
            f"ws://{host}{path}",
            origin=Origin("http://evil.example"),
            subprotocols=protocols,
            local_addr=(ATTACKER, 0),
        ):
            return "accepted", 0
    except InvalidStatus as refused:
        return f"refused {refused.response.status_code}", 0


class Usage:
    """The server's peak RSS and CPU (its page processes' included), sampled from /proc, and
    the machine's steal time (CPU taken by the host of a virtual machine)."""

    def __init__(self, pid: int) -> None:
        self.pid = pid
        self.peak_rss = 0
        self.peak_pss = 0
        self.peaks: dict[int, int] = {}  # each process's own peak (VmHWM), bytes
        self.start_cpu = cpu_seconds(pid)
        self.start_ticks = _cpu_ticks()
        self.start = time.monotonic()
        self.cpu_percent = 0.0
        self.steal_percent = 0.0

    def sample(self) -> None:
        self.peak_rss = max(self.peak_rss, rss_bytes(self.pid))
        self.peak_pss = max(self.peak_pss, pss_bytes(self.pid))
        for each in process_tree(self.pid):
            self.peaks[each] = max(self.peaks.get(each, 0), peak_rss_bytes(each))
        spent = cpu_seconds(self.pid) - self.start_cpu
        self.cpu_percent = 100 * spent / max(time.monotonic() - self.start, 1e-9)
        ticks = [now - then for now, then in zip(_cpu_ticks(), self.start_ticks, strict=True)]
        self.steal_percent = 100 * ticks[7] / max(sum(ticks), 1)

    def breakdown(self) -> str:
        """Each process's peak, MB: the server's first."""
        return ", ".join(f"{peak / 1e6:.0f}" for peak in self.peaks.values())


def _cpu_ticks() -> list[int]:
    """The machine's CPU time by kind (user, nice, system, idle, iowait, irq, softirq,
    steal), clock ticks since boot."""
    return [int(field) for field in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:9]]


@dataclass(frozen=True)
class Window:
    """The measured time, in ``time.monotonic()`` seconds: one clock for every process."""

    start: float
    end: float

    def stop_event(self) -> asyncio.Event:
        """An event set at the window's end (call it on the running loop)."""
        stop = asyncio.Event()
        asyncio.get_running_loop().call_later(self.end - time.monotonic(), stop.set)
        return stop


@dataclass
class Played(Generic[T]):
    """What one member process saw, and the CPU it took over the window, % of a core."""

    result: T
    cpu_percent: float


def member(play: Callable[..., Awaitable[T]], window: Window, *args: Any) -> Played[T]:
    """``play(window, *args)`` in this member process, and its CPU."""

    async def measured() -> tuple[T, float]:
        task = asyncio.create_task(play(window, *args))
        await asyncio.sleep(window.start - time.monotonic())
        cpu = time.process_time()
        await asyncio.sleep(window.end - time.monotonic())
        spent = time.process_time() - cpu
        return await task, spent

    result, cpu = asyncio.run(measured())
    return Played(result, 100 * cpu / (window.end - window.start))


async def play_tabs(window: Window, url: str, count: int) -> list[Tab]:
    """``count`` tabs playing from their own addresses; they open before the window does,
    so that their pages are built when it starts."""
    stop, tabs = window.stop_event(), [Tab() for _ in range(count)]
    host = url.removeprefix("http://")
    await asyncio.gather(
        *(play_tab(f"ws://{host}/", url, address(1, i), tab, stop) for i, tab in enumerate(tabs))
    )
    return tabs


async def play_users(window: Window, url: str, users: int) -> Recorder:
    """The REST users and the abusive client over the window, and up to ANSWER_WAIT s more
    for the answers under way; those still unanswered are reported so."""
    record, stop = Recorder(), window.stop_event()
    await asyncio.sleep(window.start - time.monotonic())
    tasks = [asyncio.create_task(rest_user(url, address(2, i), record, stop)) for i in range(users)]
    tasks.append(asyncio.create_task(abuse(url, record, stop)))
    await asyncio.wait(tasks, timeout=window.end - time.monotonic() + ANSWER_WAIT)
    now = time.monotonic()
    record.unanswered = [(name, now - since) for name, since in record.pending.values()]
    record.pending.clear()
    return record


async def play_probe(window: Window, url: str) -> list[float]:
    """Health latencies over the window, s."""
    record, stop = Recorder(), window.stop_event()
    await asyncio.sleep(window.start - time.monotonic())
    await probe_health(url, record, stop)
    return record.health


def classroom(url: str, pid: int, tabs: int, users: int, seconds: float) -> None:
    """Play the class for ``seconds`` and print what it saw. The tabs, the users and the
    health probe are three processes, so that one's work does not delay another's
    measurement."""
    speed = loop_seconds()  # before the class: the machine as it is, idle
    now = time.monotonic()
    window = Window(now + WARMUP, now + WARMUP + seconds)
    with ProcessPoolExecutor(3, mp_context=multiprocessing.get_context("spawn")) as members:
        played_tabs = members.submit(member, play_tabs, window, url, tabs)
        played_users = members.submit(member, play_users, window, url, users)
        played_probe = members.submit(member, play_probe, window, url)
        time.sleep(window.start - time.monotonic())
        usage = Usage(pid)
        while time.monotonic() < window.end:
            usage.sample()
            time.sleep(0.2)
        usage.sample()
        report(window, played_tabs.result(), played_users.result(), played_probe.result())
    print(
        f"server: peak memory {usage.peak_pss / 1e6:.0f} MB (PSS: shared libraries counted "
        f"once); peak RSS {usage.peak_rss / 1e6:.0f} MB (summed over processes; each one's: "
        f"{usage.breakdown()} MB); CPU {usage.cpu_percent:.0f} %; the machine's steal time "
        f"{usage.steal_percent:.0f} %"
    )
    print(
        f"load generator: CPU {played_tabs.result().cpu_percent:.0f} % of a core "
        f"for the tabs, {played_users.result().cpu_percent:.0f} % for the users, "
        f"{played_probe.result().cpu_percent:.0f} % for the probe; "
        f"machine load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; "
        f"its speed before the class: {SPEED_LOOP:,} steps of a Python loop in {speed:.2f} s"
    )


def loop_seconds() -> float:
    """Seconds one core takes for SPEED_LOOP steps of a Python loop: a virtual machine's host
    may slow its cores without counting it as steal time, and every figure follows."""
    start = time.process_time()
    total = 0
    for step in range(SPEED_LOOP):
        total += step
    return time.process_time() - start


def report(
    window: Window,
    tabs: Played[list[Tab]],
    users: Played[Recorder],
    probe: Played[list[float]],
) -> None:
    """Print the tabs' rates, health, the REST users' outcomes and the attacks'."""
    record = users.result
    rates = sorted(tab.rate(window.start, window.end) for tab in tabs.result)
    failed = [tab.failure for tab in tabs.result if tab.failure]
    print(f"measured over {window.end - window.start:.0f} s")
    if rates:
        print(
            f"tabs: {len(rates)}, pose updates/s per tab: min {rates[0]:.1f}, "
            f"median {statistics.median(rates):.1f}, max {rates[-1]:.1f}"
            + (f"; {len(failed)} failed ({failed[0]})" if failed else "")
        )
    health = sorted(probe.result) or [0.0]
    print(
        f"health: {len(probe.result)} probes, p50 {_ms(_pct(health, 50))}, "
        f"p99 {_ms(_pct(health, 99))}, max {_ms(health[-1])}"
    )
    for source, outcomes in sorted(record.rest.items()):
        ok = sorted(t for status, t in outcomes if status == 200)
        busy = sum(1 for status, _ in outcomes if status == 503)
        other = sum(1 for status, _ in outcomes if status not in (200, 503))
        latency = f"p50 {_ms(_pct(ok, 50))}, max {_ms(ok[-1])}" if ok else "none answered"
        print(f"REST {source}: {len(ok)} ok ({latency}), {busy} x 503, {other} other")
    for name, outcome, seconds, size in record.attacks:
        print(f"attack {name}: {outcome} in {seconds:.2f} s, {size / 1e3:.1f} kB")
    for name, age in record.unanswered:
        print(f"attack {name}: no answer after {age:.0f} s")


def _pct(values: list[float], q: float) -> float:
    return values[min(len(values) - 1, int(len(values) * q / 100))] if values else 0.0


def _ms(seconds: float) -> str:
    return f"{seconds * 1000:.0f} ms"


@contextlib.contextmanager
def server() -> Iterator[tuple[str, int]]:
    """``cartpole-ftc serve`` in a process of its own on a free port; yields (url, pid)."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    sock.close()
    code = f"from cartpole_ftc.service.server import serve; serve('127.0.0.1', {port})"
    process = subprocess.Popen([sys.executable, "-c", code])
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        while True:
            with contextlib.suppress(httpx.HTTPError):
                if httpx.get(url + "/api/health", timeout=1).status_code == 200:
                    break
            if process.poll() is not None or time.monotonic() > deadline:
                raise SystemExit("the server did not start")
            time.sleep(0.2)
        yield url, process.pid
    finally:
        process.terminate()
        process.wait(30)


def main(argv: list[str] | None = None) -> None:
    """Parse the command line and play the class."""
    parser = argparse.ArgumentParser(prog="python -m cartpole_ftc.service.classroom")
    parser.add_argument("--tabs", type=int, default=50, help="tabs of the 3D page playing")
    parser.add_argument("--users", type=int, default=10, help="REST users")
    parser.add_argument("--seconds", type=float, default=30.0, help="how long to measure")
    parser.add_argument("--url", help="a running server (default: start one)")
    parser.add_argument("--pid", type=int, help="with --url: the server's process id")
    args = parser.parse_args(argv)
    play = (args.tabs, args.users, args.seconds)
    if args.url:
        if args.pid is None:
            parser.error("--url needs --pid (to read the server's memory and CPU)")
        classroom(args.url.rstrip("/"), args.pid, *play)
        return
    with server() as (url, pid):
        classroom(url, pid, *play)


if __name__ == "__main__":
    main()

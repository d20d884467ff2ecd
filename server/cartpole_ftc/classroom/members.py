"""The members of a class, each from an address of its own on the loopback network
(127.0.x.y), so that the server sees them as distinct clients: tabs of the 3D page, REST
users, the abusive client and a health probe.

Each group plays in a process of its own (:func:`member`), so that none delays another's
measurement; they measure over one :class:`Window` of ``time.monotonic()``, one clock for
every process. Times are in s.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

import httpx
from websockets.exceptions import ConnectionClosed, InvalidHandshake

from cartpole_ftc.classroom.attacks import AttackLog, abuse
from cartpole_ftc.classroom.tab import Tab, pose_rate

T = TypeVar("T")

TABS, USERS = 1, 2  # the groups' addresses: 127.0.<group>.<member + 1>
PROBE = "127.0.8.1"
HEALTH_PERIOD = 0.05  # s between two health probes
SETTLE = 2.0  # s from a tab's page being built to its first press (a press before is lost)
IDLE_RATE = 5.0  # pose updates/s below which a tab is not playing
IDLE_SPAN = 2.0  # s over which that rate is counted
PRESS_GAP = 4.0  # s at least between two presses of one tab's Run
ANSWER_WAIT = 30.0  # s after the window for answers under way


def address(group: int, index: int) -> str:
    """The loopback address of member ``index`` of a group."""
    return f"127.0.{group}.{index + 1}"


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
    """What one member process saw, the CPU it took over the window (% of a core), and how
    late it began (s after the window's start; 0 when on time)."""

    result: T
    cpu_percent: float
    late: float = 0.0


def member(play: Callable[..., Awaitable[T]], window: Window, *args: Any) -> Played[T]:
    """``play(window, *args)`` in this member process, and its CPU. On a machine too busy
    to start the process before the window, the window is still the window: what this
    member saw then is less than the window, and ``late`` says by how much."""
    late = max(0.0, time.monotonic() - window.start)

    async def measured() -> tuple[T, float]:
        task = asyncio.create_task(play(window, *args))
        await asyncio.sleep(window.start - time.monotonic())
        cpu = time.process_time()
        await asyncio.sleep(window.end - time.monotonic())
        spent = time.process_time() - cpu
        return await task, spent

    result, cpu = asyncio.run(measured())
    return Played(result, 100 * cpu / (window.end - window.start), late)


# The tabs ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Seen:
    """What one tab of the class saw: its pose updates' times, and why it ended early."""

    poses: list[float]
    failure: str | None = None

    def rate(self, start: float, end: float) -> float:
        """Pose updates per second over [start, end)."""
        return pose_rate(self.poses, start, end)


async def play_tab(url: str, source: str, stop: asyncio.Event) -> Seen:
    """A student's tab from ``source``: it opens the page, presses Run once the page has
    settled, and again whenever its poses have slowed below IDLE_RATE (the run has ended,
    or a press was lost), until ``stop``."""
    tab = Tab(url.replace("http://", "ws://", 1) + "/", source=source, origin=url)
    failure = None
    try:
        await tab.open()
        pressed = time.monotonic() + SETTLE - PRESS_GAP  # the first press, SETTLE s from now
        while not stop.is_set() and tab.closed is None:
            now = time.monotonic()
            if now - pressed > PRESS_GAP and tab.rate(now - IDLE_SPAN, now) < IDLE_RATE:
                await tab.press()
                pressed = now
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(stop.wait(), 0.5)
        if not stop.is_set():
            failure = f"closed by the server: {tab.closed}"
    except (OSError, InvalidHandshake, ConnectionClosed, TimeoutError) as error:
        failure = f"{type(error).__name__}: {error}"
    finally:
        await tab.close()
    return Seen(tab.poses, failure[:120] if failure else None)


async def play_tabs(window: Window, url: str, count: int) -> list[Seen]:
    """``count`` tabs playing from their own addresses; they open before the window does,
    so that their pages are built when it starts."""
    stop = window.stop_event()
    return list(
        await asyncio.gather(*(play_tab(url, address(TABS, i), stop) for i in range(count)))
    )


# The REST users and the abusive client ----------------------------------------------------


@dataclass
class Recorder:
    """What the REST users and the abusive client met: (status, s) of each user's requests
    by its address (status 0: no answer), and the attacks' log."""

    rest: dict[str, list[tuple[int, float]]] = field(default_factory=dict)
    attacks: AttackLog = field(default_factory=AttackLog)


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


async def play_users(window: Window, url: str, users: int) -> Recorder:
    """The REST users and the abusive client over the window, and up to ANSWER_WAIT s more
    for the answers under way; those still unanswered are logged so."""
    record, stop = Recorder(), window.stop_event()
    await asyncio.sleep(window.start - time.monotonic())
    tasks = [
        asyncio.create_task(rest_user(url, address(USERS, i), record, stop)) for i in range(users)
    ]
    tasks.append(asyncio.create_task(abuse(url, record.attacks, stop)))
    await asyncio.wait(tasks, timeout=window.end - time.monotonic() + ANSWER_WAIT)
    record.attacks.close()
    return record


# The health probe -------------------------------------------------------------------------


async def probe_health(url: str, latencies: list[float], stop: asyncio.Event) -> None:
    """GET /api/health every HEALTH_PERIOD s; a probe unanswered in 10 s counts as 10 s."""
    transport = httpx.AsyncHTTPTransport(local_address=PROBE)
    async with httpx.AsyncClient(transport=transport, timeout=10) as client:
        while not stop.is_set():
            start = time.monotonic()
            with contextlib.suppress(httpx.HTTPError):
                await client.get(url + "/api/health")
            latencies.append(time.monotonic() - start)
            await asyncio.sleep(HEALTH_PERIOD)


async def play_probe(window: Window, url: str) -> list[float]:
    """Health latencies over the window, s."""
    latencies: list[float] = []
    stop = window.stop_event()
    await asyncio.sleep(window.start - time.monotonic())
    await probe_health(url, latencies, stop)
    return latencies

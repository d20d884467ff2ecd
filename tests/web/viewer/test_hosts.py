"""Facts about page processes: the tabs spread across several processes behind one port."""

from __future__ import annotations

import asyncio
import os
import signal
import time
from collections.abc import Iterator

import httpx
import pytest

from cartpole_ftc.classroom.server import ServerProcess, server_process
from cartpole_ftc.classroom.tab import Tab
from cartpole_ftc.classroom.usage import cpu_seconds, process_tree
from cartpole_ftc.viewer.hosts import PageHost, PageHosts
from tests.support.processes import running
from tests.web.viewer.support import wait_until


class Process:
    """A stand-in for a page process: running until ``end`` is called."""

    def __init__(self, pid: int) -> None:
        self.pid = pid
        self.code: int | None = None

    def poll(self) -> int | None:
        return self.code

    def end(self) -> None:
        self.code = -9


def test_a_new_tab_goes_to_the_process_with_the_fewest_tabs():
    hosts = PageHosts([PageHost(process=Process(port), port=port) for port in (1, 2, 3)])
    chosen = [hosts.enter().port for _ in range(5)]
    assert chosen == [1, 2, 3, 1, 2]
    hosts.leave(hosts.hosts[2])  # port 3 is down to none
    assert hosts.enter().port == 3
    assert [host.tabs for host in hosts.hosts] == [2, 2, 1]


def test_a_dead_process_gets_no_new_tab_and_with_none_alive_there_is_none():
    hosts = PageHosts([PageHost(process=Process(port), port=port) for port in (1, 2)])
    hosts.hosts[0].process.end()  # the emptiest, but dead
    assert [hosts.enter().port for _ in range(3)] == [2, 2, 2]
    assert [state["alive"] for state in hosts.states()] == [False, True]
    hosts.hosts[1].process.end()
    assert hosts.enter() is None


async def play(port: int, count: int, seconds: float) -> list[float]:
    """Open ``count`` tabs, press Run on each, watch them ``seconds`` s: their pose rates (Hz)
    over that window (opening them, which a busy machine makes slow, is not in it)."""
    tabs = [Tab(f"ws://127.0.0.1:{port}/") for _ in range(count)]
    await asyncio.gather(*(tab.open() for tab in tabs))
    await asyncio.gather(*(tab.press() for tab in tabs))
    pressed = time.monotonic()
    await asyncio.sleep(seconds)
    watched = time.monotonic()
    await asyncio.gather(*(tab.close() for tab in tabs))
    return [tab.rate(pressed, watched) for tab in tabs]


def children(server: ServerProcess) -> list[int]:
    """The server's processes but itself: page processes, the bulk process, trackers."""
    return [pid for pid in process_tree(server.pid) if pid != server.pid]


def command_line(pid: int) -> str:
    with open(f"/proc/{pid}/cmdline", "rb") as cmdline:
        return cmdline.read().replace(b"\0", b" ").decode()


@pytest.fixture(scope="module")
def two_page_processes() -> Iterator[ServerProcess]:
    """A server with two page processes, which this module's tests use in turn (each leaves
    two alive); once it has stopped, none of its processes outlives it."""
    with server_process({"CARTPOLE_FTC_PAGE_PROCESSES": "2"}) as server:
        yield server
        started = children(server)
    deadline = time.monotonic() + 10
    while [pid for pid in started if running(pid)] and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [pid for pid in started if running(pid)]  # none outlives the server


def test_two_page_processes_draw_the_tabs_of_one_port(two_page_processes):
    server = two_page_processes
    pages = [
        pid for pid in children(server) if "cartpole_ftc.viewer.page_process" in command_line(pid)
    ]
    assert len(pages) == 2  # the others: the bulk process, multiprocessing's tracker
    before = [cpu_seconds(pid) for pid in pages]
    rates = asyncio.run(play(server.port, 4, 2.0))
    assert all(rate > 5 for rate in rates), rates  # all four play
    spent = [cpu_seconds(pid) - was for pid, was in zip(pages, before, strict=True)]
    assert all(seconds > 0.2 for seconds in spent), spent  # both processes drew tabs


OPEN_TIMEOUT = 180.0  # s for a tab's page to be built


def page_processes(url: str) -> list[dict]:
    """The page processes as health reports them."""
    return httpx.get(f"{url}/api/health").json()["page_processes"]


def page_pids(url: str) -> list[int]:
    """The living page processes' ids."""
    return [page["pid"] for page in page_processes(url) if page["alive"]]


async def opened(port: int, count: int, url: str) -> tuple[list[int], dict[int, int]]:
    """Open ``count`` tabs and play them for a second: the poses each tab received while
    the server kept it open, and the tabs each page process drew meanwhile (by pid)."""
    tabs = [Tab(f"ws://127.0.0.1:{port}/") for _ in range(count)]
    # A page process starting beside the one drawing them slows it down on a loaded machine.
    await asyncio.gather(*(tab.open(timeout=OPEN_TIMEOUT) for tab in tabs))
    assert not [tab.closed for tab in tabs if tab.closed]
    await asyncio.gather(*(tab.press() for tab in tabs))
    await asyncio.sleep(1.0)
    drawn = {page["pid"]: page["tabs"] for page in await asyncio.to_thread(page_processes, url)}
    poses = [0 if tab.closed else len(tab.poses) for tab in tabs]  # closed by the server: 0
    await asyncio.gather(*(tab.close() for tab in tabs))
    return poses, drawn


def test_a_killed_page_process_is_out_of_rotation_then_replaced_and_health_says_so(
    two_page_processes,
):
    server = two_page_processes
    replaced = httpx.get(f"{server.url}/api/health").json()["page_processes_replaced"]
    first, second = page_pids(server.url)
    os.kill(first, signal.SIGKILL)
    wait_until(lambda: not running(first), timeout=10)
    poses, drawn = asyncio.run(opened(server.port, 2, server.url))  # while it is replaced
    assert min(poses) > 0 and drawn[second] == 2  # every tab drawn, none sent to the dead
    wait_until(lambda: len(page_pids(server.url)) == 2, timeout=120)
    health = httpx.get(f"{server.url}/api/health").json()
    assert health["page_processes_replaced"] == replaced + 1
    (new,) = set(page_pids(server.url)) - {second}
    assert new != first
    poses, drawn = asyncio.run(opened(server.port, 2, server.url))
    assert min(poses) > 0 and drawn[new] >= 1  # the new process draws tabs too

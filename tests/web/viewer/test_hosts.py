"""Facts about page processes: the tabs spread across several processes behind one port."""

from __future__ import annotations

import asyncio
import time

from cartpole_ftc.classroom.server import server_process
from cartpole_ftc.classroom.tab import Tab
from cartpole_ftc.classroom.usage import cpu_seconds, process_tree
from cartpole_ftc.viewer.hosts import PageHost, PageHosts
from tests.support.processes import running


def test_a_new_tab_goes_to_the_process_with_the_fewest_tabs():
    hosts = PageHosts([PageHost(process=None, port=port) for port in (1, 2, 3)])
    chosen = [hosts.enter().port for _ in range(5)]
    assert chosen == [1, 2, 3, 1, 2]
    hosts.leave(hosts.hosts[2])  # port 3 is down to none
    assert hosts.enter().port == 3
    assert [host.tabs for host in hosts.hosts] == [2, 2, 1]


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


def command_line(pid: int) -> str:
    with open(f"/proc/{pid}/cmdline", "rb") as cmdline:
        return cmdline.read().replace(b"\0", b" ").decode()


def test_two_page_processes_draw_the_tabs_of_one_port_and_end_with_the_server():
    with server_process({"CARTPOLE_FTC_PAGE_PROCESSES": "2"}) as server:
        children = [pid for pid in process_tree(server.pid) if pid != server.pid]
        pages = [pid for pid in children if "cartpole_ftc.viewer.page_process" in command_line(pid)]
        assert len(pages) == 2  # the others: the bulk process, multiprocessing's tracker
        before = [cpu_seconds(pid) for pid in pages]
        rates = asyncio.run(play(server.port, 4, 2.0))
        assert all(rate > 5 for rate in rates), rates  # all four play
        spent = [cpu_seconds(pid) - was for pid, was in zip(pages, before, strict=True)]
        assert all(seconds > 0.2 for seconds in spent), spent  # both processes drew tabs
    deadline = time.monotonic() + 10
    while [pid for pid in children if running(pid)] and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [pid for pid in children if running(pid)]  # none outlives the server

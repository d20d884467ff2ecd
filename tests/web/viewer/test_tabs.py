"""Facts about many tabs on one server, seen through browserless tabs speaking viser's
protocol: their simulations run on the shared workers, a tab's queued edits collapse, the
server's threads do not grow with the tabs, a frame is drawn in step, and past the
capacity a new tab is told that the class is full."""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Iterator

import httpx
import pytest

from cartpole_ftc.classroom.tab import Tab
from cartpole_ftc.service.app import create_app
from cartpole_ftc.service.server import serving
from cartpole_ftc.settings import Settings
from cartpole_ftc.viewer import session as session_module
from cartpole_ftc.viewer.capacity import TRY_AGAIN_LATER
from cartpole_ftc.viewer.recording import Recording

BETA1 = "β1 (0, 1e6]"


@pytest.fixture(scope="module")
def served() -> Iterator[tuple[object, str]]:
    """The whole app under uvicorn (its bulk work, which no test here makes, on this
    process's workers: no bulk process to start)."""
    app = create_app(Settings(max_tabs=24), bulk_process=False)
    with serving(app) as url:
        yield app, url


def socket_url(url: str) -> str:
    return url.replace("http://", "ws://") + "/"


async def opened(url: str, count: int = 1, keep: bool = False) -> list[Tab]:
    tabs = [Tab(socket_url(url), keep=keep) for _ in range(count)]
    await asyncio.gather(*(tab.open() for tab in tabs))
    return tabs


async def closed(tabs: list[Tab]) -> None:
    await asyncio.gather(*(tab.close() for tab in tabs))


async def until(condition, timeout: float = 15.0) -> bool:
    """Poll ``condition`` every 20 ms until it holds or ``timeout`` s have passed."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        await asyncio.sleep(0.02)
    return True


def newest_session(app):
    """The session of the tab opened last."""
    return list(app.state.viewer_sessions.open.values())[-1]


def previewed(session, beta1: float | None = None) -> bool:
    """No preview is being simulated and the one shown has β1 = ``beta1`` (any if None)."""
    shown = session.preview
    if session.state.previewing is not None or shown is None:
        return False
    return beta1 is None or shown.request.controller.beta[0] == beta1


def simulations(monkeypatch, delay: float = 0.0) -> list[tuple[str, float]]:
    """Record (thread name, β1) of every simulation the page asks for from now on."""
    done: list[tuple[str, float]] = []
    original = Recording.of.__func__

    def of(cls, request):
        done.append((threading.current_thread().name, request.controller.beta[0]))
        time.sleep(delay)
        return original(cls, request)

    monkeypatch.setattr(session_module.Recording, "of", classmethod(of))
    return done


def test_a_tab_s_previews_and_runs_are_simulated_on_the_shared_workers(served, monkeypatch):
    app, url = served

    async def scenario() -> None:
        (tab,) = await opened(url)
        session = newest_session(app)
        assert await until(lambda: previewed(session))  # its first settings' preview is done
        done = simulations(monkeypatch)
        await tab.edit(BETA1, 0.6)
        assert await until(lambda: previewed(session, 0.6))
        await tab.edit(BETA1, 0.61)
        await tab.press()  # its settings' preview may not be ready: Run simulates them
        assert await until(lambda: len(tab.poses) > 2 and previewed(session, 0.61))
        await closed([tab])
        assert {beta for _, beta in done} == {0.6, 0.61}
        assert all(name.startswith("cartpole-ftc-worker") for name, _ in done), done

    asyncio.run(scenario())


def test_a_tab_s_queued_edits_collapse_into_one_simulation_of_the_latest(served, monkeypatch):
    app, url = served

    async def scenario() -> None:
        (tab,) = await opened(url)
        done = simulations(monkeypatch, delay=0.3)
        values = [0.5 + i / 1000 for i in range(40)]
        session = newest_session(app)
        for value in values:
            await tab.edit(BETA1, value)
        assert await until(lambda: previewed(session, values[-1]))
        await closed([tab])
        assert 1 <= len(done) <= 3  # the first edit's, then one of the latest
        assert done[-1][1] == values[-1]
        assert session.preview.request.controller.beta[0] == values[-1]

    asyncio.run(scenario())


def test_the_server_s_threads_do_not_grow_with_its_tabs(served):
    _, url = served

    async def scenario() -> None:
        first = await opened(url)
        poses = len(first[0].poses)
        await first[0].press()
        assert await until(lambda: len(first[0].poses) > poses + 5)  # it plays
        one = threading.active_count()
        many = await opened(url, 20)
        before = [len(tab.poses) for tab in many]
        for tab in many:
            await tab.press()
        assert await until(
            lambda: all(len(t.poses) > n + 5 for t, n in zip(many, before, strict=True))
        )
        twenty_one = threading.active_count()
        await closed(first + many)
        assert twenty_one - one <= 4, (one, twenty_one)

    asyncio.run(scenario())


def shown_time(text: str) -> float:
    """t in s from "t = 1.23 s" or "**Outcome:** running — t = 1.23 s of 40.00 s."."""
    return float(text.split("t = ", 1)[1].split(" s", 1)[0])


def test_a_frame_sends_the_time_slider_status_and_pose_of_one_instant_together(served):
    _, url = served

    async def scenario() -> None:
        (tab,) = await opened(url, keep=True)
        slider = tab.controls["t [s]"]
        await tab.press()
        await asyncio.sleep(1.5)
        await closed([tab])
        together = []
        for window in tab.windows_kept:
            updates = {m.get("uuid") or m.get("name"): m.get("updates", {}) for m in window}
            status = [u["_markdown"] for u in updates.values() if "running — t =" in str(u)]
            if "value" in updates.get(slider, {}) and status and "text" in updates.get("/time", {}):
                together.append((updates[slider]["value"], status[0], updates["/time"]["text"]))
        assert len(together) >= 5  # chart frames carry the pose in the same message
        for value, status, label in together:
            assert abs(shown_time(status) - value) <= 0.0051  # status and slider: one instant
            assert shown_time(label) >= value - 0.0051  # the pose is never behind them
        shown = [value for value, _, _ in together]
        assert shown == sorted(shown) and shown[-1] > shown[0]

    asyncio.run(scenario())


def test_a_frame_that_fails_as_the_run_ends_is_drawn_again_with_the_outcome(served, monkeypatch):
    app, url = served

    async def scenario() -> None:
        (tab,) = await opened(url)
        session = newest_session(app)
        view, failed = session.view, []
        draw_charts = view._charts

        def charts_failing_once_at_the_end(recording, t, now):
            if session.state.clock.finished and not failed:
                failed.append(t)
                raise RuntimeError("a frame failed")
            return draw_charts(recording, t, now)

        monkeypatch.setattr(view, "_charts", charts_failing_once_at_the_end)
        session.pick("paper-gains")  # diverges at 0.031 s: plays in slow motion for 4 s
        session.run()
        shown = await until(lambda: "diverged" in session.status.content, timeout=30.0)
        await closed([tab])
        assert failed, "the run's end was never drawn"
        assert shown, session.status.content

    asyncio.run(scenario())


def test_past_its_capacity_a_new_tab_is_told_the_class_is_full():
    app = create_app(Settings(max_tabs=3), bulk_process=False)
    with serving(app) as url:

        async def scenario() -> None:
            tabs = await opened(url, 3)
            refused = Tab(socket_url(url))
            await refused.open()
            assert refused.closed is not None and refused.closed.startswith(str(TRY_AGAIN_LATER))
            assert "CARTPOLE_FTC_MAX_TABS" in refused.closed
            async with httpx.AsyncClient(base_url=url) as client:
                full = await client.get("/")
                assert full.status_code == 503
                assert "The class is full" in full.text
                assert "CARTPOLE_FTC_MAX_TABS" in full.text and "<strong>3</strong>" in full.text
                assert int(full.headers["retry-after"]) > 0
                assert (await client.get("/api/health")).status_code == 200
                await closed(tabs[:1])
                await asyncio.sleep(0.3)
                assert (await client.get("/")).status_code == 200
            again = await opened(url)
            assert again[0].closed is None
            await closed(tabs[1:] + again + [refused])

        asyncio.run(scenario())

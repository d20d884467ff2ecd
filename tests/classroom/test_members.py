"""Facts about the classroom's tabs: a student's tab presses Run once its page has settled
and counts the cart's poses; past the class's capacity it reports why it was refused."""

from __future__ import annotations

import asyncio
import time

from cartpole_ftc.classroom.members import SETTLE, play_tab
from cartpole_ftc.classroom.tab import Tab
from cartpole_ftc.service.app import create_app
from cartpole_ftc.service.server import serving
from cartpole_ftc.settings import Settings
from cartpole_ftc.viewer.capacity import TRY_AGAIN_LATER

PLAYED = 3.0  # s of play after the first press


async def wait_for(condition, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"not so within {timeout} s"
        await asyncio.sleep(0.02)


def test_a_student_s_tab_is_refused_when_the_class_is_full_and_plays_once_there_is_room():
    app = create_app(Settings(max_tabs=1), bulk_process=False)
    with serving(app) as url:

        async def scenario() -> None:
            holder = Tab(url.replace("http://", "ws://") + "/")
            await holder.open()
            never = asyncio.Event()
            refused = await play_tab(url, "127.0.1.2", never)
            assert refused.failure is not None
            assert refused.failure.startswith(f"closed by the server: {TRY_AGAIN_LATER}")
            assert not refused.poses
            await holder.close()
            await wait_for(lambda: not app.state.capacity.full, 5)

            stop = asyncio.Event()
            asyncio.get_running_loop().call_later(SETTLE + PLAYED, stop.set)
            seen = await play_tab(url, "127.0.1.1", stop)
            end = time.monotonic()
            assert seen.failure is None
            # It pressed Run (SETTLE s after its page was built): the cart moves at the
            # page's frame rate, 1× speed, for the rest of the window.
            assert seen.rate(end - PLAYED + 1.0, end) > 10

        asyncio.run(scenario())

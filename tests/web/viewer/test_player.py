"""Facts about the playback inputs: a move of the time slider seeks where the user left it."""

from __future__ import annotations

import asyncio
import contextlib
import io
import threading

import pytest
import viser
from viser import GuiEvent

from cartpole_ftc.viewer.events import LANES, close_lane
from cartpole_ftc.viewer.player import Actions, Player


@pytest.fixture(scope="module")
def gui():
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield server.gui
    server.stop()


def moved_by_the_browser(handle, value: float, client_id: int) -> None:
    """What viser does when a browser moves an input: set its value, await its callbacks."""
    handle._impl.value = value

    async def deliver() -> None:
        for callback in handle._impl.update_cb:
            await callback(GuiEvent("browser", client_id, handle))

    asyncio.run(deliver())


def ignore(*_: object) -> None:
    """An action the test does not watch."""


def test_a_slider_move_seeks_where_the_user_left_it_though_playback_moved_it_since(gui):
    sought: list[float] = []
    player = Player(gui, Actions(ignore, ignore, ignore, ignore, sought.append))
    player.set_range(40.0, 0.01)
    gate = threading.Event()
    LANES.submit(301, gate.wait, 5)  # the tab is busy when the move arrives
    moved_by_the_browser(player.time, 40.0, 301)
    player.time.value = 4.4  # playback's next chart update moves the slider meanwhile
    gate.set()
    LANES.submit(301, lambda: None).result(timeout=5)
    assert sought == [40.0]
    close_lane(301)


def test_a_slider_move_is_sent_back_to_the_browser_though_unchanged_for_the_server(gui):
    player = Player(gui, Actions(ignore, ignore, ignore, ignore, ignore))
    player.set_range(40.0, 0.01)
    buffer = gui._websock_interface.get_message_buffer()
    before = buffer.message_counter
    moved_by_the_browser(player.time, 40.0, 302)
    LANES.submit(302, lambda: None).result(timeout=5)
    player.time.value = 40.0  # the seek lands where the user left it: viser sends nothing
    assert buffer.message_counter == before + 1  # the echo, after any older update
    close_lane(302)

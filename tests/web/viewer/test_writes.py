"""Facts about a frame's direct writes: the state viser's own setters would leave, one
message per change, none for an unchanged value."""

from __future__ import annotations

import contextlib
import io

import numpy as np
import pytest
import viser

from cartpole_ftc.viewer import writes


@pytest.fixture(scope="module")
def server():
    with contextlib.redirect_stdout(io.StringIO()):
        started = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield started
    started.stop()


def queued(server) -> int:
    return server._websock_server.get_message_buffer().message_counter


def test_moves_turns_and_hides_leave_the_handle_as_its_setters_would(server):
    frame = server.scene.add_frame("/w/frame", show_axes=False)
    before = queued(server)
    writes.move(frame, (1.0, 2.0, 3.0))
    writes.turn(frame, (0.0, 1.0, 0.0, 0.0))
    writes.show(frame, False)
    assert queued(server) == before + 3
    assert frame.position.tolist() == [1.0, 2.0, 3.0]
    assert frame.wxyz.tolist() == [0.0, 1.0, 0.0, 0.0]
    assert frame.visible is False
    writes.move(frame, (1.0, 2.0, 3.0))
    writes.turn(frame, (0.0, 1.0, 0.0, 0.0))
    writes.show(frame, False)
    assert queued(server) == before + 3  # unchanged: nothing sent


def test_label_text_arrow_points_and_chart_data_are_set_and_sent(server):
    label = server.scene.add_label("/w/label", "a")
    arrows = server.scene.add_arrows(
        "/w/arrows", np.zeros((1, 2, 3), dtype=np.float32), (0, 0, 0), shaft_radius=0.01
    )
    chart = server.gui.add_uplot((np.zeros(1), np.zeros(1)), ({"label": "t"}, {"label": "x"}))
    before = queued(server)
    writes.text(label, "t = 1.00 s")
    points = np.array([[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]], dtype=np.float32)
    writes.points(arrows, points)
    writes.data(chart, (np.arange(3.0), np.ones(3)))
    assert queued(server) == before + 3
    assert label.text == "t = 1.00 s"
    assert np.array_equal(arrows.points, points)
    assert [c.tolist() for c in chart.data] == [[0.0, 1.0, 2.0], [1.0, 1.0, 1.0]]
    writes.text(label, "t = 1.00 s")
    writes.points(arrows, points.copy())
    assert queued(server) == before + 3


def test_an_input_s_unchanged_value_is_sent_again_on_request(server):
    slider = server.gui.add_slider("t", min=0.0, max=40.0, step=0.01, initial_value=40.0)
    before = queued(server)
    slider.value = 40.0
    assert queued(server) == before  # viser's setter: unchanged, nothing sent
    writes.resend(slider)
    assert queued(server) == before + 1
    assert slider.value == 40.0

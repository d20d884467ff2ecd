"""The writes of one frame to a tab's scene nodes and charts, each one message and no more;
and an input's value sent again when viser would see no change to send.

A frame moves a few nodes of a tab (the cart, the pole, the force arrows, the time label)
up to 60 times a second and its charts' data a few times a second, and with a class of
tabs the interpreter spends most of its time on viser's checks of each assignment
(casting, ``np.allclose``, type-hint walks) rather than on the messages themselves. These
helpers write a handle's state and queue the one message viser would queue, with a plain
comparison to skip unchanged values. They use viser's handle state (``handle._impl``),
its scene scope's ``_queue_scene_message`` (which stamps the owner) and its GUI's message
queue; viser is pinned to one version. Positions are in m, rotations are unit quaternions
(w, x, y, z).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from viser import _messages

Vector = tuple[float, ...]


def move(handle: Any, position: Vector) -> None:
    """Place a node at ``position`` (m, in its parent's frame)."""
    _pose(handle, "position", position, _messages.SetPositionMessage)


def turn(handle: Any, wxyz: Vector) -> None:
    """Rotate a node to the unit quaternion ``wxyz``."""
    _pose(handle, "wxyz", wxyz, _messages.SetOrientationMessage)


def _pose(handle: Any, name: str, value: Vector, message: type) -> None:
    state = handle._impl
    value = tuple(float(v) for v in value)
    current = getattr(state, name)
    if current.tolist() == list(value):
        return
    current[:] = value
    state.api._queue_scene_message(message(state.name, value))


def show(handle: Any, visible: bool) -> None:
    """Show or hide a node."""
    state = handle._impl
    if state.visible == visible:
        return
    state.visible = visible
    state.api._queue_scene_message(_messages.SetSceneNodeVisibilityMessage(state.name, visible))


def text(handle: Any, value: str) -> None:
    """Set a label's text."""
    _prop(handle, "text", value, value == handle._impl.props.text)


def points(handle: Any, value: np.ndarray) -> None:
    """Set an arrow set's points: float32, shape (arrows, 2, 3), m."""
    current = handle._impl.props.points
    same = current.shape == value.shape and np.array_equal(current, value)
    _prop(handle, "points", value.astype(np.float32, copy=False), same)


def _prop(handle: Any, name: str, value: Any, unchanged: bool) -> None:
    if unchanged:
        return
    state = handle._impl
    setattr(state.props, name, value)
    state.api._queue_scene_message(_messages.SceneNodeUpdateMessage(state.name, {name: value}))


def data(handle: Any, columns: tuple[np.ndarray, ...]) -> None:
    """Replace a uPlot chart's data (float64 columns, fresh arrays no one else writes)."""
    state = handle._impl
    columns = tuple(np.asarray(c, dtype=np.float64) for c in columns)
    state.props.data = columns
    state.gui_api._websock_interface.queue_message(
        _messages.GuiUpdateMessage(state.uuid, {"data": columns})
    )


def resend(handle: Any) -> None:
    """Send an input's value to its tab again, unchanged: viser sends a value only when it
    differs from what the server holds, and the browser may show an older one that arrived
    after the user's move."""
    state = handle._impl
    state.gui_api._websock_interface.queue_message(
        _messages.GuiUpdateMessage(state.uuid, {"value": state.value})
    )

"""The writes of one frame to a tab's scene nodes, each one message and nothing more.

A frame moves a few nodes of a tab (the cart, the pole, the force arrows, the time label)
up to 60 times a second, and with a class of tabs the interpreter spends most of its time
on viser's checks of each assignment (casting, ``np.allclose``, type-hint walks) rather
than on the messages themselves. These helpers write a node's state and queue the one
message viser would queue, with a plain comparison to skip unchanged values. They use
viser's handle state (``handle._impl``) and its scope's ``_queue_scene_message``, which
stamps the owner; viser is pinned to one version. Positions are in m, rotations are unit
quaternions (w, x, y, z).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from viser import _messages

Vector = tuple[float, ...]


def move(handle: Any, position: Vector) -> None:
    """Place a node at ``position`` (m, in its parent's frame)."""
    state = handle._impl
    value = tuple(float(v) for v in position)
    if state.position.tolist() == list(value):
        return
    state.position[:] = value
    state.api._queue_scene_message(_messages.SetPositionMessage(state.name, value))


def turn(handle: Any, wxyz: Vector) -> None:
    """Rotate a node to the unit quaternion ``wxyz``."""
    state = handle._impl
    value = tuple(float(v) for v in wxyz)
    if state.wxyz.tolist() == list(value):
        return
    state.wxyz[:] = value
    state.api._queue_scene_message(_messages.SetOrientationMessage(state.name, value))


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

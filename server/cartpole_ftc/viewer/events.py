"""Telling the browser's GUI events from the server's own assignments.

viser calls a handle's update callbacks both when the browser changes it and when the
server assigns ``handle.value``; only the former carry a client.
"""

from __future__ import annotations

from collections.abc import Callable

from viser import GuiEvent


def from_user(action: Callable[[GuiEvent], None]) -> Callable[[GuiEvent], None]:
    """A callback that runs ``action`` for the browser's events only, not for the server's
    own assignments (viser calls update callbacks for both; the latter have no client)."""

    def callback(event: GuiEvent) -> None:
        if event.client is not None:
            action(event)

    return callback

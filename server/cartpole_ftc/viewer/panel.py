"""What every panel of a tab's page is to the session: one small interface, not a type each.

A panel (the kicks, the reference, the link, the exports, the Map, Robustness and Tune tabs)
draws a part of the page from the tab's :class:`~cartpole_ftc.viewer.tab_state.TabState`
and starts what its own buttons ask for. The session tells every panel alike when the
settings change and when the tab closes, and knows none of them by its type.
"""

from __future__ import annotations

from typing import Protocol

from cartpole_ftc.viewer.tab_state import TabState


class Panel(Protocol):
    """A part of one tab's page."""

    def settings_changed(self, state: TabState) -> None:
        """The tab's settings changed (an edit, a preset, a kick, a link opened);
        ``state.resolved`` is None while they are invalid. Called on the tab's own thread,
        holding ``state.lock``: redraw what depends on them, quickly."""
        ...

    def close(self) -> None:
        """The tab has gone: stop what the panel started (its jobs)."""
        ...

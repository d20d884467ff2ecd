"""A tab's settings in its address: ``/#<request as compact JSON>`` and ``/?preset=<name>``.

The browser hands its address to the server in the ``cartpole_page`` cookie (see
``web/page.js``; viser's client cannot connect with a ``#`` in the page's address), the
relay passes it on as a header, and the tab starts from the request it names. The tab
writes its current request back into the address bar, so a reload or a copied link opens
the same settings, kicks included.
"""

from __future__ import annotations

import html
import json
from typing import Any
from urllib.parse import parse_qs, unquote

from viser import GuiApi

from cartpole_ftc.presets import PRESETS
from cartpole_ftc.viewer.exports import copyable
from cartpole_ftc.viewer.tab_state import TabState

PAGE_COOKIE = "cartpole_page"
WIDTH_COOKIE = "cartpole_width"
MAX_ADDRESS = 16_000  # characters: a request with a hundred kicks fits


def fragment(request: dict[str, Any]) -> str:
    """The address part that names ``request``: ``#`` and compact JSON."""
    return "#" + json.dumps(request, ensure_ascii=False, separators=(",", ":"))


def link(origin: str, request: dict[str, Any]) -> str:
    """A link that opens this page with ``request``, e.g. ``http://host:8000/#{…}``."""
    return f"{origin}/{fragment(request)}"


def requested(address: str) -> dict[str, Any] | None:
    """The request an address names, or None when it names none (or not a readable one).

    ``address`` is the query and fragment as the browser had them (``?preset=x#{…}``, either
    part optional, possibly percent-encoded). The fragment wins; a query names a preset.
    Whether the request is valid is for the schema to say.
    """
    if not address or len(address) > MAX_ADDRESS:
        return None
    query, _, hashed = address.partition("#")
    if hashed:
        try:
            found = json.loads(unquote(hashed))
        except ValueError:
            return None
        return found if isinstance(found, dict) else None
    preset = parse_qs(query.lstrip("?")).get("preset", [None])[0]
    return {"preset": preset} if preset in PRESETS else None


def from_cookie(cookie: str | None) -> str:
    """The page's address as ``web/page.js`` put it in its cookie (URI-encoded once more)."""
    return unquote(cookie or "")


def css_width(cookie: str | None) -> int:
    """The browser's window width in CSS pixels from its cookie; 0 when unknown."""
    try:
        return max(0, int(cookie or 0))
    except ValueError:
        return 0


class Address:
    """The tab's half of it: the marker ``web/page.js`` copies into the address bar, and the
    link with a Copy button."""

    def __init__(self, gui: GuiApi, origin: str) -> None:
        self.origin = origin
        self.marker = gui.add_html("")
        self.text = gui.add_html("")

    def show(self, request: dict[str, Any]) -> None:
        """Put ``request`` in the address bar and in the link."""
        self.marker.content = (
            f'<span hidden data-page-address="{html.escape(fragment(request))}"></span>'
        )
        self.text.content = copyable(
            "Link to these settings", link(self.origin, request), 2, "link", "Copy link"
        )

    def settings_changed(self, state: TabState) -> None:
        """Follow what the inputs say, even while it is invalid (a reload keeps it)."""
        self.show(state.edited)

    def close(self) -> None:
        """Nothing runs for the address."""

"""How many tabs the page holds at once, and the polite refusal beyond it.

Each open tab costs the server its frames; past what the machine holds, every tab would
slow down together. So the app counts the page's open websockets (one per tab) and, once
``limit`` are open, answers a new visit to ``/`` with a page that says the class is full
(HTTP 503, ``Retry-After``; it tries again by itself) and closes any further page socket
with code 1013 (try again later). The limit is the setting ``max_tabs``
(``CARTPOLE_FTC_MAX_TABS``).
"""

from __future__ import annotations

import threading
from importlib.resources import files

from cartpole_ftc.settings import Settings

RETRY_AFTER = 30  # s, as the full page's own refresh
TRY_AGAIN_LATER = 1013  # websocket close code (RFC 6455 registry)


class Capacity:
    """The open tabs of the page and their limit; thread-safe."""

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.open = 0
        self._lock = threading.Lock()

    @property
    def full(self) -> bool:
        """True when no further tab may open."""
        with self._lock:
            return self.open >= self.limit

    def enter(self) -> bool:
        """Count a tab in; False (and not counted) when the class is full."""
        with self._lock:
            if self.open >= self.limit:
                return False
            self.open += 1
            return True

    def leave(self) -> None:
        """A counted tab has closed."""
        with self._lock:
            self.open -= 1

    def refusal(self) -> str:
        """The close reason of a refused page socket (at most 123 bytes)."""
        return f"the class is full: {self.limit} tabs (CARTPOLE_FTC_MAX_TABS)"

    def full_page(self) -> bytes:
        """The page that says the class is full and how the teacher raises the limit."""
        template = files("cartpole_ftc.web").joinpath("full.html").read_text(encoding="utf-8")
        default = Settings.model_fields["max_tabs"].default
        return (
            template.replace("{open}", str(self.open))
            .replace("{limit}", str(self.limit))
            .replace("{default}", str(default))
            .encode()
        )

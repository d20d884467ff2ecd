"""HTTP/1.1 as the server speaks it: uvicorn's h11 protocol with a deadline on each request's
line and headers.

uvicorn times out a connection left idle after an answer (``timeout_keep_alive``), but not
one that is still sending its request's headers: a client that sends a byte every few
seconds (a "slowloris") holds its connection for ever, and enough of them hold every one
the server may open. Here a connection must finish its request line and headers within
``header_timeout`` s of connecting, or of its previous answer; past it the connection is
closed without an answer. The body and a websocket's messages are not under this deadline
(the body's size is bounded elsewhere, a websocket has its own idle limit).
"""

from __future__ import annotations

import asyncio
from typing import Any

from uvicorn.protocols.http.h11_impl import H11Protocol


def bounded_h11(header_timeout: float) -> type[H11Protocol]:
    """uvicorn's h11 protocol, closing a connection whose request line and headers take
    longer than ``header_timeout`` s."""

    class BoundedH11Protocol(H11Protocol):
        """h11 with a deadline on each request's headers (see the module)."""

        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self._headers_due: asyncio.TimerHandle | None = None
            self._awaited_after: object = None  # the scope of the last request, when armed

        def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
            super().connection_made(transport)
            self._arm()

        def data_received(self, data: bytes) -> None:
            super().data_received(data)
            if self._headers_due is not None and self.scope is not self._awaited_after:
                self._disarm()  # a request's headers are complete: its scope is new

        def on_response_complete(self) -> None:
            super().on_response_complete()
            if not self.transport.is_closing():
                self._arm()  # the next request on this connection has its own deadline

        def connection_lost(self, exc: Exception | None) -> None:
            self._disarm()
            super().connection_lost(exc)

        def _arm(self) -> None:
            self._disarm()
            self._awaited_after = self.scope
            self._headers_due = self.loop.call_later(header_timeout, self._headers_late)

        def _disarm(self) -> None:
            if self._headers_due is not None:
                self._headers_due.cancel()
                self._headers_due = None

        def _headers_late(self) -> None:
            self._headers_due = None
            if not self.transport.is_closing():
                self.transport.close()

    return BoundedH11Protocol

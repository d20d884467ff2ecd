"""The one-port websocket relay: the browser's viser socket on ``/`` to the loopback viser.

viser's page opens its websocket on the URL it was loaded from, offering the subprotocol
``viser-v<version>``. The relay accepts that subprotocol (the browser fails the handshake
otherwise), opens the same to the viser server on 127.0.0.1 without compression and
without a message-size limit, and forwards every message unchanged in both directions;
close codes and reasons pass through, and when either side ends the other is closed.
The browser's Host header travels upstream so that a tab can show commands that name
the address its user typed, and its client key (its address) so that the tab's work is
queued as that client's; so do the page's address and width (cookies set by
``web/page.js``), so that a tab opens the settings its link names. A page of another
origin is refused before the relay opens (:mod:`cartpole_ftc.service.origins`), and so
is a tab past the page's capacity (:mod:`cartpole_ftc.viewer.capacity`). With several page
processes (:mod:`cartpole_ftc.viewer.hosts`) a tab goes to the living one with the fewest
tabs (none alive: 1013, try again); one that fails to open the connection (dying) passes
the tab on to the next living one.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import Iterable, Iterator

from fastapi import APIRouter, WebSocket
from starlette.websockets import WebSocketDisconnect, WebSocketState
from websockets.asyncio.client import ClientConnection, connect
from websockets.exceptions import ConnectionClosed, InvalidHandshake
from websockets.typing import Subprotocol

from cartpole_ftc.service.clients import client_of
from cartpole_ftc.service.origins import refuse_foreign
from cartpole_ftc.viewer.capacity import TRY_AGAIN_LATER
from cartpole_ftc.viewer.hosts import PageHost, PageHosts

log = logging.getLogger(__name__)

SUBPROTOCOL_PREFIX = "viser-v"
FORWARDED_FOR = "X-Forwarded-For"
FORWARDED_HOST = "X-Forwarded-Host"
FORWARDED_PROTO = "X-Forwarded-Proto"
# The page's own address and width, from the cookies web/page.js sets (see viewer/address.py).
FORWARDED_PAGE = "X-Cartpole-Page"
FORWARDED_WIDTH = "X-Cartpole-Width"
NO_PAGE_PROCESS = "the 3D viewer is restarting; try again in a few seconds"
# s for a page process to take a tab's websocket: a living one busy building other tabs (or
# sharing the cores with a page process starting beside it) can take seconds, and a tab kept
# waiting loads later, where a refused one shows the user an error.
UPSTREAM_OPEN_TIMEOUT = 60.0
# Codes a peer may not send in a close frame (RFC 6455 §7.4.1); they become 1000 / 1011.
_RESERVED = {1005: 1000, 1006: 1011, 1015: 1011}

router = APIRouter()


@router.websocket("/")
async def viewer_socket(websocket: WebSocket) -> None:
    """The viser client's websocket, relayed to the app's loopback viser server; refused
    with 1013 once the class is full (see :mod:`cartpole_ftc.viewer.capacity`)."""
    if await refuse_foreign(websocket, websocket.app.state.settings):
        return
    capacity = websocket.app.state.capacity
    if not capacity.enter():
        await websocket.accept(subprotocol=chosen_subprotocol(_offered(websocket)))
        await websocket.close(code=TRY_AGAIN_LATER, reason=capacity.refusal())
        return
    hosts = websocket.app.state.page_hosts
    host = None if hosts is None else hosts.enter()
    if hosts is not None and host is None:  # every page process has died: being replaced
        capacity.leave()
        await websocket.accept(subprotocol=chosen_subprotocol(_offered(websocket)))
        await websocket.close(code=TRY_AGAIN_LATER, reason=NO_PAGE_PROCESS)
        return
    placed = None if host is None else _Placement(hosts, host)
    try:
        ports = [websocket.app.state.viser.get_port()] if placed is None else placed.ports()
        await relay(websocket, ports)
    finally:
        if placed is not None:
            placed.leave()
        capacity.leave()


class _Placement:
    """A tab's page process: the one it entered, or, when that one fails to open the
    connection, the next living one not yet tried; the tab is counted on one at a time."""

    def __init__(self, hosts: PageHosts, host: PageHost) -> None:
        self.hosts = hosts
        self.host: PageHost | None = host
        self.tried = [host]

    def ports(self) -> Iterator[int]:
        """The port to try, then, each time the one before is given up, the next."""
        while self.host is not None:
            yield self.host.port
            self.hosts.leave(self.host)  # it did not take the tab
            self.host = self.hosts.enter(excluding=self.tried)
            if self.host is not None:
                self.tried.append(self.host)

    def leave(self) -> None:
        """The tab has closed."""
        if self.host is not None:
            self.hosts.leave(self.host)


def _offered(websocket: WebSocket) -> list[str]:
    return list(websocket.scope.get("subprotocols", []))


def chosen_subprotocol(offered: list[str]) -> str | None:
    """The first ``viser-v…`` subprotocol the browser offered, if any."""
    return next((p for p in offered if p.startswith(SUBPROTOCOL_PREFIX)), None)


def sendable(code: int | None) -> int:
    """A close code that may be sent on: reserved or missing ones become 1000 or 1011."""
    if code is None:
        return 1000
    return _RESERVED.get(code, code)


async def relay(browser: WebSocket, ports: Iterable[int]) -> None:
    """Relay one browser websocket to ws://127.0.0.1:<port> until either side closes: the
    first of ``ports`` whose viser server opens the connection (one that refuses it, drops
    it or times out is logged and the next tried; none: 1011)."""
    protocol = chosen_subprotocol(_offered(browser))
    if protocol is None:
        await browser.close(code=1002, reason="expected a viser-v<version> subprotocol")
        return
    await browser.accept(subprotocol=protocol)
    headers = {
        FORWARDED_FOR: client_of(browser),
        FORWARDED_HOST: browser.headers.get("host", ""),
        FORWARDED_PROTO: "https" if browser.url.scheme == "wss" else "http",
        FORWARDED_PAGE: browser.cookies.get("cartpole_page", ""),
        FORWARDED_WIDTH: browser.cookies.get("cartpole_width", ""),
    }
    for port in ports:
        try:
            upstream = await connect(
                f"ws://127.0.0.1:{port}",
                subprotocols=[Subprotocol(protocol)],
                max_size=None,
                compression=None,
                additional_headers=headers,
                open_timeout=UPSTREAM_OPEN_TIMEOUT,
            )
        except (OSError, InvalidHandshake, TimeoutError) as failed:
            # A dying page process refuses, or accepts and drops, the connection; the next
            # living one may take the tab.
            log.warning("the viser server on port %d did not take a tab: %r", port, failed)
            continue
        async with upstream:
            await _pump(browser, upstream)
        return
    await _close(browser, 1011, "the 3D viewer is not available")


async def _pump(browser: WebSocket, upstream: ClientConnection) -> None:
    down = asyncio.create_task(_downstream(browser, upstream))
    up = asyncio.create_task(_upstream(browser, upstream))
    await asyncio.wait({down, up}, return_when=asyncio.FIRST_COMPLETED)
    for task in (down, up):
        task.cancel()
        with contextlib.suppress(asyncio.CancelledError, Exception):
            await task
    await _close(browser, sendable(upstream.close_code), upstream.close_reason or "")
    await upstream.close()


async def _downstream(browser: WebSocket, upstream: ClientConnection) -> None:
    """viser → browser, until viser closes."""
    with contextlib.suppress(ConnectionClosed):
        async for message in upstream:
            if isinstance(message, bytes):
                await browser.send_bytes(message)
            else:
                await browser.send_text(message)


async def _upstream(browser: WebSocket, upstream: ClientConnection) -> None:
    """browser → viser, until the browser goes; its close code is passed on."""
    try:
        while True:
            message = await browser.receive()
            if message["type"] == "websocket.disconnect":
                await upstream.close(sendable(message.get("code")), message.get("reason") or "")
                return
            if message.get("bytes") is not None:
                await upstream.send(message["bytes"])
            elif message.get("text") is not None:
                await upstream.send(message["text"])
    except (WebSocketDisconnect, ConnectionClosed):
        return


async def _close(browser: WebSocket, code: int, reason: str) -> None:
    if browser.client_state == WebSocketState.CONNECTED:
        with contextlib.suppress(RuntimeError, OSError):
            await browser.close(code=code, reason=reason)

"""A tab without a browser: viser's websocket protocol spoken by a few lines of asyncio.

The classroom load plays a class with these; the tests and the tabs benchmark use the same
client. Many of them measure what a class of tabs costs the server far more cheaply than
as many Chromium pages. A tab connects to the app's ``/`` with the ``viser-v<version>``
subprotocol and sends a camera message (the server builds a tab's page only after the
first one); it then reads viser's message windows, finds its Run button, presses it as the
page does (a ``GuiUpdateMessage`` setting the button's value) and counts its *pose
updates*: the windows that move the cart (a ``SetPositionMessage`` of ``/track/cart``).

viser's wire format, server to client (``viser/infra/_infra.py``, ``_message_producer``):
8 bytes msgpack length, 8 bytes compressed length (both little-endian), the zstd-compressed
msgpack ``{"messages": [...], ...}``, then the raw binary buffers (charts), which are not
read here. Client to server: one plain msgpack message with its ``type``.

Times are ``time.monotonic()`` seconds: one clock for every process of a machine, so that
the classroom's member processes measure over one window.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from dataclasses import dataclass, field
from importlib.metadata import version
from typing import Any

import msgspec
import zstandard
from websockets.asyncio.client import ClientConnection, connect
from websockets.exceptions import ConnectionClosed
from websockets.typing import Origin, Subprotocol

# viser's version from its metadata: importing viser itself takes seconds, and a class's
# member processes each need only this string.
SUBPROTOCOL = Subprotocol(f"viser-v{version('viser')}")
CART = "/track/cart"
RUN_LABEL = "Run"
CAMERA: dict[str, Any] = {
    "type": "ViewerCameraMessage",
    "wxyz": (1.0, 0.0, 0.0, 0.0),
    "position": (0.0, -2.9, 0.95),
    "fov": 1.0,
    "near": 0.01,
    "far": 1000.0,
    "image_height": 720,
    "image_width": 1280,
    "look_at": (0.0, 0.0, 0.4),
    "up_direction": (0.0, 0.0, 1.0),
}


def decode_window(raw: bytes, decompressor: zstandard.ZstdDecompressor) -> list[dict]:
    """The messages of one server-to-client websocket message (binary buffers skipped)."""
    size = int.from_bytes(raw[0:8], "little")
    compressed = int.from_bytes(raw[8:16], "little")
    inner = decompressor.decompress(raw[16 : 16 + compressed], max_output_size=size)
    return msgspec.msgpack.decode(inner)["messages"]


def set_value(uuid: str, value: Any) -> bytes:
    """The message an edit of the input ``uuid`` to ``value`` sends."""
    return msgspec.msgpack.encode(
        {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}}
    )


def press(uuid: str) -> bytes:
    """The message a click on the button ``uuid`` sends."""
    return set_value(uuid, True)


def pose_rate(poses: list[float], since: float, until: float) -> float:
    """Pose updates per second among the times ``poses`` between two times, s."""
    count = sum(1 for t in poses if since <= t < until)
    return count / (until - since) if until > since else 0.0


@dataclass
class Tab:
    """One simulated tab: its socket, its controls by label, the times of its poses."""

    url: str  # ws://host:port/
    source: str | None = None  # the local address to connect from (a client of its own)
    origin: str | None = None  # the page's address, sent as a browser sends it (Origin)
    socket: ClientConnection | None = None
    controls: dict[str, str] = field(default_factory=dict)  # label → uuid
    values: dict[str, Any] = field(default_factory=dict)  # label → initial value
    poses: list[float] = field(default_factory=list)  # time.monotonic() of each pose window
    windows: int = 0
    received: int = 0  # bytes
    closed: str | None = None  # why the server closed the tab, if it did
    keep: bool = False  # keep every window's messages in ``windows_kept``
    windows_kept: list[list[dict]] = field(default_factory=list)
    _reader: asyncio.Task | None = None
    _ready: asyncio.Event = field(default_factory=asyncio.Event)

    async def open(self, timeout: float = 60.0) -> None:
        """Connect, introduce the camera and wait until the page is built: its Run button
        and its cart's first pose have arrived."""
        self.socket = await connect(
            self.url,
            subprotocols=[SUBPROTOCOL],
            max_size=None,
            compression=None,
            open_timeout=timeout,
            local_addr=(self.source, 0) if self.source else None,
            origin=Origin(self.origin) if self.origin else None,
        )
        self._reader = asyncio.create_task(self._read())
        with contextlib.suppress(ConnectionClosed):  # refused at once: ``closed`` says why
            await self.socket.send(msgspec.msgpack.encode(CAMERA))
        await asyncio.wait_for(self._ready.wait(), timeout)

    async def press(self, label: str = RUN_LABEL) -> None:
        """Click the button labelled ``label``."""
        assert self.socket is not None
        await self.socket.send(press(self.controls[label]))

    async def edit(self, label: str, value: Any) -> None:
        """Change the input labelled ``label`` to ``value``."""
        assert self.socket is not None
        await self.socket.send(set_value(self.controls[label], value))

    def rate(self, since: float, until: float) -> float:
        """Pose updates per second between two ``time.monotonic()`` times."""
        return pose_rate(self.poses, since, until)

    async def close(self) -> None:
        """Close the socket and stop reading."""
        if self.socket is not None:
            with contextlib.suppress(Exception):
                await self.socket.close()
        if self._reader is not None:
            self._reader.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await self._reader

    async def _read(self) -> None:
        assert self.socket is not None
        decompressor = zstandard.ZstdDecompressor()
        try:
            async for raw in self.socket:
                self.received += len(raw)
                if isinstance(raw, bytes) and len(raw) >= 16:
                    self._window(decode_window(raw, decompressor))
        except ConnectionClosed:
            pass
        finally:
            self.closed = (
                f"{self.socket.close_code} {self.socket.close_reason}" if self.socket else "?"
            )
            self._ready.set()  # an open() still waiting learns of the close

    def _window(self, messages: list[dict]) -> None:
        self.windows += 1
        if self.keep:
            self.windows_kept.append(messages)
        moved = False
        for message in messages:
            kind = message.get("type", "")
            if kind == "SetPositionMessage" and message.get("name") == CART:
                moved = True
            elif kind.startswith("Gui") and kind.endswith("Message") and "props" in message:
                label = message["props"].get("label")
                if label and "uuid" in message:
                    self.controls[label] = message["uuid"]
                    self.values[label] = message.get("value")
        if moved:
            self.poses.append(time.monotonic())
            if RUN_LABEL in self.controls:
                self._ready.set()

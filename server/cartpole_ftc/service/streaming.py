"""One websocket client of ``/api/stream``: its commands, and the run being played to it.

A run is simulated whole on the worker pool first (a 40 s run costs milliseconds), then its
samples are sent in ``frames`` messages, paced by a :class:`~.clock.SimClock` ticking
``stream_fps`` times a second, so that simulated time advances at ``speed`` × wall time. A
session has at most one run: ``start`` replaces it, ``stop`` ends it, and a disconnect
cancels it at once (the pacing task is cancelled; a simulation not yet started is dropped
from the pool's queue). The protocol's messages are in :mod:`.messages`.

The server holds at most ``max_streams`` sessions, and ``max_client_streams`` of one client
(a job's events websocket counts as one);
a session silent for ``stream_idle_timeout`` s with nothing playing is closed (1001).
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from fastapi import WebSocket
from starlette.websockets import WebSocketDisconnect

from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.service import messages
from cartpole_ftc.service.clock import SimClock
from cartpole_ftc.service.pool import FairPool, PoolFullError
from cartpole_ftc.systems.registry import run

log = logging.getLogger(__name__)

BURST_ROWS = 1000  # most samples in one frames message (about 200 kB of JSON)
TIME_EPS = 1e-9  # s: a sample at exactly the clock's time is due
TRY_AGAIN_LATER = 1013  # websocket close code
GOING_AWAY = 1001  # websocket close code: the server ends an idle session


class StreamRegistry:
    """The sessions streaming now: at most ``limit`` in all, ``client_limit`` per client."""

    def __init__(self, limit: int, client_limit: int | None = None) -> None:
        self.limit = limit
        self.client_limit = client_limit or limit
        self.sessions: dict[object, str] = {}  # session (or a job's events socket) → client

    def refusal(self, client: str) -> str | None:
        """Why a new session of ``client`` must be turned away, or None."""
        if len(self.sessions) >= self.limit:
            return (
                f"the server is streaming to {self.limit} clients, its limit "
                "(CARTPOLE_FTC_MAX_STREAMS); retry later"
            )
        if sum(1 for owner in self.sessions.values() if owner == client) >= self.client_limit:
            return (
                f"{client} has {self.client_limit} streams open, its limit "
                "(CARTPOLE_FTC_MAX_CLIENT_STREAMS); close one first"
            )
        return None

    @contextmanager
    def holding(self, session: object, client: str) -> Iterator[None]:
        """Count ``session`` as ``client``'s while the block runs."""
        self.sessions[session] = client
        try:
            yield
        finally:
            self.sessions.pop(session, None)


async def serve_stream(
    websocket: WebSocket,
    pool: FairPool,
    client: str,
    streams: StreamRegistry,
    fps: float,
    idle_timeout: float,
) -> None:
    """Accept a client and serve it until it leaves; turn it away when a limit is reached."""
    if not await admitted(websocket, streams, client):
        return
    session = StreamSession(websocket, pool, client, fps, idle_timeout)
    with streams.holding(session, client):
        await session.serve()


async def admitted(websocket: WebSocket, streams: StreamRegistry, client: str) -> bool:
    """Accept the websocket; if the server or ``client`` has as many streams open as
    allowed, say why in an error message and close it (1013): whether it may go on."""
    await websocket.accept()
    reason = streams.refusal(client)
    if reason is None:
        return True
    refusal = [{"type": "too_many_streams", "loc": [], "msg": reason}]
    await websocket.send_text(messages.encode(messages.error(refusal)))
    await websocket.close(code=TRY_AGAIN_LATER)
    return False


class StreamSession:
    """A client's commands, and at most one run being played to it."""

    def __init__(
        self,
        websocket: WebSocket,
        pool: FairPool,
        client: str,
        fps: float,
        idle_timeout: float = 300.0,
    ) -> None:
        self._ws = websocket
        self._pool = pool
        self._client = client
        self._idle_timeout = idle_timeout  # s without a message or a run before closing
        self._tick = 1.0 / fps  # wall s between two frames messages
        self.clock = SimClock()
        self.task: asyncio.Task | None = None  # the run being played
        self._resumed = asyncio.Event()
        self._resumed.set()
        self._send_lock = asyncio.Lock()
        self._open = True

    async def serve(self) -> None:
        """Answer the client's commands until it disconnects, then cancel its run."""
        try:
            while True:
                try:
                    message = await asyncio.wait_for(self._ws.receive(), self._idle_timeout)
                except TimeoutError:
                    if self.task is not None and not self.task.done():
                        continue  # a run is playing: the client is watching, not idle
                    await self._ws.close(GOING_AWAY, "idle for too long")
                    return
                if message["type"] == "websocket.disconnect":
                    return
                await self._handle(message.get("text") or message.get("bytes") or "")
        finally:
            self._open = False
            await self._cancel()

    async def _handle(self, data: str | bytes) -> None:
        try:
            command = messages.parse(data)
        except messages.BadMessageError as bad:
            await self._send(messages.error(bad.detail))
            return
        match command:
            case messages.Start():
                await self._start(command.request, command.speed)
            case messages.Stop():
                await self._cancel()
                await self._send(messages.stopped())
            case messages.Pause():
                self.clock.pause()
                self._resumed.clear()
            case messages.Resume():
                self.clock.resume()
                self._resumed.set()
            case messages.SetSpeed():
                self.clock.set_speed(command.value)

    async def _start(self, request: SimulationRequest, speed: float) -> None:
        await self._cancel()
        self.clock = SimClock(speed)
        self._resumed.set()
        self.task = asyncio.create_task(self._play(request))

    async def _play(self, request: SimulationRequest) -> None:
        try:
            # Not limited as a job: a client's streams are bounded (max_client_streams), and
            # each has at most one run.
            outcome = await self._pool.run(self._client, run, request, limited=False)
            await self._send(messages.meta(request, outcome))
            await self._pace(outcome.samples, outcome.columns)
            await self._send(messages.done(outcome))
        except PoolFullError as busy:
            await self._send(messages.error([{"type": "busy", "loc": [], "msg": str(busy)}]))
        except Exception:
            log.exception("stream run failed")
            failure = [{"type": "internal_error", "loc": [], "msg": "the run failed; a bug"}]
            await self._send(messages.error(failure))

    async def _pace(self, samples: np.ndarray, columns: tuple[str, ...]) -> None:
        times = samples[:, 0]
        self.clock.restart()
        sent = 0
        while sent < len(samples):
            await self._resumed.wait()
            end = self._due(times, sent)
            if end > sent:
                await self._send(messages.frames(samples[sent:end], columns))
                self.clock.reach(float(times[end - 1]))
                sent = end
            await asyncio.sleep(0 if self.clock.speed == 0 else self._tick)

    def _due(self, times: np.ndarray, sent: int) -> int:
        """Index past the last sample due now (all of them at speed 0), at most a burst."""
        if self.clock.speed == 0:
            end = len(times)
        else:
            end = int(np.searchsorted(times, self.clock.now() + TIME_EPS, side="right"))
        return min(end, sent + BURST_ROWS)

    async def _send(self, message: dict[str, Any]) -> None:
        if not self._open:
            return
        text = messages.encode(message)
        async with self._send_lock:
            try:
                await self._ws.send_text(text)
            except (WebSocketDisconnect, RuntimeError):
                # The client has gone (Starlette raises RuntimeError for a closed socket);
                # the receive loop sees the disconnect and cancels the run.
                self._open = False

    async def _cancel(self) -> None:
        task, self.task = self.task, None
        if task is not None and not task.done():
            task.cancel()
            await asyncio.wait([task])

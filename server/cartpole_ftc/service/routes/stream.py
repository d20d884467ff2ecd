"""``WS /api/stream``: a run's samples, paced in simulated time (protocol: service.messages)."""

from __future__ import annotations

from fastapi import APIRouter, WebSocket

from cartpole_ftc.service.deps import Client, Limits, Pool, Streams
from cartpole_ftc.service.origins import refuse_foreign
from cartpole_ftc.service.streaming import serve_stream

router = APIRouter(prefix="/api", tags=["stream"])


@router.websocket("/stream")
async def stream(
    websocket: WebSocket, pool: Pool, client: Client, limits: Limits, streams: Streams
) -> None:
    """Stream runs to one client until it disconnects (a page of another origin is refused)."""
    if await refuse_foreign(websocket, limits):
        return
    fps, idle = limits.stream_fps, limits.stream_idle_timeout
    await serve_stream(websocket, pool, client, streams, fps, idle)

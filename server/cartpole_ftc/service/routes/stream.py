"""``WS /api/stream``: a run's samples, paced in simulated time (protocol: service.messages)."""

from __future__ import annotations

from fastapi import APIRouter, WebSocket

from cartpole_ftc.service.deps import Jobs, Limits, Streams
from cartpole_ftc.service.streaming import serve_stream

router = APIRouter(prefix="/api", tags=["stream"])


@router.websocket("/stream")
async def stream(websocket: WebSocket, jobs: Jobs, limits: Limits, streams: Streams) -> None:
    """Stream runs to one client until it disconnects."""
    await serve_stream(websocket, jobs, streams, limits.stream_fps)

"""``cartpole-ftc serve``: the app under uvicorn."""

from __future__ import annotations

import uvicorn

from cartpole_ftc.service.app import create_app
from cartpole_ftc.settings import get_settings


def serve(host: str = "127.0.0.1", port: int = 8000) -> None:
    """Serve the app on ``host:port`` (loopback unless told otherwise) until interrupted."""
    settings = get_settings()
    uvicorn.run(
        create_app(settings),
        host=host,
        port=port,
        # Compression tripled the server's CPU for a plot stream, for little gain on a LAN.
        ws_per_message_deflate=False,
        ws_max_size=settings.max_body_bytes,
        timeout_graceful_shutdown=5,
    )

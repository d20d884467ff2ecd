"""``cartpole-ftc serve``: the app under uvicorn."""

from __future__ import annotations

import gc
import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

import uvicorn
from fastapi import FastAPI

from cartpole_ftc.results import simulate
from cartpole_ftc.service.app import create_app
from cartpole_ftc.settings import get_settings


def serve(host: str = "127.0.0.1", port: int = 8000, *, viewer: bool = True) -> None:
    """Serve the app on ``host:port`` (loopback unless told otherwise) until interrupted."""
    settings = get_settings()
    app = create_app(settings, viewer=viewer)
    warm_up()
    freeze_startup_heap()
    uvicorn.run(
        app,
        host=host,
        port=port,
        # Compression tripled the server's CPU for a plot stream, for little gain on a LAN.
        ws_per_message_deflate=False,
        ws_max_size=settings.max_body_bytes,
        timeout_graceful_shutdown=5,
    )


def warm_up() -> None:
    """Load the compiled loop (from numba's cache, or compile it once) before the first
    request, so that it is as fast as every later one."""
    for kind in ("api", "lqr", "none"):
        simulate({"controller": {"kind": kind}, "duration": 0.01})


def freeze_startup_heap() -> None:
    """Keep the objects made at startup (modules, compiled code, the app) out of garbage
    collection: they live as long as the process, and without them a full collection
    during a batch takes milliseconds, not a tenth of a second, so the loop stays free."""
    gc.collect()
    gc.freeze()


@contextmanager
def serving(app: FastAPI) -> Iterator[str]:
    """``app`` under uvicorn on 127.0.0.1 and a free port, in a thread of this process;
    yields its URL once it has started (for tests and benchmarks)."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    config = uvicorn.Config(
        app, host="127.0.0.1", port=port, ws_per_message_deflate=False, log_level="warning"
    )
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started:
        if not thread.is_alive() or time.monotonic() > deadline:
            raise RuntimeError("the server did not start")
        time.sleep(0.05)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(timeout=15)
        sock.close()

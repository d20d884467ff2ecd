"""``cartpole-ftc serve``: the app under uvicorn."""

from __future__ import annotations

import asyncio
import gc
import socket
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import uvicorn
from fastapi import FastAPI
from uvicorn import Config

from cartpole_ftc.results import warm_up
from cartpole_ftc.service.app import create_app
from cartpole_ftc.service.http_protocol import bounded_h11
from cartpole_ftc.service.owners import redact_access_log
from cartpole_ftc.settings import Settings, get_settings

# The page's frame thread, viser's loop and uvicorn's share one interpreter lock; handing it
# over every 1 ms instead of 5 ms keeps a health check or a REST answer from waiting behind
# several frames (p99 halved with 50 playing tabs on 2 cores). Page processes use it too.
SWITCH_INTERVAL = 0.001  # s


def serve(host: str = "127.0.0.1", port: int = 8000, *, viewer: bool = True) -> None:
    """Serve the app on ``host:port`` (loopback unless told otherwise) until interrupted."""
    settings = get_settings()
    app = create_app(settings, viewer=viewer)
    warm_up()
    freeze_startup_heap()
    sys.setswitchinterval(SWITCH_INTERVAL)
    Server(uvicorn_config(app, settings, host, port)).run()


def uvicorn_config(app: FastAPI, settings: Settings, host: str, port: int, **extra: Any) -> Config:
    """uvicorn's configuration of the app, with the settings' bounds on what a client sends.

    HTTP is parsed by h11, whose ``max_incomplete_event_size`` bounds the request line and
    headers (``max_header_bytes``; beyond it the answer is 400 and the connection closes):
    httptools, uvicorn's default when installed, reads headers of any size. They must also
    arrive within ``header_timeout`` s (:mod:`.http_protocol`), and a connection idle after
    an answer is closed after ``keep_alive_timeout`` s. Job tokens are blanked out of the
    access log (:func:`~.owners.redact_access_log`). X-Forwarded-*
    headers are believed only from ``trusted_proxies`` (uvicorn believes 127.0.0.1 by
    default, which would let any local process claim to be any client).
    """
    proxies = settings.proxies()
    redact_access_log()
    return Config(
        app,
        host=host,
        port=port,
        http=bounded_h11(settings.header_timeout),
        h11_max_incomplete_event_size=settings.max_header_bytes,
        timeout_keep_alive=settings.keep_alive_timeout,
        proxy_headers=bool(proxies),
        forwarded_allow_ips=proxies or None,
        # Compression tripled the server's CPU for a plot stream, for little gain on a LAN.
        ws_per_message_deflate=False,
        ws_max_size=settings.max_message_bytes,
        timeout_graceful_shutdown=5,
        **extra,
    )


class Server(uvicorn.Server):
    """uvicorn's server, which starts the pool's bulk process with the app (so that the
    first batch does not wait a second or two for it), and at shutdown first answers the
    work still waiting 503.

    uvicorn stops accepting connections, then waits for the open requests (at most
    ``timeout_graceful_shutdown`` s) before the app's lifespan ends; closing the pool first
    lets those requests end at once with 503 + Retry-After instead of being cut off.
    """

    async def startup(self, sockets: Any = None) -> None:
        await super().startup(sockets)  # the app's lifespan, which makes the pool, comes first
        pool = getattr(self.config.app.state, "pool", None)
        if pool is not None and pool.bulk is not None:
            threading.Thread(target=pool.bulk.start, name="bulk-start", daemon=True).start()

    async def shutdown(self, sockets: Any = None) -> None:
        pool = getattr(self.config.app.state, "pool", None)
        if pool is not None:
            await asyncio.to_thread(pool.shutdown)  # running calls end within a chunk
        await super().shutdown(sockets)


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
    settings = app.state.settings
    server = Server(uvicorn_config(app, settings, "127.0.0.1", port, log_level="warning"))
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

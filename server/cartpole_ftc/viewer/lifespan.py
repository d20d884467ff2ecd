"""The viser server behind the page: started and stopped with the FastAPI app.

The viser server listens on 127.0.0.1 only, on a port the OS picks; browsers reach it
through :mod:`cartpole_ftc.viewer.relay` on the app's own port. Each tab that connects
gets a :class:`~cartpole_ftc.viewer.session.Session`, closed when the tab goes. The tabs
share one :class:`~cartpole_ftc.viewer.frames.FrameScheduler` (``app.state.frames``) and
the service's fair worker pool (``app.state.pool``) for their simulations.
"""

from __future__ import annotations

import asyncio
import contextlib
import functools
import io
import threading
import warnings
from collections.abc import AsyncIterator, Callable, Mapping
from concurrent.futures import Future
from contextlib import asynccontextmanager

import viser
from fastapi import FastAPI

from cartpole_ftc.results import warm_up
from cartpole_ftc.service.background import JobService
from cartpole_ftc.viewer import bad_messages
from cartpole_ftc.viewer.address import css_width, from_cookie
from cartpole_ftc.viewer.capacity import Capacity
from cartpole_ftc.viewer.events import LANES, close_lane
from cartpole_ftc.viewer.frames import FrameScheduler
from cartpole_ftc.viewer.hosts import PageHosts
from cartpole_ftc.viewer.relay import (
    FORWARDED_FOR,
    FORWARDED_HOST,
    FORWARDED_PAGE,
    FORWARDED_PROTO,
    FORWARDED_WIDTH,
)
from cartpole_ftc.viewer.scene import DESKTOP_CAMERA
from cartpole_ftc.viewer.session import Session, Submit

FALLBACK_ORIGIN = "http://127.0.0.1:8000"
TITLEBAR: viser.theme.TitlebarConfig = {
    "buttons": (
        {"text": "About the method", "icon": "Description", "href": "/about"},
        {"text": "Guides", "icon": None, "href": "/guide/"},
        {"text": "REST API (/docs)", "icon": None, "href": "/docs"},
    ),
    "image": None,
}


Workers = Callable[[str], Submit]  # a tab's client address → its way onto the workers


class Sessions:
    """The open tabs of one viser server, by client id."""

    def __init__(
        self,
        server: viser.ViserServer,
        frames: FrameScheduler,
        workers: Workers,
        jobs: JobService | None = None,
    ) -> None:
        self.server = server
        self.frames = frames
        self.workers = workers
        self.jobs = jobs  # the app's background jobs, for the Map, Robustness and Tune panels
        self.lock = threading.Lock()
        self.open: dict[int, Session] = {}
        self.building: dict[int, Future] = {}  # tabs whose page is queued or being built
        self.gone: set[int] = set()  # tabs that left while their page was being built
        server.on_client_connect(self.connect)
        server.on_client_disconnect(self.disconnect)

    async def connect(self, client: viser.ClientHandle) -> None:
        """Build a new tab's private page in its lane (see :mod:`.events`): on the page's
        shared threads, not one of viser's, and before any of the tab's own events."""
        with self.lock:
            self.building[client.client_id] = LANES.submit(client.client_id, self.build, client)

    def build(self, client: viser.ClientHandle) -> None:
        """Build a tab's page and show its default preset."""
        headers = self.headers_of(client.client_id)
        session = Session(
            client,
            origin_of(headers),
            self.frames,
            self.workers(headers.get(FORWARDED_FOR, "unknown")),
            from_cookie(headers.get(FORWARDED_PAGE)),
            css_width(headers.get(FORWARDED_WIDTH)),
            jobs=self.jobs,
        )
        with self.lock:
            self.building.pop(client.client_id, None)
            if client.client_id in self.gone:
                self.gone.discard(client.client_id)
                return
            self.open[client.client_id] = session
        session.start()

    async def disconnect(self, client: viser.ClientHandle) -> None:
        """A tab has closed or reloaded: nothing more is drawn or simulated for it."""
        with self.lock:
            session = self.open.pop(client.client_id, None)
            building = self.building.pop(client.client_id, None)
            if building is not None and not building.cancel():
                self.gone.add(client.client_id)  # being built: dropped once it is
        close_lane(client.client_id)
        if session is not None:
            session.close()

    def close(self) -> None:
        """Stop every tab (the app is shutting down)."""
        with self.lock:
            sessions, self.open = list(self.open.values()), {}
        for session in sessions:
            session.close()

    def headers_of(self, client_id: int) -> Mapping[str, str]:
        """The headers of a tab's websocket handshake as the relay sent them; empty if
        unknown. viser does not expose them, so this reads its connection table; viser is
        pinned to one version."""
        connections = getattr(self.server._websock_server, "_live_connections", {})
        request = getattr(connections.get(client_id), "request", None)
        return request.headers if request is not None else {}


def origin_of(headers: Mapping[str, str]) -> str:
    """The origin the tab's browser used (``http://host:port``), from the headers the relay
    forwards, for the ``curl`` commands it shows."""
    host = headers.get(FORWARDED_HOST)
    proto = headers.get(FORWARDED_PROTO, "http")
    return f"{proto}://{host}" if host else FALLBACK_ORIGIN


def page_workers(app: FastAPI) -> Workers:
    """A tab's simulations go to the service's fair pool (``app.state.pool``) as its
    client's: the same bounded threads as the API's runs, served in turn with them."""
    pool = app.state.pool
    return lambda client: functools.partial(pool.submit, client)


def start_viser() -> viser.ViserServer:
    """A viser server on loopback with the page's theme and camera."""
    # viser prints its own loopback address whatever ``verbose`` says; users need only the
    # app's, so that banner is swallowed.
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    bad_messages.install()
    server.gui.configure_theme(
        titlebar_content=TITLEBAR,
        show_logo=False,
        show_share_button=False,
        brand_color=(52, 98, 178),
    )
    server.gui.set_panel_label("Finite-time stabilisation of the cart–pole")
    server.scene.configure_default_lights(cast_shadow=False)
    server.initial_camera.position, server.initial_camera.look_at = DESKTOP_CAMERA
    server.initial_camera.up = (0.0, 0.0, 1.0)
    return server


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """The page for the app's lifetime: drawn here, or by page processes when the setting
    ``page_processes`` asks for more than one (``app.state.page_hosts``)."""
    settings = app.state.settings
    app.state.capacity = Capacity(settings.max_tabs)
    app.state.page_hosts = None
    count = settings.page_process_count()
    if count == 1:
        async with drawn_here(app):
            yield
        return
    hosts = await asyncio.to_thread(PageHosts.start, count)
    hosts.supervise()
    app.state.page_hosts = hosts
    try:
        yield
    finally:
        await asyncio.to_thread(hosts.stop)


@asynccontextmanager
async def drawn_here(app: FastAPI) -> AsyncIterator[None]:
    """Start viser on loopback in this process; ``app.state.viser`` holds it."""
    # A frame drawn while a tab is closing cannot be delivered; viser warns of each one.
    warnings.filterwarnings("ignore", message="Queued a .* on a closed connection")
    server = await asyncio.to_thread(start_viser)
    settings = app.state.settings
    frames = FrameScheduler(settings.frame_rate, settings.frame_budget)
    jobs = getattr(app.state, "background", None)
    sessions = Sessions(server, frames, page_workers(app), jobs)
    app.state.viser = server
    app.state.frames = frames
    app.state.viewer_sessions = sessions
    await asyncio.to_thread(warm_up)
    try:
        yield
    finally:
        sessions.close()
        frames.stop()
        await asyncio.to_thread(server.stop)

"""A real server and a real browser: uvicorn on a free loopback port, Debian's Chromium.

The browser tests need Chromium at /usr/bin/chromium (Playwright's own browser download
needs the internet); without it they are skipped with a message saying how to enable
them. Every page records its console errors and the URLs it requested, so that a test can
check that nothing failed and that nothing was fetched from outside the server.

Tabs are lit without viser's default environment map unless a test asks for the page as
shipped (``shipped_lighting``): in software WebGL, prefiltering that map costs a tab about
five seconds of both cores once it has opened, more than most tests take, and no test but
those that check the page as it is drawn looks at the lighting. Screenshots
($CARTPOLE_FTC_SCREENSHOTS) are always taken as shipped.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

import pytest
from fastapi import FastAPI

from cartpole_ftc.service.app import create_app
from cartpole_ftc.service.server import serving
from tests.support.browser import CHROMIUM, CHROMIUM_ARGS, DESKTOP

from .support import wait_ready

SKIP_MESSAGE = (
    f"Chromium not found at {CHROMIUM}: apt-get install chromium to run the browser tests"
)
PHONE = {"width": 390, "height": 844}
# Set to a folder (e.g. web/img) to keep the screenshots the tests take.
SCREENSHOTS = os.environ.get("CARTPOLE_FTC_SCREENSHOTS")

sync_api = pytest.importorskip("playwright.sync_api", reason="pip install playwright")
# An expected state is given 15 s to show, not Playwright's 5 s: on a busy machine a
# software-rendered page can take that long to draw a change (a passing test waits no longer).
sync_api.expect.set_options(timeout=15_000)


@dataclass
class Watched:
    """A page and what it did: console errors, page errors, every URL it requested."""

    page: object
    origin: str
    errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)

    def foreign_requests(self) -> list[str]:
        """Requests that went anywhere but the server's own origin (blob:/data: are local)."""
        own = urlsplit(self.origin)
        foreign = []
        for url in self.requests:
            parts = urlsplit(url)
            if parts.scheme in ("blob", "data"):
                continue
            if (parts.hostname, parts.port) != (own.hostname, own.port):
                foreign.append(url)
        return foreign


@pytest.fixture(scope="session")
def app() -> FastAPI:
    """The whole app: REST API and page."""
    return create_app()


@dataclass
class Lighting:
    """Whether the tabs that connect now are lit as shipped (viser's environment map)."""

    shipped: bool = bool(SCREENSHOTS)


LIGHTING = Lighting()


def light_plainly(client) -> None:
    """On its connection, a tab's scene is told to go without the environment map, unless
    the page is wanted as shipped; the message overtakes the map's prefiltering."""
    if not LIGHTING.shipped:
        client.scene.configure_environment_map(hdri=None)


@pytest.fixture(scope="session")
def server_url(app: FastAPI) -> Iterator[str]:
    """``app`` under uvicorn on 127.0.0.1, a free port, in this process."""
    with serving(app) as url:
        app.state.viser.on_client_connect(light_plainly)
        yield url


@pytest.fixture
def shipped_lighting() -> Iterator[None]:
    """Tabs opened by this test are lit as the product ships them."""
    before, LIGHTING.shipped = LIGHTING.shipped, True
    yield
    LIGHTING.shipped = before


@pytest.fixture(scope="session")
def browser() -> Iterator[object]:
    """Headless Debian Chromium with software WebGL."""
    if not CHROMIUM.exists():
        pytest.skip(SKIP_MESSAGE)
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(
            executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, headless=True
        )
        yield launched
        launched.close()


def open_page(
    browser, url: str, viewport: dict[str, int] = DESKTOP, path: str | None = "/"
) -> tuple[object, Watched]:
    """A new browser context (its own tab and storage) with a watched page on ``url`` +
    ``path`` (left blank with ``path=None``)."""
    context = browser.new_context(viewport=viewport, accept_downloads=True)
    page = context.new_page()
    watched = Watched(page, url)
    page.on("console", lambda m: m.type == "error" and watched.errors.append(m.text))
    page.on("pageerror", lambda e: watched.errors.append(str(e)))
    page.on("request", lambda r: watched.requests.append(r.url))
    if path is not None:
        page.goto(url + path)
    return context, watched


@pytest.fixture
def tab(browser, server_url) -> Iterator[Watched]:
    """One tab on the page, at 1280×720, ready (its status line is shown)."""
    context, watched = open_page(browser, server_url)
    wait_ready(watched.page)
    yield watched
    context.close()


def keep_screenshot(page, name: str) -> None:
    """Save a screenshot to $CARTPOLE_FTC_SCREENSHOTS/<name> when that is set."""
    if SCREENSHOTS:
        # Headless Chromium draws with SwiftShader, and viser says so in a notice that a
        # user with a GPU never sees: close it for the picture.
        notice = page.locator(".mantine-Notification-root", has_text="Software WebGL")
        if notice.count():
            notice.locator("button").first.click()
            notice.wait_for(state="hidden")
        folder = Path(SCREENSHOTS)
        folder.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(folder / name))

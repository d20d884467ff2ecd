"""A real server and a real browser: uvicorn on a free loopback port, Debian's Chromium.

The browser tests need Debian's Chromium, its headless shell or its full browser
(Playwright's own browser download needs the internet); without either they are skipped
with a message saying how to enable them. Every page records its console errors and the
URLs it requested, so that a test can check that nothing failed and that nothing was
fetched from outside the server.

Every page the ``tab`` fixtures load is checked when its test ends: it reported no
violation of the server's Content Security Policy and requested nothing outside the
server's origin.

Tabs are lit without viser's default environment map unless a test asks for the page as
shipped (``shipped_lighting``): in software WebGL, prefiltering that map costs a tab about
five seconds of both cores once it has opened, more than most tests take, and no test but
those that check the page as it is drawn looks at the lighting. Screenshots
($CARTPOLE_FTC_SCREENSHOTS) are always taken as shipped.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

import pytest
from fastapi import FastAPI

from cartpole_ftc.service.app import create_app
from cartpole_ftc.service.server import serving
from tests.support.browser import DESKTOP, TEST_ARGS, TEST_BROWSER

from .support import wait_ready

SKIP_MESSAGE = (
    f"Chromium not found at {TEST_BROWSER}: apt-get install chromium-headless-shell (or "
    "chromium) to run the browser tests"
)
PHONE = {"width": 390, "height": 844}
ACTION_TIMEOUT = 30_000  # ms: Playwright's own, which a test may raise for itself
# Set to a folder (e.g. web/img) to keep the screenshots the tests take.
SCREENSHOTS = os.environ.get("CARTPOLE_FTC_SCREENSHOTS")

sync_api = pytest.importorskip("playwright.sync_api", reason="pip install playwright")
# An expected state is given 15 s to show, not Playwright's 5 s: on a busy machine a
# software-rendered page can take that long to draw a change (a passing test waits no longer).
sync_api.expect.set_options(timeout=15_000)


# Records every CSP violation the page reports, from before its first script runs.
WATCH_VIOLATIONS = """
window.__cspViolations = [];
document.addEventListener('securitypolicyviolation', (e) => {
    const where = `${e.sourceFile}:${e.lineNumber}`;
    window.__cspViolations.push(`${e.violatedDirective} ${e.blockedURI} ${where}`);
});
"""


@dataclass
class Watched:
    """A page and what it did: console errors, page errors, every URL it requested."""

    page: object
    origin: str
    errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)
    in_flight: dict[object, str] = field(default_factory=dict)
    last_request: float = field(default_factory=time.monotonic)

    def console(self, message) -> None:
        if message.type == "error":
            self.errors.append(message.text)

    def page_error(self, error) -> None:
        self.errors.append(str(error))

    def started(self, request) -> None:
        self.requests.append(request.url)
        self.in_flight[request] = request.url
        self.last_request = time.monotonic()

    def ended(self, request) -> None:
        self.in_flight.pop(request, None)

    def wait_settled(self, quiet: float = 0.5, timeout: float = 60.0) -> None:
        """Wait until every request the page has made has finished or failed and none has
        started for ``quiet`` s (Playwright's "networkidle", but naming what is still in
        flight if it never comes)."""
        deadline = time.monotonic() + timeout
        while self.in_flight or time.monotonic() - self.last_request < quiet:
            if time.monotonic() > deadline:
                raise AssertionError(
                    f"requests still in flight after {timeout:.0f} s: "
                    f"{sorted(self.in_flight.values())}; the last started "
                    f"{time.monotonic() - self.last_request:.1f} s ago"
                )
            self.page.wait_for_timeout(100)  # lets Playwright deliver the page's events

    def violations(self) -> list[str]:
        """The CSP violations the page has reported (:data:`WATCH_VIOLATIONS` must have been
        added to it), and console errors that speak of the policy."""
        reported = self.page.evaluate("() => window.__cspViolations ?? ['not watched']")
        return reported + [e for e in self.errors if "Content Security Policy" in e]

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


@pytest.fixture(scope="package")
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


@pytest.fixture(scope="package")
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


@pytest.fixture(scope="package")
def browser() -> Iterator[object]:
    """Debian's Chromium, its headless shell where installed, with software WebGL."""
    if not TEST_BROWSER.exists():
        pytest.skip(SKIP_MESSAGE)
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(
            executable_path=str(TEST_BROWSER), args=TEST_ARGS, headless=True
        )
        yield launched
        launched.close()


def listeners(watched: Watched) -> tuple[tuple[str, Callable], ...]:
    """The page events ``watched`` records, with the method recording each."""
    return (
        ("console", watched.console),
        ("pageerror", watched.page_error),
        ("request", watched.started),
        ("requestfinished", watched.ended),
        ("requestfailed", watched.ended),
    )


def watch(page, url: str) -> Watched:
    """Record what ``page`` does from now on, as a :class:`Watched` of ``url``."""
    watched = Watched(page, url)
    for event, record in listeners(watched):
        page.on(event, record)
    return watched


def unwatch(watched: Watched) -> None:
    """Stop recording (the page goes on to another test)."""
    for event, record in listeners(watched):
        watched.page.remove_listener(event, record)


def new_tab(browser, viewport: dict[str, int]) -> tuple[object, object]:
    """A new browser context (its own storage) and its one page, which records the CSP
    violations of every document it loads."""
    context = browser.new_context(viewport=viewport, accept_downloads=True)
    page = context.new_page()
    page.add_init_script(WATCH_VIOLATIONS)
    return context, page


def open_page(
    browser, url: str, viewport: dict[str, int] = DESKTOP, path: str | None = "/"
) -> tuple[object, Watched]:
    """A new browser context (its own tab and storage) with a watched page on ``url`` +
    ``path`` (left blank with ``path=None``), its CSP violations recorded."""
    context, page = new_tab(browser, viewport)
    watched = watch(page, url)
    if path is not None:
        watched.page.goto(url + path)
    return context, watched


@pytest.fixture(scope="package")
def desktop_page(browser) -> Iterator[object]:
    """One browser tab at 1280×720 in which the tests' ``tab`` loads the page in turn.

    Loading the page again in a tab that exists costs Chromium about 2.7 CPU s, and in a new
    browser context about 3.3: the tab's renderer process and WebGL context are made once.
    Each test still gets a page of its own (a new document, a new session on the server); a
    test that needs storage or permissions of its own opens a context with :func:`open_page`.
    """
    context, page = new_tab(browser, DESKTOP)
    page.set_default_timeout(ACTION_TIMEOUT)
    yield page
    context.close()


@pytest.fixture
def tab_at(desktop_page, server_url) -> Iterator[Callable[[str], Watched]]:
    """Opens the page at an address of the test's choosing (a preset's link, a request in
    the fragment) in the worker's browser tab, ready (its status line is shown)."""
    opened: list[Watched] = []

    def open_at(path: str) -> Watched:
        watched = watch(desktop_page, server_url)
        opened.append(watched)
        desktop_page.goto(server_url + path)
        wait_ready(desktop_page)
        return watched

    try:
        yield open_at
        if opened:  # the page the test ended on (an earlier one's are gone)
            last = opened[-1]
            assert last.violations() == [], "the page broke the Content Security Policy"
        for watched in opened:
            assert watched.foreign_requests() == [], "a page went outside the server"
    finally:
        for watched in opened:
            unwatch(watched)
        desktop_page.goto("about:blank")  # the page closes: its session on the server ends
        desktop_page.context.clear_cookies()  # the next test is a new visitor (its own jobs)
        desktop_page.context.clear_permissions()
        desktop_page.set_default_timeout(ACTION_TIMEOUT)  # as a test may have raised it


@pytest.fixture
def tab(tab_at) -> Watched:
    """The page, freshly loaded at 1280×720 and ready (its status line is shown)."""
    return tab_at("/")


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

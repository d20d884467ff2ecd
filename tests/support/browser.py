"""Chromium as the browser tests and the page benchmark start it, and the probes both read
the page with: the cart's position in the 3D scene, the ms from a click to its first
motion, and what the server sent while a run played (rates in Hz, sizes in bytes).

The tests check behaviour with these probes (the cart moves, charts are decimated and
slower than poses) without asserting on wall time; the page benchmark times them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fastapi import FastAPI

# Debian's builds; Playwright's own download is not used. The page benchmark times the full
# browser a student runs. The tests drive Chromium's headless shell (Debian's
# chromium-headless-shell, the same engine and version without the desktop browser around
# it, as Playwright itself runs Chromium headless): a page costs about an eighth less CPU
# there. Where only the full browser is installed, the tests drive that.
CHROMIUM = Path("/usr/bin/chromium")
HEADLESS_SHELL = Path("/usr/lib/chromium/chromium-headless-shell")  # not its sh wrapper
TEST_BROWSER = HEADLESS_SHELL if HEADLESS_SHELL.exists() else CHROMIUM
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
]
# The tests draw WebGL without multisampling: software-rendered edges cost the GPU process
# about a sixth of its CPU, and no test looks at how smooth an edge is.
TEST_ARGS = [*CHROMIUM_ARGS, "--webgl-antialiasing-mode=none"]
DESKTOP = {"width": 1280, "height": 720}

CART_X = (
    "() => { const pose = window.__viserMutable?.nodePoseData?.['/track/cart'];"
    " return pose && pose.position ? pose.position[0] : null; }"
)

# Clicks a button (Run unless named) and resolves with the ms until the scene's cart pose
# first changes (null if it has not after 5 s); polled at every animation frame, as the
# user would see it.
FIRST_MOTION = """(name) => new Promise((resolve) => {
    const read = READ_CART_X;
    const start = read();
    const button = [...document.querySelectorAll('button')]
        .find((b) => b.textContent.trim() === (name ?? 'Run'));
    const clicked = performance.now();
    button.click();
    const poll = () => {
        const x = read();
        if (x !== null && x !== start) resolve(performance.now() - clicked);
        else if (performance.now() - clicked > 5000) resolve(null);
        else requestAnimationFrame(poll);
    };
    requestAnimationFrame(poll);
})""".replace("READ_CART_X", CART_X)


@dataclass(frozen=True)
class Playback:
    """What the server sent while one run played: rates in Hz, sizes in bytes."""

    pose_rate: float
    chart_rate: float
    poses: int
    charts: int
    largest_chart_update: int
    bytes_per_second: float


def first_motion_ms(page: Any, clicks: int = 3) -> list[float | None]:
    """For each of ``clicks`` Reset-then-Run, ms from the click to the cart's first motion."""
    page.wait_for_timeout(1000)  # the page has settled, as it has when a user clicks
    latencies = []
    for _ in range(clicks):
        page.get_by_role("button", name="Reset").click()
        page.wait_for_timeout(500)
        latencies.append(page.evaluate(FIRST_MOTION))
    return latencies


def newest_stats(app: FastAPI) -> Any:
    """The stats of the tab whose run started last."""
    sessions = list(app.state.viewer_sessions.open.values())
    return max(sessions, key=lambda s: s.stats.run_clicked).stats


def measure_playback(
    app: FastAPI, page: Any, url: str | None = None, seconds: float = 5.5
) -> Playback:
    """Load the page at ``url`` (or again, if None) with its websocket watched from the
    start, play its preset at 8× for ``seconds`` of wall time and count what was sent."""
    received: list[int] = []

    def watch(socket: Any) -> None:
        socket.on("framereceived", lambda frame: received.append(len(frame)))

    page.on("websocket", watch)
    try:
        if url is None:
            page.reload()
        else:
            page.goto(url)
        return _played(app, page, received, seconds)
    finally:
        page.remove_listener("websocket", watch)


def _played(app: FastAPI, page: Any, received: list[int], seconds: float) -> Playback:
    page.get_by_text("Outcome:").first.wait_for(timeout=30_000)
    page.get_by_label("Speed", exact=True).click()
    page.get_by_role("option", name="8×", exact=True).click()
    page.wait_for_timeout(500)
    received.clear()
    page.get_by_role("button", name="Run").click()
    page.wait_for_timeout(seconds * 1000)
    stats = newest_stats(app)
    return Playback(
        pose_rate=stats.rate(stats.frames),
        chart_rate=stats.rate(stats.charts),
        poses=len(stats.frames),
        charts=len(stats.charts),
        largest_chart_update=max(stats.chart_bytes),
        bytes_per_second=sum(received) / seconds,
    )

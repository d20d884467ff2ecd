"""Benchmark of the page in a real browser: ``python -m cartpole_ftc.viewer.bench``.

Needs the test extra (Playwright's Python package) and Debian's Chromium at
``/usr/bin/chromium``. It serves the whole app on a free loopback port, opens the page at
1280×720 in headless Chromium and prints:

- the time from a click on Run to the first motion of the cart in the 3D scene (goal
  ≤ 100 ms), median of several clicks;
- the pose and chart update rates while a 40 s run plays at 8× (goals ~60 Hz, 10–15 Hz),
  the largest chart update and the bytes per second sent to the browser;
- the time from a click on Kick → (playback paused) to the first changed cart pose in the
  scene (goal ≤ 100 ms): the click re-simulates the run with the kick and plays on;
- what a reference run costs each chart update: the server's time to compute and send
  one update of every chart, and its bytes, without and with the LQR reference overlaid.

The browser tests use the same probes to check the behaviour (the cart moves, charts are
decimated and slower than poses) without asserting on wall time.
"""

from __future__ import annotations

import argparse
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fastapi import FastAPI

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
]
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


def kick_ms(page: Any, kicks: int = 3) -> list[float | None]:
    """For each of ``kicks``: play, pause, then ms from a click on Kick → to the first
    changed cart pose (the kicked run, re-simulated, plays on)."""
    latencies = []
    for _ in range(kicks):
        page.get_by_role("button", name="Reset").click()
        page.get_by_role("button", name="Run").click()
        page.wait_for_timeout(700)
        page.get_by_role("button", name="Pause").click()
        page.wait_for_timeout(500)
        latencies.append(page.evaluate(FIRST_MOTION, "Kick →"))
    return latencies


@dataclass(frozen=True)
class ChartCost:
    """Server time (s) and bytes of one update of every chart, mean over a run."""

    seconds: float
    bytes: float


def chart_cost(app: FastAPI, page: Any, seconds: float = 4.0) -> ChartCost:
    """Play the current settings at 8× for ``seconds`` and average the chart updates."""
    page.get_by_role("button", name="Run").click()
    page.wait_for_timeout(seconds * 1000)
    stats = newest_stats(app)
    return ChartCost(statistics.mean(stats.chart_seconds), statistics.mean(stats.chart_bytes))


def newest_stats(app: FastAPI) -> Any:
    """The stats of the tab whose run started last."""
    sessions = list(app.state.viewer_sessions.open.values())
    return max(sessions, key=lambda s: s.stats.run_clicked).stats


def measure_playback(app: FastAPI, page: Any, seconds: float = 5.5) -> Playback:
    """Play the current preset at 8× for ``seconds`` of wall time and count what was sent."""
    received: list[int] = []
    page.on(
        "websocket", lambda socket: socket.on("framereceived", lambda f: received.append(len(f)))
    )
    page.reload()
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


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its numbers."""
    parser = argparse.ArgumentParser(prog="python -m cartpole_ftc.viewer.bench")
    parser.add_argument("--clicks", type=int, default=7, help="Run clicks to time")
    parser.add_argument(
        "--tabs",
        help="instead: a class of browserless tabs, e.g. 1,25,50 (see viewer/tabsbench.py)",
    )
    parser.add_argument("--idle", type=int, default=0, help="with --tabs: idle tabs to add")
    parser.add_argument("--seconds", type=float, default=8.0, help="with --tabs: each window")
    args = parser.parse_args(argv)
    if args.tabs:
        from cartpole_ftc.viewer import tabsbench

        tabsbench.run([int(n) for n in args.tabs.split(",")], args.idle, args.seconds)
        return
    if not CHROMIUM.exists():
        raise SystemExit(f"Chromium not found at {CHROMIUM}: apt-get install chromium")
    from playwright.sync_api import sync_playwright  # the test extra

    from cartpole_ftc.service.app import create_app
    from cartpole_ftc.service.server import serving

    app = create_app()
    with serving(app) as url, sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        page = browser.new_page(viewport=DESKTOP)
        page.goto(url + "/")
        page.get_by_text("Outcome:").first.wait_for(timeout=30_000)
        latencies = [ms for ms in first_motion_ms(page, args.clicks) if ms is not None]
        print(
            f"Run click to first cart motion: median {statistics.median(latencies):.0f} ms, "
            f"max {max(latencies):.0f} ms over {len(latencies)} clicks   [goal <= 100 ms]"
        )
        played = measure_playback(app, page)
        print(
            f"while playing at 8x: poses {played.pose_rate:.1f} Hz [~60], charts "
            f"{played.chart_rate:.1f} Hz [10-15], largest chart update "
            f"{played.largest_chart_update / 1e3:.0f} kB, "
            f"{played.bytes_per_second / 1e6:.2f} MB/s to the browser"
        )
        bare = chart_cost(app, page)
        page.get_by_role("button", name="Compare with LQR").click()
        page.wait_for_timeout(500)
        overlaid = chart_cost(app, page)
        print(
            f"one update of every chart: {bare.seconds * 1e3:.2f} ms, {bare.bytes / 1e3:.0f} kB"
            f" alone; {overlaid.seconds * 1e3:.2f} ms, {overlaid.bytes / 1e3:.0f} kB with the "
            f"reference overlaid (+{(overlaid.seconds - bare.seconds) * 1e3:.2f} ms, "
            f"+{(overlaid.bytes - bare.bytes) / 1e3:.0f} kB)"
        )
        page.get_by_label("Speed", exact=True).click()
        page.get_by_role("option", name="1×", exact=True).click()
        kicked = [ms for ms in kick_ms(page, args.clicks) if ms is not None]
        server = newest_stats(app).first_kicked_pose
        print(
            f"Kick click to first changed cart pose: median {statistics.median(kicked):.0f} ms, "
            f"max {max(kicked):.0f} ms over {len(kicked)} kicks   [goal <= 100 ms]; "
            f"on the server, click to the kicked run's first new pose "
            f"{(server or 0) * 1e3:.1f} ms"
        )
        browser.close()


if __name__ == "__main__":
    main()

"""Benchmark of the page in a real browser: ``python -m tests.benchmarks.page``.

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

The browser tests use the same probes (:mod:`tests.support.browser`) to check the
behaviour without asserting on wall time. A class of tabs without a browser is measured by
``python -m tests.benchmarks.tabs``.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from typing import Any

from fastapi import FastAPI

from tests.benchmarks.arguments import benchmark_parser
from tests.support.browser import (
    CHROMIUM,
    CHROMIUM_ARGS,
    DESKTOP,
    FIRST_MOTION,
    first_motion_ms,
    measure_playback,
    newest_stats,
)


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


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its numbers."""
    parser = benchmark_parser("tests.benchmarks.page", __doc__)
    parser.add_argument("--clicks", type=int, default=7, help="Run and Kick clicks to time")
    args = parser.parse_args(argv)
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

"""Measured rates of a playing run: poses ~60 Hz, charts 10–15 Hz, decimated payloads."""

from __future__ import annotations

from .support import choose

PLAY_SECONDS = 5.5  # the whole 40 s run at 8×


def test_poses_stream_at_about_60_hz_and_charts_at_12_hz_within_the_point_budget(app, tab):
    page = tab.page
    received: list[int] = []
    page.on(
        "websocket", lambda socket: socket.on("framereceived", lambda f: received.append(len(f)))
    )
    page.reload()
    page.get_by_text("Outcome:").first.wait_for()
    choose(page, "Speed", "8×")
    page.wait_for_timeout(500)
    received.clear()
    page.get_by_role("button", name="Run").click()
    page.wait_for_timeout(PLAY_SECONDS * 1000)
    sessions = list(app.state.viewer_sessions.open.values())
    stats = max(sessions, key=lambda s: s.stats.run_clicked).stats
    frame_rate = stats.rate(stats.frames)
    chart_rate = stats.rate(stats.charts)
    per_update = max(stats.chart_bytes)
    byte_rate = sum(received) / PLAY_SECONDS
    print(
        f"poses {frame_rate:.1f} Hz, charts {chart_rate:.1f} Hz, "
        f"{per_update / 1e3:.0f} kB of chart data in the largest update, "
        f"{byte_rate / 1e6:.2f} MB/s to the browser, first frame {stats.first_frame * 1e3:.1f} ms"
    )
    assert 50 <= frame_rate <= 62
    assert 10 <= chart_rate <= 13
    assert per_update <= 4 * 1200 * 5 * 8  # ≤ 1,200 points of ≤ 5 arrays in 4 charts
    assert byte_rate < 3e6

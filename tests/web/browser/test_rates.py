"""What a playing run sends: poses more often than charts, charts decimated to a budget.

The rates themselves (goals: poses ~60 Hz, charts 10–15 Hz) are measured by
``python -m tests.benchmarks.page``, not asserted on wall time here.
"""

from __future__ import annotations

from tests.support.browser import measure_playback

CHART_POINT_BUDGET = 4 * 1200 * 5 * 8  # bytes: ≤ 1,200 points of ≤ 5 arrays in 4 charts


def test_poses_outnumber_chart_updates_and_charts_stay_within_the_point_budget(
    app, desktop_page, server_url
):
    # 2.5 s of wall time, half of scenario-1's 40 s played at 8×: at the goal rates, about
    # 150 poses and 30 chart updates, plenty to compare
    try:
        played = measure_playback(app, desktop_page, server_url + "/", seconds=2.5)
    finally:
        desktop_page.goto("about:blank")
    print(played)
    assert played.poses > 0 and played.charts > 0
    assert played.poses > 3 * played.charts  # poses at frame rate, charts much less often
    assert played.largest_chart_update <= CHART_POINT_BUDGET

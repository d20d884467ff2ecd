"""Facts about the classroom's report: what each line says, and that a member process which
began late (a busy machine) is said to cover less than the window."""

from __future__ import annotations

from cartpole_ftc.classroom.attacks import AttackLog
from cartpole_ftc.classroom.load import report
from cartpole_ftc.classroom.members import Played, Recorder, Seen, Window

WINDOW = Window(100.0, 110.0)


def played_class(late: float = 0.0) -> tuple[Played, Played, Played]:
    tabs = [
        Seen([100.0 + i / 30 for i in range(300)]),  # 30 poses/s over the window
        Seen([100.0 + i / 10 for i in range(100)]),
        Seen([], failure="closed by the server: 1013 the class is full"),
    ]
    record = Recorder(
        rest={"127.0.2.1": [(200, 0.05), (200, 0.15), (503, 0.01), (0, 60.0)]},
        attacks=AttackLog(
            done=[("100 MB header", "HTTP/1.1 400 Bad Request", 0.01, 120)],
            unanswered=[("maximal batch", 31.0)],
        ),
    )
    return Played(tabs, 40.0), Played(record, 5.0, late), Played([0.002] * 99 + [0.4], 1.0)


def test_the_report_gives_the_tabs_rates_health_rest_answers_and_attacks():
    lines = report(WINDOW, *played_class())
    assert lines[0] == "measured over 10 s"
    assert lines[1] == (
        "tabs: 3, pose updates/s per tab: min 0.0, median 10.0, max 30.0; "
        "1 failed (closed by the server: 1013 the class is full)"
    )
    assert lines[2] == "health: 100 probes, p50 2 ms, p99 400 ms, max 400 ms"
    assert lines[3] == "REST 127.0.2.1: 2 ok (p50 150 ms, max 150 ms), 1 x 503, 1 other"
    assert lines[4] == "attack 100 MB header: HTTP/1.1 400 Bad Request in 0.01 s, 0.1 kB"
    assert lines[5] == "attack maximal batch: no answer after 31 s"
    assert not [line for line in lines if line.startswith("warning")]


def test_a_member_that_began_late_is_said_to_cover_less_than_the_window():
    lines = report(WINDOW, *played_class(late=12.5))
    assert lines[1] == (
        "warning: REST users: began 12.5 s into the window (its process started late: the "
        "machine is busy), so its figures cover less than the window"
    )

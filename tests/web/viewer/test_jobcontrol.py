"""Facts about a job started from the page: it goes through the service's one door (prepared
where a REST job is, kept in the same store), it is the tab's alone, its progress arrives by
callback, and its lines."""

from __future__ import annotations

import asyncio
from importlib.resources import files

import pytest
from pydantic import ValidationError

from cartpole_ftc.analysis.map import MapSpec
from cartpole_ftc.jobs.info import JobInfo, JobProgress
from cartpole_ftc.jobs.store import JobRecord
from cartpole_ftc.viewer.jobcontrol import ended_line, page_client, progress_line, refusal
from cartpole_ftc.viewer.map_panel import MapPanel
from cartpole_ftc.viewer.robustness_panel import RobustnessPanel
from cartpole_ftc.viewer.tab_state import TabState
from cartpole_ftc.viewer.tune_panel import TunePanel

from .support import picked, wait_until

TAB = 7  # a viser client id
BASE = {"preset": "scenario-1", "duration": 2.0}
RUNNING = JobProgress(done=1240, total=3000, fraction=1240 / 3000, elapsed=12.2, eta=17.3)


def info(status: str, error: str | None = None) -> JobInfo:
    return JobInfo(
        id="x",
        kind="map",
        status=status,
        progress=RUNNING,
        created=0.0,
        error=error,
        urls={},
    )


def test_progress_reads_runs_of_the_total_time_so_far_and_to_go():
    assert progress_line(RUNNING) == "1,240 of 3,000 runs, 12 s, about 17 s to go."
    starting = JobProgress(done=0, total=1000, fraction=0.0, elapsed=0.2, eta=None)
    assert progress_line(starting) == "0 of 1,000 runs, 0 s."


def test_the_end_says_how_long_it_took_or_how_it_ended_and_why():
    assert ended_line("Map", info("done")) == "Done in 12.2 s."
    assert ended_line("Search", info("cancelled")) == "Search cancelled."
    assert ended_line("Map", info("failed", "ValueError: x")) == "Map failed: ValueError: x"


def test_a_refusal_names_the_fields_and_their_rules():
    axes = [{"path": path, "from": 0, "to": 1, "steps": 0} for path in ("x", "theta")]
    axes = [{**axis, "path": f"initial_state.{axis['path']}"} for axis in axes]
    with pytest.raises(ValidationError) as caught:
        MapSpec.model_validate({"base": BASE, "axes": axes})
    assert refusal(caught.value) == (
        "Refused: axes.0.steps: Input should be greater than or equal to 2; "
        "axes.1.steps: Input should be greater than or equal to 2"
    )
    assert refusal(ValueError("the settings are invalid")) == "Refused: the settings are invalid"


def spy_on_preparation(app, monkeypatch) -> list[tuple[str, str, bool]]:
    """(client, function, bulk) of every call the app's pool runs as a job of its own."""
    pool, calls = app.state.pool, []
    original = pool.run

    async def run(client, fn, *args, bulk=False, **kwargs):
        calls.append((client, fn.__qualname__, bulk))
        return await original(client, fn, *args, bulk=bulk, **kwargs)

    monkeypatch.setattr(pool, "run", run)
    return calls


def map_panel(app, base=BASE) -> MapPanel:
    server = app.state.viser
    panel = MapPanel(server.gui, app.state.background, TAB, lambda: base, print)
    panel.steps.value = 2
    return panel


def listed(client) -> dict[str, dict]:
    """The jobs ``GET /api/jobs`` lists, by id."""
    return {job["id"]: job for job in client.get("/api/jobs").json()}


def stored(app) -> dict[str, JobRecord]:
    """Every job of the app's store, by id."""
    return {record.id: record for record in app.state.background.store.list()}


def test_a_page_job_is_prepared_where_a_rest_job_is_and_is_the_tabs_alone(jobs_app, monkeypatch):
    app, client = jobs_app
    calls = spy_on_preparation(app, monkeypatch)
    before = stored(app)
    panel = map_panel(app)
    panel.job.start()  # as the Run map button does, on a thread other than the app's loop
    assert panel.job.run_button.disabled  # while the job is prepared, and then while it runs
    wait_until(lambda: panel.result is not None)  # told by the runner, drawn in the tab's lane
    assert len(panel.result.cells) == 4
    assert panel.job.status.content.startswith("Done in") and not panel.job.run_button.disabled
    (job,) = [job for job_id, job in stored(app).items() if job_id not in before]
    assert (job.kind, job.status, job.total, job.client) == ("map", "done", 4, page_client(TAB))
    assert job.id not in listed(client)  # nor can a REST caller read it, without its token
    assert client.get(f"/api/jobs/{job.id}").status_code == 404
    spec = MapSpec.model_validate_json(panel.spec().model_dump_json()).model_dump(by_alias=True)
    assert client.post("/api/jobs", json={"kind": "map", **spec}).status_code == 202
    assert calls == [
        (page_client(TAB), "MapSpec.prepare", True),
        ("testclient", "MapSpec.prepare", True),
    ]
    panel.close()


def test_a_page_job_is_refused_with_the_errors_and_limits_of_rest(jobs_app, monkeypatch):
    app, _ = jobs_app
    panel = map_panel(app, {**BASE, "duration": 1e9})
    panel.job.start()
    wait_until(lambda: panel.job.status.content.startswith("Refused: base.duration"))
    assert panel.job.job_id is None and not panel.job.run_button.disabled
    monkeypatch.setattr(app.state.background.runner, "capacity", 0)
    panel = map_panel(app)
    panel.job.start()
    wait_until(lambda: "CARTPOLE_FTC_MAX_QUEUED_JOBS" in panel.job.status.content)
    assert panel.job.job_id is None and not panel.job.run_button.disabled


def test_a_job_accepted_after_its_tab_has_gone_is_cancelled(jobs_app, monkeypatch):
    app, _ = jobs_app
    pool = app.state.pool
    original = pool.run

    async def slow(*args, **kwargs):  # a long preparation: the tab closes meanwhile
        await asyncio.sleep(0.5)
        return await original(*args, **kwargs)

    monkeypatch.setattr(pool, "run", slow)
    before = stored(app)
    panel = map_panel(app, {**BASE, "duration": 100.0})
    panel.steps.value = 20  # ~20 s of one core once it starts
    panel.job.start()
    panel.close()

    def new_jobs() -> list[JobRecord]:
        return [job for job_id, job in stored(app).items() if job_id not in before]

    wait_until(lambda: new_jobs() and new_jobs()[0].status not in ("queued", "running"))
    assert new_jobs()[0].status == "cancelled" and panel.job.job_id is None


@pytest.mark.parametrize("panel_class", [MapPanel, RobustnessPanel, TunePanel])
def test_the_wheels_map_robustness_and_tuning_are_left_to_rest_and_the_cli(jobs_app, panel_class):
    """/about: 'the 3D page draws it (its map, robustness and tuning panels are left to the
    REST API and the command line)'."""
    about = " ".join(files("cartpole_ftc.web").joinpath("about.html").read_text().split())
    assert "its map, robustness and tuning panels are left to the REST API and the command" in (
        about
    )
    app, _ = jobs_app
    state = TabState("scenario-1")
    panel = panel_class(app.state.viser.gui, app.state.background, TAB, state.current, print)
    panel.settings_changed(picked("wheel-catch"))
    assert panel.job.run_button.disabled
    assert "not on the page for the inertia-wheel pendulum" in panel.job.status.content
    assert "REST API or the CLI" in panel.job.status.content
    panel.job.start()
    assert panel.job.job_id is None  # nothing was submitted
    panel.settings_changed(picked("scenario-1"))
    assert not panel.job.run_button.disabled and panel.job.status.content == ""

"""/api/studies and sweep jobs: a named study one call away, a sweep through the job door."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from .support import make_app
from .test_background import submit, wait_for

SWEEP = {
    "kind": "sweep",
    "base": {"preset": "scenario-1", "duration": 2.0},
    "axis": {"path": "plant.pole_length", "from": 0.4, "to": 0.6, "steps": 3},
}


@pytest.fixture
def api(tmp_path):
    with TestClient(make_app(data_dir=tmp_path)) as client:
        yield client


def test_a_sweep_job_runs_through_the_job_door_and_answers_its_points(api):
    job = wait_for(api, submit(api, SWEEP), ("done", "failed"))
    assert job["status"] == "done" and job["kind"] == "sweep"
    result = job["result"]
    assert [point["value"] for point in result["points"]] == pytest.approx([0.4, 0.5, 0.6])
    assert {"value", "status", "metrics"} <= set(result["points"][0])
    assert result["model_pinned"] and result["base"]["model"]["pole_length"] == 0.5


def test_a_bad_sweep_is_refused_naming_the_field(api):
    bad = {**SWEEP, "axis": {**SWEEP["axis"], "from": 0, "scale": "log"}}
    response = api.post("/api/jobs", json=bad)
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][:3] == ["body", "sweep", "axis"]


def test_the_studies_are_listed_with_their_sentence_theory_and_sweep(api):
    studies = {study["name"]: study for study in api.get("/api/studies").json()}
    assert set(studies) == {
        "decade-ratio",
        "floor-vs-ts",
        "margin",
        "rejection",
        "noise-vs-resolution",
    }
    ratio = studies["decade-ratio"]
    assert "10^(−2/(4ℓn − 3))" in ratio["theory"] and ratio["spec"]["kind"] == "sweep"
    assert studies["margin"]["theory"] is None


def test_a_study_is_one_call_away_and_its_base_can_be_changed(api):
    changes = {"base": {"duration": 20.0, "controller.ell": 1}}
    response = api.post("/api/studies/decade-ratio", json=changes)
    assert response.status_code == 202, response.text
    job = wait_for(api, response.json(), ("done", "failed"), timeout=120)  # its ticket
    assert job["status"] == "done" and job["result"]["study"] == "decade-ratio"
    assert job["result"]["theory"]["values"][0] == pytest.approx(10 ** (-2 / 13))


def test_an_unknown_study_is_404_and_a_bad_change_422_naming_it(api):
    assert api.post("/api/studies/nothing").status_code == 404
    response = api.post("/api/studies/margin", json={"base": {"plant": {"mass": 1}}})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][:3] == ["body", "base", "plant"]

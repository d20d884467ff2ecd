"""A tune over REST: ``POST /api/jobs`` with kind ``tune``, its progress, its result, cancel."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from .support import make_app
from .test_background import submit, wait_for

TUNE = {
    "kind": "tune",
    "base": {
        "preset": "hand-tuned",
        "duration": 15.0,
        "control_period": 0.002,
        "output_period": 0.02,
        "initial_state": {"x": 0.5, "theta": 0.3},
    },
    "budget": 72,
    "seed": 1,
    "popsize": 4,
}


@pytest.fixture
def api(tmp_path):
    with TestClient(make_app(data_dir=tmp_path)) as client:
        yield client


def test_a_tune_job_ends_with_the_tuned_controller_and_its_cases(api):
    job = submit(api, TUNE)
    assert job["kind"] == "tune" and job["progress"]["total"] == 72
    done = wait_for(api, job["id"], ("done", "failed"))
    assert done["status"] == "done", done
    result = done["result"]
    assert result["feasible"] is True
    assert result["objective"] < result["start_objective"]
    assert len(result["controller"]["beta"]) == 4 and len(result["cases"]) == 8
    assert done["progress"]["done"] == result["evaluations"]


def test_a_bad_tune_is_422_naming_the_field_before_it_is_queued(api):
    response = api.post("/api/jobs", json={**TUNE, "budget": 10})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][-1] == "budget"
    response = api.post("/api/jobs", json={**TUNE, "base": {"preset": "lqr-baseline"}})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"][-3:] == ["base", "controller", "kind"]


def test_a_running_tune_can_be_cancelled(api):
    job = submit(api, {**TUNE, "budget": 20000, "popsize": 16})
    wait_for(api, job["id"], ("running",))
    assert api.delete(f"/api/jobs/{job['id']}").status_code in (200, 202)
    assert wait_for(api, job["id"], ("cancelled", "done", "failed"))["status"] == "cancelled"

"""POST /api/analyze/gains: the gain check over HTTP, computed on the worker pool."""

from __future__ import annotations

import threading

import httpx
import pytest

from cartpole_ftc.analysis.gains import check
from cartpole_ftc.results import resolve
from cartpole_ftc.service.routes import analyze

from .support import strict_json

pytestmark = pytest.mark.anyio


async def test_the_default_gains_answer_stable_with_eigenvalues_as_pairs(
    client: httpx.AsyncClient,
) -> None:
    response = await client.post("/api/analyze/gains", json={"preset": "hand-tuned"})
    assert response.status_code == 200
    answer = strict_json(response.text)
    eigenvalues = answer["linear_limit"]["eigenvalues"]
    assert [len(pair) for pair in eigenvalues] == [2, 2, 2, 2]
    flat = [part for pair in eigenvalues for part in pair]
    assert flat == pytest.approx([-96.06, 0, -0.695, 0, -0.12, 1.634, -0.12, -1.634], abs=0.005)
    assert answer["linear_limit"]["stable"] is True
    assert answer["true_plant_linear_limit"] is None
    assert answer["probe"]["converged"] is True
    assert answer == check(resolve({"preset": "hand-tuned"})).model_dump(mode="json")


async def test_the_printed_gains_answer_unstable(client: httpx.AsyncClient) -> None:
    answer = (await client.post("/api/analyze/gains", json={"preset": "paper-gains"})).json()
    assert answer["verdict"] == "linear limit: unstable, 11.87 ± 25.99j"
    assert answer["ideal_chain"]["stable"] is False


async def test_a_mismatched_model_adds_the_true_plants_limit(client: httpx.AsyncClient) -> None:
    body = {
        "preset": "hand-tuned",
        "model": {"cart_mass": 2.4, "pole_mass": 0.8, "pole_length": 0.5},
    }
    answer = (await client.post("/api/analyze/gains", json=body)).json()
    assert answer["true_plant_linear_limit"]["plant"] == "true plant"
    assert answer["linear_limit"]["plant"] == "nominal model"


async def test_bad_input_is_422_naming_the_field(client: httpx.AsyncClient) -> None:
    response = await client.post("/api/analyze/gains", json={"controller": {"beta": [1, 2]}})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", "controller", "beta"]


async def test_a_controller_other_than_api_is_422_on_its_kind(client: httpx.AsyncClient) -> None:
    response = await client.post("/api/analyze/gains", json={"preset": "lqr-baseline"})
    assert response.status_code == 422
    assert response.json()["detail"][0]["loc"] == ["body", "controller", "kind"]


async def test_the_check_runs_on_a_worker_thread(
    client: httpx.AsyncClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    threads = []

    def spy(request):
        threads.append(threading.current_thread().name)
        return check(request).model_dump_json()

    monkeypatch.setattr(analyze, "checked", spy)
    assert (await client.post("/api/analyze/gains", json={})).status_code == 200
    assert threads and threads[0].startswith("cartpole-ftc-worker")

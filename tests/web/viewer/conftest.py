"""An in-process client of the whole app, viewer included (its viser server on loopback)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient

from cartpole_ftc.service.app import create_app
from cartpole_ftc.settings import Settings


@pytest.fixture(scope="module")
def app_client() -> Iterator[TestClient]:
    """Starlette's test client with the app's lifespan (and so viser) running; no bulk
    process, which none of its tests use."""
    with TestClient(create_app(bulk_process=False)) as client:
        yield client


@pytest.fixture(scope="module")
def jobs_app(tmp_path_factory) -> Iterator[tuple[FastAPI, TestClient]]:
    """The whole app with a job store of its own, its bulk work on this process's workers
    (no bulk process to start), and a client of it."""
    settings = Settings(data_dir=tmp_path_factory.mktemp("jobs"))
    app = create_app(settings, bulk_process=False)
    with TestClient(app) as client:
        yield app, client

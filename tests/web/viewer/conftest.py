"""An in-process client of the whole app, viewer included (its viser server on loopback)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

from cartpole_ftc.service.app import create_app


@pytest.fixture(scope="module")
def app_client() -> Iterator[TestClient]:
    """Starlette's test client with the app's lifespan (and so viser) running."""
    with TestClient(create_app()) as client:
        yield client

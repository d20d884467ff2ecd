"""The OpenAPI document: the public paths, field descriptions with units, the docs page."""

from __future__ import annotations

import httpx
import pytest

pytestmark = pytest.mark.anyio


@pytest.fixture
async def document(client: httpx.AsyncClient) -> dict:
    """/openapi.json, parsed."""
    response = await client.get("/openapi.json")
    assert response.status_code == 200
    return response.json()


async def test_the_public_paths_are_documented(document: dict) -> None:
    assert document["paths"].keys() >= {
        "/api/health",
        "/api/presets",
        "/api/simulate",
        "/api/batch",
    }
    assert "post" in document["paths"]["/api/simulate"]
    assert "post" in document["paths"]["/api/batch"]


async def test_request_fields_carry_descriptions_with_units(document: dict) -> None:
    schemas = document["components"]["schemas"]
    assert "kg" in schemas["Plant"]["properties"]["cart_mass"]["description"]
    assert "rad" in schemas["InitialState"]["properties"]["theta"]["description"]
    request = schemas["SimulationRequest"]["properties"]
    assert request["duration"]["description"].endswith("s")
    assert request["duration"]["maximum"] == 600


async def test_simulate_documents_csv_and_busy(document: dict) -> None:
    responses = document["paths"]["/api/simulate"]["post"]["responses"]
    assert "text/csv" in responses["200"]["content"]
    assert "Retry-After" in responses["503"]["headers"]
    assert "422" in responses


async def test_the_docs_page_is_served(client: httpx.AsyncClient) -> None:
    response = await client.get("/docs")
    assert response.status_code == 200
    assert "openapi.json" in response.text

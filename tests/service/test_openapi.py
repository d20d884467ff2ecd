"""The OpenAPI document: the public paths, field descriptions with units, the docs page."""

from __future__ import annotations

import httpx
import pytest
from fastapi import FastAPI

from .support import make_app

pytestmark = pytest.mark.anyio


@pytest.fixture
def app(tmp_path) -> FastAPI:
    """The app, with room for every example job its one client queues in a row."""
    return make_app(data_dir=tmp_path, max_client_active_jobs=100)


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


def properties(node: object, where: str = "") -> list[tuple[str, dict]]:
    """Every property of every object schema anywhere in ``node``, with where it is."""
    found = []
    if isinstance(node, dict):
        for name, schema in (node.get("properties") or {}).items():
            found.append((f"{where}.{name}", schema))
        for key, value in node.items():
            found += properties(value, f"{where}/{key}")
    elif isinstance(node, list):
        for index, value in enumerate(node):
            found += properties(value, f"{where}/{index}")
    return found


async def test_every_property_has_a_description(document: dict) -> None:
    found = properties(document)
    assert len(found) >= 86  # the document as first written; routes and fields only add
    assert [where for where, schema in found if not schema.get("description")] == []


def operations(document: dict) -> list[tuple[str, str, dict]]:
    return [
        (method.upper(), path, operation)
        for path, methods in document["paths"].items()
        for method, operation in methods.items()
    ]


def example_values(holder: dict) -> list:
    """The values of an OpenAPI ``examples`` map, or its single ``example``."""
    if holder.get("examples"):
        return [example["value"] for example in holder["examples"].values()]
    return [holder["example"]] if "example" in holder else []


def example_calls(path: str, operation: dict) -> tuple[list[dict], list[str]]:
    """httpx keyword arguments for each example of an operation, and what it lacks."""
    lacking, params = [], {}
    for parameter in operation.get("parameters", []):
        values = example_values(parameter)
        if not values and parameter.get("required"):
            lacking.append(f"parameter {parameter['name']} has no example")
        params[parameter["name"]] = (parameter["in"], values)
    body = operation.get("requestBody")
    bodies = example_values(body["content"].get("application/json", {})) if body else [None]
    if not bodies:
        lacking.append("its request body has no example")

    def call(body: object, chosen: dict[str, object]) -> dict:
        where = {name: place for name, (place, _) in params.items()}
        in_path = {name: value for name, value in chosen.items() if where[name] == "path"}
        query = {name: value for name, value in chosen.items() if where[name] == "query"}
        return {"url": path.format(**in_path), "params": query} | (
            {"json": body} if body is not None else {}
        )

    first = {name: values[0] for name, (_, values) in params.items() if values}
    calls = [call(b, first) for b in bodies]
    for name, (_, values) in params.items():
        calls += [call(bodies[0], {**first, name: value}) for value in values[1:]]
    return calls, lacking


async def test_every_operation_has_examples_that_validate_and_run(
    client: httpx.AsyncClient, document: dict
) -> None:
    """What Execute in /docs sends, out of the box and for each example in its menus."""
    failures, sent = [], 0
    for method, path, operation in operations(document):
        calls, lacking = example_calls(path, operation)
        failures += [f"{method} {path}: {what}" for what in lacking]
        for call in calls:
            response = await client.request(method, **call)
            sent += 1
            # A path naming a resource (a job's id) may be unknown to a fresh app; then the
            # example must still validate, and nothing may fail on the server's side.
            fine = (
                response.status_code not in (422,) and response.status_code < 500
                if "{" in path
                else 200 <= response.status_code < 300
            )
            if not fine:
                failures.append(
                    f"{method} {path} {call}: {response.status_code} {response.text[:300]}"
                )
    assert sent >= 10  # as first written: 2 GETs, 4 + 1 for simulate (body, csv), 3 batches
    assert failures == []


async def test_simulate_and_batch_offer_real_examples_first(document: dict) -> None:
    simulate = document["paths"]["/api/simulate"]["post"]
    first = next(iter(simulate["requestBody"]["content"]["application/json"]["examples"].values()))
    assert first["value"]["preset"] == "scenario-1"
    batch = document["paths"]["/api/batch"]["post"]["requestBody"]["content"]["application/json"]
    assert "grid" in next(iter(batch["examples"].values()))["value"]
    (fmt,) = simulate["parameters"]
    assert {e["value"] for e in fmt["examples"].values()} == {"json", "csv"}

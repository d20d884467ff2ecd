"""The OpenAPI document: the responses it lists besides success and 422, and descriptions of
FastAPI's own error schemas, so that every property of the document says what it holds."""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI

_ERRORS = "one entry per error: loc (where), msg (the rule, in words), type (its name)"
_DETAIL = {
    "type": "object",
    "properties": {
        "detail": {"type": "array", "items": {"type": "object"}, "description": _ERRORS}
    },
}

# The validation-error schemas FastAPI adds to every document, described as our answers use them.
FASTAPI_SCHEMAS: dict[str, dict[str, str]] = {
    "HTTPValidationError": {"detail": _ERRORS},
    "ValidationError": {
        "loc": "where: body, query or header, then the field path (list indices as numbers)",
        "msg": "the rule that was broken, in words",
        "type": "the rule's name, e.g. greater_than, extra_forbidden, unknown_preset",
        "input": "the value refused, cut short if long",
        "ctx": 'the rule\'s parameters, e.g. {"gt": 0}',
    },
}


def install(app: FastAPI) -> None:
    """Generate ``app``'s document once, with FastAPI's error schemas described."""
    generate = type(app).openapi

    def document() -> dict[str, Any]:
        if app.openapi_schema is None:
            schemas = generate(app).get("components", {}).get("schemas", {})
            for name, descriptions in FASTAPI_SCHEMAS.items():
                for prop, text in descriptions.items():
                    if prop in schemas.get(name, {}).get("properties", {}):
                        schemas[name]["properties"][prop].setdefault("description", text)
        return app.openapi_schema

    app.openapi = document  # type: ignore[method-assign]


BUSY: dict[int | str, dict[str, Any]] = {
    503: {
        "description": "every worker is busy and the queue is full; retry after Retry-After s",
        "headers": {"Retry-After": {"schema": {"type": "integer"}, "description": "seconds"}},
        "content": {"application/json": {"schema": _DETAIL}},
    }
}
TOO_LARGE: dict[int | str, dict[str, Any]] = {
    413: {
        "description": "the body is larger than max_body_bytes",
        "content": {"application/json": {"schema": {"type": "object"}}},
    }
}
JOB_TOO_LARGE: dict[int | str, dict[str, Any]] = {
    413: {
        "description": "the body is larger than max_body_bytes, or the job's result would be "
        "more than one client may keep (job_client_store_mb)",
        "content": {"application/json": {"schema": {"type": "object"}}},
    }
}
NOT_FOUND: dict[int | str, dict[str, Any]] = {
    404: {
        "description": "no such job (it never existed or has expired)",
        "content": {"application/json": {"schema": {"type": "object"}}},
    }
}
NOT_JSON: dict[int | str, dict[str, Any]] = {
    415: {
        "description": "the body was not sent with Content-Type: application/json",
        "content": {"application/json": {"schema": _DETAIL}},
    }
}

"""Responses the OpenAPI document lists besides success and 422."""

from __future__ import annotations

from typing import Any

_DETAIL = {
    "type": "object",
    "properties": {"detail": {"type": "array", "items": {"type": "object"}}},
}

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
NOT_FOUND: dict[int | str, dict[str, Any]] = {
    404: {
        "description": "no such job (it never existed or has expired)",
        "content": {"application/json": {"schema": {"type": "object"}}},
    }
}

"""Size bounds on input, checked before its items are: one error for an oversized list or
object, never one per item.

pydantic checks a list's ``max_length`` before its items, but validates every key and value
of a dict, and reports every unknown field of a model, before counting them: a 2 MB body of
a few hundred thousand keys would cost seconds and produce as many errors. The validators
here count first. :func:`capped` cuts any list of errors to :data:`MAX_ERRORS`, the most an
answer carries (REST, websocket and CLI alike), and says how many were left out.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from pydantic import BeforeValidator
from pydantic_core import PydanticCustomError

MAX_ERRORS = 20  # errors in one answer: enough to act on; more would only repeat
MAX_FIELD_PATH = 200  # characters of a field path such as "controller.beta[0]"

E = TypeVar("E")


def at_most(limit: int, kind: str, what: str) -> BeforeValidator:
    """A validator refusing a list or object of more than ``limit`` items, before its items."""

    def check(value: Any) -> Any:
        if isinstance(value, list | dict) and len(value) > limit:
            raise PydanticCustomError(
                kind,
                "{count} {what}; at most {limit} are allowed",
                {"count": len(value), "what": what, "limit": limit},
            )
        return value

    return BeforeValidator(check)


def exactly(count: int, kind: str, message: Callable[[int], str]) -> BeforeValidator:
    """A validator refusing a list that does not hold exactly ``count`` items, before its
    items; ``message(length)`` says why in words."""

    def check(value: Any) -> Any:
        if isinstance(value, list | tuple) and len(value) != count:
            raise PydanticCustomError(kind, message(len(value)))
        return value

    return BeforeValidator(check)


def too_many_fields(data: Any, known: int) -> PydanticCustomError | None:
    """The error for an object with far more keys than its model's ``known`` fields, or None.

    A few unknown keys are reported one by one (each names the key); past
    :data:`MAX_ERRORS` of them the object is refused as a whole.
    """
    if isinstance(data, dict) and len(data) > known + MAX_ERRORS:
        return PydanticCustomError(
            "too_many_fields",
            "{count} fields given; this object has {known}",
            {"count": len(data), "known": known},
        )
    return None


def capped(errors: Sequence[E]) -> tuple[list[E], int]:
    """The first :data:`MAX_ERRORS` errors, and how many more there were."""
    return list(errors[:MAX_ERRORS]), max(0, len(errors) - MAX_ERRORS)


def more_errors_message(more: int) -> str:
    """The words that end a cut-short list of errors."""
    return f"{more} more error{'s' if more != 1 else ''} not shown; fix these first"

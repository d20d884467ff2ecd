"""The base of every request model: unknown fields, NaN and booleans-as-numbers refused, and
errors that name the field and its rule in words."""

from __future__ import annotations

from typing import Any

from pydantic import (
    BaseModel,
    ConfigDict,
    ModelWrapValidatorHandler,
    ValidationError,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError

from cartpole_ftc.bounds import MAX_ERRORS, too_many_fields
from cartpole_ftc.field_paths import unknown_field_message


def field_error(
    loc: tuple[str | int, ...], kind: str, message: str, value: Any
) -> InitErrorDetails:
    """A validation error at ``loc`` that names its rule (``kind``) and says it in words."""
    return InitErrorDetails(
        type=PydanticCustomError(kind, message),
        loc=loc,
        input=value,
    )


def booleans_as_numbers(data: Any, fields: dict[str, Any]) -> list[InitErrorDetails]:
    """Errors for true/false given to a field (or an item of a list field) that is not a
    boolean, and for anything but true/false given to one that is."""
    if not isinstance(data, dict):
        return []
    errors = []
    for name, value in data.items():
        field = fields.get(name)
        if field is None:
            continue
        if field.annotation is bool:  # pydantic reads 0, 1 and "yes" as booleans
            if not isinstance(value, bool):
                errors.append(field_error((name,), "bool_type", "true or false is expected", value))
        elif isinstance(value, bool):
            errors.append(field_error((name,), "bool_type", _NOT_A_BOOLEAN, value))
        # A long list is refused by its own bound; scanning it here would cost its length.
        elif isinstance(value, list) and len(value) <= MAX_ERRORS:
            errors += [
                field_error((name, index), "bool_type", _NOT_A_BOOLEAN, item)
                for index, item in enumerate(value)
                if isinstance(item, bool)
            ]
    return errors[:MAX_ERRORS]


_NOT_A_BOOLEAN = "a number is expected, not a boolean"


class Strict(BaseModel):
    """Base: unknown fields and NaN/Infinity are refused; an unknown field's error names the
    closest valid one."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)

    @model_validator(mode="before")
    @classmethod
    def _sized_and_no_booleans(cls, data: Any) -> Any:
        # Counted before the fields are: each unknown key would otherwise be one error.
        # __pydantic_fields__ is model_fields without its deprecation wrapper: this runs for
        # every object of every request, 10,000 times in a batch.
        fields = cls.__pydantic_fields__
        error = too_many_fields(data, len(fields))
        if error is not None:
            raise error
        # pydantic reads true as 1 in a number field; a boolean there is a mistake.
        errors = booleans_as_numbers(data, fields)
        if errors:
            raise ValidationError.from_exception_data(cls.__name__, errors)
        return data

    @model_validator(mode="wrap")
    @classmethod
    def _name_unknown_fields(cls, data: Any, handler: ModelWrapValidatorHandler) -> Any:
        try:
            return handler(data)
        except ValidationError as error:
            items = error.errors(include_url=False)
            if not any(_unknown_here(item) for item in items):
                raise
            rewritten = [
                _suggesting(cls, item) if _unknown_here(item) else _kept(item) for item in items
            ]
            raise ValidationError.from_exception_data(error.title, rewritten) from None


def _unknown_here(item: Any) -> bool:
    """An unknown field of the model being validated itself (nested ones are named there)."""
    return item["type"] == "extra_forbidden" and len(item["loc"]) == 1


def _suggesting(model: type[BaseModel], item: Any) -> InitErrorDetails:
    message = unknown_field_message(str(item["loc"][0]), model.model_fields)
    return field_error(item["loc"], "extra_forbidden", message, item["input"])


def _kept(item: Any) -> InitErrorDetails:
    kind = PydanticCustomError(item["type"], item["msg"], item.get("ctx"))
    return InitErrorDetails(type=kind, loc=item["loc"], input=item["input"])

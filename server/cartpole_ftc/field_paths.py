"""A schema's field paths (``controller.beta[0]``) and the closest valid name for a typo.

Used wherever a user names a field: the unknown fields of a request (REST, websocket, CLI),
and the field paths of batch overrides and grids, so that ``controller.betta[0]`` is
answered "did you mean controller.beta[0]?" instead of a confusing index error.
"""

from __future__ import annotations

import difflib
import re
import types
import typing
from collections.abc import Iterable, Iterator
from functools import cache

from pydantic import BaseModel

from cartpole_ftc.merge import parse_path

_INDEX = re.compile(r"\[\d+\]")
CUTOFF = 0.6  # difflib's similarity ratio below which a name is no suggestion


def closest(name: str, candidates: Iterable[str]) -> str | None:
    """The candidate most like ``name``, if any is alike enough."""
    found = difflib.get_close_matches(name, list(candidates), n=1, cutoff=CUTOFF)
    return found[0] if found else None


def unknown_field_message(name: str, candidates: Iterable[str]) -> str:
    """'unknown field …; did you mean …?', or the list of valid names when none is close."""
    candidates = list(candidates)
    suggestion = closest(name, candidates)
    if suggestion is not None:
        return f"unknown field {name!r}; did you mean {suggestion!r}?"
    return f"unknown field {name!r}; the fields here are {', '.join(candidates)}"


@cache
def schema_paths(model: type[BaseModel]) -> tuple[str, ...]:
    """Every dotted field path of ``model``, nested models expanded, without list indices."""
    return tuple(_walk(model, ""))


def unknown_path_message(path: str, model: type[BaseModel]) -> str | None:
    """None if every name along ``path`` is a field of ``model``; else one line naming the
    first unknown field and, when there is one, the closest valid path."""
    node: type[BaseModel] | None = model
    for part in parse_path(path):
        if isinstance(part, int) or node is None:
            node = None  # inside a list or a plain value: merging reports what is wrong there
            continue
        if part not in node.model_fields:
            return f"unknown field {part!r}{_suggestion(path, model)}"
        node = _submodel(node.model_fields[part].annotation)
    return None


def _suggestion(path: str, model: type[BaseModel]) -> str:
    bare = _INDEX.sub("", path)
    match = closest(bare, schema_paths(model))
    if match is None:
        return ""
    given, found = path.split("."), match.split(".")
    if len(given) == len(found):  # put the indices back where they were
        found = [
            name + "".join(_INDEX.findall(seg)) for name, seg in zip(found, given, strict=True)
        ]
    return f"; did you mean {'.'.join(found)}?"


def _walk(model: type[BaseModel], prefix: str) -> Iterator[str]:
    for name, info in model.model_fields.items():
        path = prefix + name
        yield path
        sub = _submodel(info.annotation)
        if sub is not None:
            yield from _walk(sub, path + ".")


def _submodel(annotation: object) -> type[BaseModel] | None:
    """The model inside an annotation such as ``Plant`` or ``NominalModel | None``."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        for arg in typing.get_args(annotation):
            sub = _submodel(arg)
            if sub is not None:
                return sub
    return None

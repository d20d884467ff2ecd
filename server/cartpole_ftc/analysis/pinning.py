"""Which model the controller keeps while an analysis varies the true plant.

A request whose ``model`` is null gives the controller the true plant's parameters. An
analysis that draws or sweeps ``plant.*`` fields of such a base would then give every run a
controller that knows its perturbed plant exactly, and measure no uncertainty at all. So an
analysis that varies ``plant.*`` pins the controller's model to the base's nominal plant
(M, m, l in kg, kg, m), as the tuner's cases do, unless it varies ``model.*`` itself; its
result says which was done (``model_pinned`` and a sentence, ``model_note``).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, NamedTuple

from cartpole_ftc.systems.registry import system_named

PINNED_FIELD = (
    "true when the plant varies and the controller's model does not: pinned to the base's "
    "nominal plant (or the base's own model), so each run meets a plant its controller does "
    "not know; false when the plant is not varied or the analysis varies model.* itself"
)
NOTE_FIELD = "what was done with the controller's model, in words"


class Pinning(NamedTuple):
    """The base as the runs start from it, and what was done with the controller's model."""

    base: dict[str, Any]
    pinned: bool
    note: str


def pin_model(base: dict[str, Any], paths: Iterable[str]) -> Pinning:
    """``base`` (a resolved request as a dict) with its model pinned when the ``paths`` (field
    paths the analysis varies) include ``plant.*`` and none ``model.*``; ``base`` is not
    changed."""
    paths = list(paths)
    if any(_under(path, "model") for path in paths):
        return Pinning(base, False, "the controller's model is varied by the analysis itself")
    if not any(_under(path, "plant") for path in paths):
        return Pinning(base, False, "the plant is not varied: the controller's model is the base's")
    if base.get("model") is not None:
        note = "the controller's model stays the base's own while the plant varies"
        return Pinning(base, True, note)
    system = system_named(base)
    model = {name: base["plant"][name] for name in system.MODEL.model_fields}
    values = ", ".join(
        f"{sym} = {model[name]:g} {unit}" for name, (sym, unit) in system.SYMBOLS.items()
    )
    note = (
        f"the controller's model is pinned to the base's nominal plant ({values}) while the "
        "plant varies, so each run's controller does not know the plant it meets"
    )
    return Pinning({**base, "model": model}, True, note)


def _under(path: str, part: str) -> bool:
    """Whether a field path lies under the request's ``part`` (``plant.cart_mass``,
    ``plant`` itself)."""
    return path == part or path.startswith((f"{part}.", f"{part}["))

"""The inputs of one tab for one system: a widget per entry of its :mod:`.form` table, each
number showing its unit and range; what they hold is read back as the form's values.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

from viser import GuiApi, GuiEvent

from cartpole_ftc.schema import SimulationRequest
from cartpole_ftc.viewer.events import from_user
from cartpole_ftc.viewer.form import (
    Choice,
    Form,
    Number,
    Section,
    Toggle,
    form_of,
    form_values,
    inputs_of,
    shown,
)


class Look(NamedTuple):
    """How a widget is to look: shown or hidden, enabled or not."""

    visible: bool
    disabled: bool = False


class Controls:
    """The input handles of one tab for the system of the request they are built for;
    ``on_change`` is called after each user edit."""

    def __init__(
        self,
        gui: GuiApi,
        initial: SimulationRequest,
        on_change: Callable[[], None],
        orders: list[float] | None = None,
    ):
        self.gui = gui
        self.form: Form = form_of(initial)
        self.on_change = on_change
        self.handles: dict[str, Any] = {}
        self.toggles: dict[str, Any] = {}
        self.choices: dict[str, Any] = {}
        self.folders: dict[str, Any] = {}  # by section title, for panels placed inside
        values = form_values(initial)
        # Built as they are to be shown, not shown and then hidden: viser drops a widget's
        # addition that has not reached the page when the widget is removed, but not the
        # updates queued after it, which the page then reports as errors (a tab whose link
        # names the other system rebuilds its inputs at once).
        looks = self._looks(values)
        places = folder_places(self.form.sections, orders)
        for section, order in zip(self.form.sections, places, strict=True):
            folder = gui.add_folder(
                section.title,
                order=order,
                expand_by_default=section.expanded,
                visible=looks[section.title].visible,
            )
            self.folders[section.title] = folder
            with folder:
                for item in section.items:
                    self._add(item, values, looks)
        self.invalid: set[str] = set()
        self.refresh()

    def _add(
        self, item: Number | Toggle | Choice, values: dict[str, Any], looks: dict[str, Look]
    ) -> None:
        if isinstance(item, Number):
            self.handles[item.path] = self._number(item, values[item.path], looks[item.path])
        elif isinstance(item, Toggle):
            look = looks[item.key]
            box = self.gui.add_checkbox(
                item.label, bool(values[item.key]), hint=item.hint, **look._asdict()
            )
            self.toggles[item.key] = box
            box.on_update(from_user(self._edited))
        else:
            shown_as = {value: label for label, value in item.options.items()}
            menu = self.gui.add_dropdown(
                item.label,
                tuple(item.options),
                initial_value=shown_as[values[item.path]],
                hint=item.hint,
                **looks[item.path]._asdict(),
            )
            self.choices[item.path] = menu
            menu.on_update(from_user(self._edited))

    def _number(self, item: Number, value: float, look: Look) -> Any:
        bounds = item.bounds
        step = 1 if bounds.integer else item.step
        value = int(value) if bounds.integer else float(value)
        handle = self.gui.add_number(
            item.label,
            value,
            min=bounds.low,
            max=bounds.high,
            step=step,
            hint=f"{item.description}. Range {bounds.text()}"
            + (f" {item.unit}." if item.unit else "."),
            **look._asdict(),
        )
        handle.on_update(from_user(self._edited))
        return handle

    def _edited(self, _: GuiEvent) -> None:
        self.refresh()
        self.on_change()

    def values(self) -> dict[str, Any]:
        """What the inputs hold now, by request path (toggles as their checkbox state)."""
        values: dict[str, Any] = {path: h.value for path, h in self.handles.items()}
        values.update({key: box.value for key, box in self.toggles.items()})
        for path, menu in self.choices.items():
            values[path] = self.form.choices[path].options[menu.value]
        return values

    def apply(self, request: SimulationRequest) -> None:
        """Show a resolved request in every input (a preset was picked)."""
        values = form_values(request)
        for path, handle in self.handles.items():
            handle.value = values[path]
        for key, box in self.toggles.items():
            box.value = bool(values[key])
        for path, menu in self.choices.items():
            labels = {value: label for label, value in self.form.choices[path].options.items()}
            menu.value = labels[values[path]]
        self.refresh()

    def refresh(self) -> None:
        """Show only the inputs that apply; disable those a toggle makes unused."""
        values = self.values()
        looks = self._looks(values)
        for title, folder in self.folders.items():
            folder.visible = looks[title].visible
        for key, widget in (*self.handles.items(), *self.toggles.items(), *self.choices.items()):
            widget.visible, widget.disabled = looks[key]
        if values["ticked:model"]:  # the model mirrors the plant it equals
            for name in self.form.mirrored:
                self.handles[f"model.{name}"].value = self.handles[f"plant.{name}"].value

    def _looks(self, values: dict[str, Any]) -> dict[str, Look]:
        """How each folder (by title) and input (by path; a toggle by its key) is to look
        under ``values``: shown if it applies, disabled if a toggle makes it unused or it
        lies inside an unticked part."""
        form = self.form
        looks = {section.title: Look(shown(section.when, values)) for section in form.sections}
        unticked = [t for t in form.toggles.values() if values[t.key] == t.none_when]
        unused = {path for toggle in unticked for path in toggle.numbers}
        parts = tuple(f"{toggle.path}." for toggle in unticked)
        for path, number in form.numbers.items():
            looks[path] = Look(shown(number.when, values), path in unused)
        for toggle in form.toggles.values():
            visible = any(looks[path].visible for path in toggle.numbers)
            looks[toggle.key] = Look(visible, toggle.path.startswith(parts))
        for path, choice in form.choices.items():
            looks[path] = Look(shown(choice.when, values), path.startswith(parts))
        return looks

    def orders(self) -> list[float]:
        """Where the folders every system has stand on the page (not one shown for one kind
        alone, as a swing-up's), for inputs built in their place."""
        sections = self.form.sections
        return [self.folders[s.title].order for s in sections if s.when is None]

    def remove(self) -> None:
        """Take every input off the page (the tab switched to another system's)."""
        for folder in self.folders.values():
            folder.remove()

    def mark(self, invalid_paths: set[str]) -> None:
        """Flag the inputs whose values were refused with a ⚠ before their label."""
        form = self.form
        flagged = {found for path in invalid_paths for found in inputs_of(path, form)}
        for path in self.invalid | flagged:
            handle = self.handles.get(path) or self.choices[path]
            label = form.numbers[path].label if path in form.numbers else form.choices[path].label
            handle.label = f"⚠ {label}" if path in flagged else label
        self.invalid = flagged


def folder_places(sections: tuple[Section, ...], orders: list[float] | None) -> list[float | None]:
    """Where each section's folder goes: the folders every system has at ``orders`` (None:
    in turn), one shown for one kind alone halfway between its neighbours."""
    if orders is None:
        return [None] * len(sections)
    given = iter(orders)
    places: list[float | None] = [None if s.when is not None else next(given) for s in sections]
    for index, place in enumerate(places):
        if place is None:
            before = places[index - 1] if index else orders[0] - 1.0
            after = next((p for p in places[index + 1 :] if p is not None), None)
            places[index] = before + 0.5 if after is None else (before + after) / 2
    return places

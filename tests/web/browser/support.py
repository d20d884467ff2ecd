"""Helpers that drive viser's page the way a user does: by labels, buttons and text."""

from __future__ import annotations

import re

from cartpole_ftc.viewer.bench import CART_X

READY_TIMEOUT = 30_000  # ms
OUTCOME = re.compile(r"Outcome: (converged|completed|diverged)")


def wait_ready(page) -> None:
    """Wait until the tab's GUI has arrived (its status line is shown)."""
    page.get_by_text("Outcome:").first.wait_for(timeout=READY_TIMEOUT)


def choose(page, label: str, option: str) -> None:
    """Pick ``option`` in the dropdown labelled ``label``."""
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def open_folder(page, title: str) -> None:
    """Expand a collapsed folder of the control panel."""
    page.get_by_text(title, exact=True).click()


def number_input(page, label_start: str):
    """The number input whose label starts with ``label_start`` (labels end in a range)."""
    return page.get_by_label(re.compile("^(⚠ )?" + re.escape(label_start)))


def set_number(page, label_start: str, value: str) -> None:
    """Type ``value`` into a number input and leave it, as a user does."""
    field = number_input(page, label_start)
    field.fill(value)
    field.press("Tab")


def outcome(page, timeout: float = 60_000) -> str:
    """The final status line, once the played run has reached its end."""
    line = page.locator("p").filter(has_text=OUTCOME)
    line.wait_for(timeout=timeout)
    return line.inner_text()


def cart_x(page) -> float | None:
    """Where the page's 3D scene has the cart (m): viser's pose of ``/track/cart``."""
    return page.evaluate(CART_X)

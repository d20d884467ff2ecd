"""Nested request dictionaries: merged, copied and set along field paths."""

from __future__ import annotations

import copy

import pytest

from cartpole_ftc.merge import copy_tree, deep_merge, get_path, set_path, with_path
from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve

TREE = resolve({"preset": "scenario-2"}).model_dump()


def test_deep_merge_shares_nothing_with_either_side() -> None:
    base, overrides = copy.deepcopy(TREE), {"controller": {"beta": [1.0, 2.0, 3.0, 4.0]}}
    merged = deep_merge(base, overrides)
    merged["controller"]["beta"][0] = -1.0
    merged["plant"]["cart_mass"] = -1.0
    merged["kicks"].append({"time": 1.0})
    assert base == TREE
    assert overrides == {"controller": {"beta": [1.0, 2.0, 3.0, 4.0]}}


def test_copy_tree_equals_deepcopy_and_copies_every_container() -> None:
    tree = {"a": [1, {"b": 2.5, "c": None}], "d": "text", "e": (1, 2)}
    copied = copy_tree(tree)
    assert copied == copy.deepcopy(tree)
    assert copied["a"] is not tree["a"] and copied["a"][1] is not tree["a"][1]


def test_with_path_sets_what_set_path_sets_and_leaves_the_tree_alone() -> None:
    for path, value in [
        ("controller.beta[2]", 9.0),
        ("initial_state.theta", 0.3),
        ("disturbance.magnitude", 5.0),
        ("plant.new_dictionary.key", 1),
    ]:
        expected = copy.deepcopy(TREE)
        set_path(expected, path, value)
        assert with_path(TREE, path, value) == expected
    assert resolve({"preset": "scenario-2"}).model_dump() == TREE


def test_with_path_copies_only_what_lies_on_the_path() -> None:
    changed = with_path(TREE, "controller.beta[0]", 0.5)
    assert changed["controller"] is not TREE["controller"]
    assert changed["controller"]["beta"] is not TREE["controller"]["beta"]
    assert changed["plant"] is TREE["plant"]  # shared: the reason it is cheap
    assert changed["disturbance"] is TREE["disturbance"]


@pytest.mark.parametrize(
    ("path", "message"),
    [("controller.beta[7]", "out of range"), ("duration.x", "not inside an object")],
)
def test_with_path_refuses_what_set_path_refuses(path: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        with_path(TREE, path, 1.0)
    with pytest.raises(ValueError, match=message):
        set_path(copy.deepcopy(TREE), path, 1.0)


def test_presets_are_untouched_by_requests_resolved_from_them() -> None:
    before = copy.deepcopy(PRESETS["scenario-1"].overrides)
    request = resolve({"preset": "scenario-1", "controller": {"gamma": 3.0}})
    assert request.controller.gamma == 3.0
    assert PRESETS["scenario-1"].overrides == before


def test_get_path_is_none_where_nothing_is():
    tree = {"controller": {"beta": [1.0, 2.0]}, "kicks": []}
    assert get_path(tree, "controller.beta[1]") == 2.0
    for missing in ("controller.beta[2]", "kicks[0].force", "controller.beta.x", "x[0]"):
        assert get_path(tree, missing) is None, missing

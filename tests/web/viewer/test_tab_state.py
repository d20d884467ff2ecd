"""Facts about a tab's state, without a browser or widgets: its request, its runs, playback,
kicks, and the previews it asks for."""

from __future__ import annotations

import ast
from concurrent.futures import Future
from pathlib import Path

import pytest

import cartpole_ftc.viewer as viewer
from cartpole_ftc.results import resolve
from cartpole_ftc.viewer.form import form_values
from cartpole_ftc.viewer.recording import Recording
from cartpole_ftc.viewer.tab_state import (
    DEFAULT_PRESET,
    PAPERWORK_AFTER,
    Stats,
    TabState,
    kick,
    with_kick,
)

SHORT = {"preset": "scenario-1", "duration": 2.0}


def values(request: dict, **changes) -> dict:
    """What the inputs hold for ``request``, with some of them changed (by path)."""
    return {**form_values(resolve(request)), **changes}


def loaded(state: TabState, request: dict = SHORT) -> Recording:
    """``state`` with ``request``'s run loaded at t = 0."""
    recording = Recording.of(resolve(request))
    state.load(recording)
    return recording


def test_a_new_tab_holds_the_default_preset_and_no_run():
    state = TabState()
    assert state.current() == {"preset": DEFAULT_PRESET}
    assert state.resolved == resolve({"preset": DEFAULT_PRESET})
    assert not state.modified
    assert state.recording is None and state.preview is None and state.reference is None


def test_an_edit_sends_the_preset_and_only_what_changed():
    state = TabState()
    assert state.edit(values({"preset": DEFAULT_PRESET}, **{"controller.gamma": 2.5})) == []
    assert state.current() == {"preset": DEFAULT_PRESET, "controller": {"gamma": 2.5}}
    assert state.modified and state.resolved.controller.gamma == 2.5


def test_a_refused_edit_names_the_field_and_keeps_the_last_valid_request():
    state = TabState()
    state.edit(values({"preset": DEFAULT_PRESET}, **{"controller.gamma": 2.5}))
    found = state.edit(values({"preset": DEFAULT_PRESET}, **{"plant.cart_mass": -1.0}))
    assert [path for path, _ in found] == ["plant.cart_mass"]
    assert state.resolved is None and state.current() is None and state.to_run() is None
    assert state.edited["plant"] == {"cart_mass": -1.0}  # what the link shows
    assert state.request == {"preset": DEFAULT_PRESET, "controller": {"gamma": 2.5}}


def test_choosing_a_preset_drops_the_kicks_and_the_loaded_run():
    state = TabState()
    loaded(state)
    state.kicks = [kick(1.0, 1, 20.0, 0.1)]
    shown = state.choose("paper-gains")
    assert shown == resolve({"preset": "paper-gains"})
    assert state.preset == "paper-gains" and state.kicks == [] and state.recording is None


def test_opening_a_request_takes_its_preset_and_kicks_and_a_refused_one_its_preset():
    state = TabState()
    request = with_kick({"preset": "scenario-2"}, kick(1.5, -1, 10.0, 0.2))
    assert state.open(request).kicks[0].force == -10.0
    assert state.preset == "scenario-2" and state.kicks == request["kicks"]
    assert state.open({"preset": "hand-tuned", "duration": -1}) == resolve({"preset": "hand-tuned"})
    assert state.open({"preset": "no-such-preset"}) == resolve({"preset": DEFAULT_PRESET})
    assert state.kicks == []


def test_run_plays_the_preview_of_these_settings_or_asks_for_a_simulation():
    state = TabState()
    assert state.to_run() == state.resolved  # no preview yet: simulate
    preview = Recording.of(state.resolved)
    state.previewed(preview)
    assert state.to_run() is preview
    state.edit(values({"preset": DEFAULT_PRESET}, **{"controller.gamma": 2.5}))
    assert state.to_run() == state.resolved  # the preview is of the earlier settings


def test_playing_starts_from_zero_and_a_short_run_plays_in_slow_motion():
    state = TabState()
    diverging = Recording.of(resolve({"preset": "paper-gains"}))  # ends at 0.031 s
    state.set_speed(2.0)
    state.play(diverging)
    assert state.clock.playing and state.clock.t == 0.0
    assert state.clock.speed < 0.01  # it lasts seconds of wall time, not one frame
    state.clock.advance(1e3)
    assert state.shown_run() is diverging.run


def test_there_is_nothing_to_kick_before_a_run_is_loaded_or_at_its_end():
    state = TabState()
    state.edit(values(SHORT))
    assert state.kicked(20.0, 0.1, 1) is None
    recording = loaded(state)
    assert state.kicked(20.0, 0.1, 1) is not None
    state.clock.seek(recording.end)  # the end of the settings' duration
    assert state.kicked(20.0, 0.1, 1) is None


def test_a_kick_joins_the_request_at_the_playback_time_and_its_run_plays_on_from_there():
    state = TabState(preset="scenario-1")
    state.edit(values(SHORT))
    before = loaded(state)
    state.clock.start(before.end)
    state.clock.advance(0.5)
    request = state.kicked(20.0, 0.1, -1)
    assert request["kicks"] == [{"time": 0.5, "force": -20.0, "duration": 0.1}]
    kicked = Recording.of(resolve(request))
    state.take_kick(request, resolve(request), kicked)
    assert state.recording is kicked and state.clock.t == 0.5 and state.clock.playing
    assert state.current() == request and state.kicks == request["kicks"]
    due = [state.paperwork_due() for _ in range(PAPERWORK_AFTER + 3)]
    assert due == [False] * PAPERWORK_AFTER + [True, False, False]  # once, a few frames on


def test_kicks_join_the_request_in_time_order_and_the_original_is_untouched():
    request = {"preset": "scenario-1"}
    once = with_kick(request, kick(5.0, 1, 20, 0.1))
    twice = with_kick(once, kick(2.0, -1, 20, 0.1))
    assert request == {"preset": "scenario-1"}
    assert [k["time"] for k in twice["kicks"]] == [2.0, 5.0]
    assert [k.force for k in resolve(twice).kicks] == [-20.0, 20.0]
    assert kick(1.2345678, -1, 20.0, 0.1) == {"time": 1.234568, "force": -20.0, "duration": 0.1}
    assert kick(3.0, 1, -5.0, 0.2)["force"] == 5.0


def test_edits_while_a_preview_is_simulated_collapse_into_one_more():
    state = TabState()
    assert state.preview_wanted() == state.resolved
    state.previewing = Future()
    for gamma in (2.0, 3.0, 4.0):
        state.edit(values({"preset": DEFAULT_PRESET}, **{"controller.gamma": gamma}))
        assert state.preview_wanted() is None  # one is under way
    assert state.preview_ended()  # so one more is wanted, of the latest settings
    assert state.preview_wanted().controller.gamma == 4.0
    state.previewing = Future()
    assert not state.preview_ended()  # nothing changed meanwhile


def test_settings_already_previewed_are_not_simulated_again():
    state = TabState()
    state.previewing = Future()
    state.edit(values({"preset": DEFAULT_PRESET}))  # a tab's inputs filled as it opens
    assert state.preview_wanted() is None  # one is under way
    assert state.preview_ended()
    state.previewed(Recording.of(state.resolved))
    assert state.preview_wanted() is None  # the preview shown is of these settings
    state.edit(values({"preset": DEFAULT_PRESET}, **{"controller.gamma": 2.0}))
    assert state.preview_wanted().controller.gamma == 2.0


def test_no_preview_is_wanted_for_refused_settings_or_a_closed_tab():
    state = TabState()
    state.edit(values({"preset": DEFAULT_PRESET}, **{"plant.cart_mass": -1.0}))
    assert state.preview_wanted() is None
    state = TabState()
    state.stopped.set()
    assert state.preview_wanted() is None


def test_a_preview_is_shown_in_3d_only_while_playback_stands_at_zero():
    state = TabState()
    first = Recording.of(state.resolved)
    assert state.previewed(first) and state.recording is first
    state.play(first)
    state.clock.advance(0.5)
    second = Recording.of(resolve(SHORT))
    assert not state.previewed(second)
    assert state.preview is second and state.recording is first


def test_the_first_pose_of_a_kicked_run_that_differs_is_timed_once():
    before = Recording.of(resolve(SHORT))
    kicked = Recording.of(resolve(with_kick(SHORT, kick(0.5, 1, 50.0, 0.1))))
    stats = Stats(kick_clicked=10.0, kicked_from=before)
    stats.kick_seen(kicked.pose(0.2), now=10.1)  # before the kick: the same pose
    assert stats.first_kicked_pose is None
    stats.kick_seen(kicked.pose(0.7), now=10.25)
    stats.kick_seen(kicked.pose(0.8), now=10.5)
    assert stats.first_kicked_pose == pytest.approx(0.25)


@pytest.mark.parametrize("module", ["tab_state", "form", "clock", "recording", "page_system"])
def test_the_tab_state_and_what_it_imports_of_the_viewer_import_no_viser(module):
    tree = ast.parse((Path(viewer.__file__).parent / f"{module}.py").read_text())
    imported = {
        alias.name
        for node in ast.walk(tree)
        if isinstance(node, ast.Import)
        for alias in node.names
    }
    imported |= {node.module or "" for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    assert not any(name.split(".")[0] == "viser" for name in imported)
    viewer_modules = {name.rsplit(".", 1)[1] for name in imported if ".viewer." in name}
    assert viewer_modules <= {"form", "clock", "recording", "page_system"}


def test_a_wheel_preset_switches_the_tab_to_the_wheel_and_drops_a_cart_reference():
    state = TabState()
    state.reference = loaded(state)
    shown = state.choose("wheel-catch")
    assert state.system == "inertia_wheel" and shown.system == "inertia_wheel"
    assert state.reference is None
    assert state.edit(values({"preset": "wheel-catch"})) == []
    assert state.current() == {"preset": "wheel-catch"}
    state.choose("scenario-2")
    assert state.system == "cartpole" and state.current() is not None


def test_a_wheel_edit_is_named_by_the_wheels_field():
    state = TabState()
    state.choose("wheel-catch")
    found = state.edit(values({"preset": "wheel-catch"}, **{"plant.wheel_inertia": 0.0}))
    assert [path for path, _ in found] == ["plant.wheel_inertia"]
    state.edit(values({"preset": "wheel-catch"}, **{"initial_state.phi_dot": 100.0}))
    assert state.current() == {"preset": "wheel-catch", "initial_state": {"phi_dot": 100.0}}


def test_a_link_to_a_wheel_request_without_a_preset_opens_the_wheels_default():
    state = TabState()
    shown = state.open({"system": "inertia_wheel", "initial_state": {"theta": 0.2}})
    assert state.system == "inertia_wheel" and state.preset == "wheel-catch"
    assert shown.initial_state.theta == 0.2
    state.open({"preset": "wheel-lqr", "duration": 5.0})
    assert state.preset == "wheel-lqr"
    state.open({"preset": "ip02"})
    assert state.system == "cartpole" and state.preset == "ip02"

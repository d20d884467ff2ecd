"""Facts about a tab's address: the request in the fragment, a preset in the query."""

from __future__ import annotations

from urllib.parse import quote

from cartpole_ftc.viewer.address import css_width, fragment, from_cookie, link, requested


def test_a_request_round_trips_through_the_fragment_even_percent_encoded():
    request = {"preset": "scenario-1", "kicks": [{"time": 2.5, "force": -20, "duration": 0.1}]}
    assert requested(fragment(request)) == request
    assert requested(quote(fragment(request), safe="#")) == request


def test_the_fragment_is_compact_json():
    assert fragment({"preset": "scenario-1"}) == '#{"preset":"scenario-1"}'
    assert link("http://host:8000", {"preset": "x"}) == 'http://host:8000/#{"preset":"x"}'


def test_a_query_names_a_preset_and_the_fragment_wins_over_it():
    assert requested("?preset=paper-gains") == {"preset": "paper-gains"}
    assert requested('?preset=paper-gains#{"preset":"scenario-2"}') == {"preset": "scenario-2"}


def test_the_cookie_is_the_browser_s_address_encoded_once_more():
    # location.hash keeps JSON's quotes percent-encoded; page.js encodes the whole again
    address = "?preset=x" + quote('#{"preset":"paper-gains"}', safe="#{}:,")
    cookie = quote(address, safe="")
    assert from_cookie(cookie) == address
    assert requested(from_cookie(cookie)) == {"preset": "paper-gains"}
    assert from_cookie(None) == ""


def test_addresses_that_name_nothing_readable_give_none():
    for address in ("", "?preset=no-such", "#not json", "#[1,2]", "#" + "x" * 20_000):
        assert requested(address) is None


def test_the_css_width_cookie_is_read_leniently():
    assert css_width("390") == 390
    assert css_width(None) == 0 and css_width("wide") == 0 and css_width("-5") == 0


def test_an_inertia_wheel_request_or_preset_is_named_as_a_cart_poles_is():
    assert requested(fragment({"system": "inertia_wheel"})) == {"system": "inertia_wheel"}
    assert requested(fragment({"preset": "wheel-catch"})) == {"preset": "wheel-catch"}
    assert requested("?preset=wheel-lqr") == {"preset": "wheel-lqr"}
    assert requested(fragment({"system": "cartpole"})) == {"system": "cartpole"}

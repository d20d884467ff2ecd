"""Facts about the export texts."""

from __future__ import annotations

import json
import shlex

from cartpole_ftc.viewer.exports import (
    copyable,
    curl_command,
    export_html,
    file_stem,
    request_json,
    shell_quote,
)

REQUEST = {"preset": "scenario-1", "controller": {"beta": [0.7, 0.23, 1.26, 97.0]}}


def test_the_curl_command_posts_the_request_to_this_servers_simulate_endpoint():
    command = curl_command(REQUEST, "http://192.168.1.20:8000")
    words = shlex.split(command.replace("\\\n", " "))
    assert words[:4] == ["curl", "-X", "POST", "http://192.168.1.20:8000/api/simulate"]
    assert words[words.index("-H") + 1] == "Content-Type: application/json"
    assert json.loads(words[words.index("-d") + 1]) == REQUEST
    assert "?format=csv" in curl_command(REQUEST, "http://h:1", csv=True)


def test_single_quotes_survive_the_shell():
    assert shlex.split(shell_quote("it's")) == ["it's"]


def test_the_request_json_round_trips():
    assert json.loads(request_json(REQUEST)) == REQUEST


def test_file_names_say_preset_and_whether_it_was_changed():
    assert file_stem({"preset": "paper-gains"}) == "cartpole-paper-gains"
    assert file_stem(REQUEST) == "cartpole-scenario-1-custom"


def test_shown_text_is_escaped_and_copyable():
    block = copyable("t", '<b>"x"</b>', 2, "id")
    assert "&lt;b&gt;" in block and "<textarea readonly" in block and ">Copy</button>" in block
    page = export_html(REQUEST, "http://h:1")
    assert page.count("<textarea") == 3 and "http" in page

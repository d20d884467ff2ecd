"""Every kind of bad input gets 422 (or a websocket error) naming the field path and the rule.

Each case lists the body as sent, the location it must be refused at (``body.plant.mass``;
a list where a part holds a dot), and the rule's type.
No answer is a 5xx, and none contains NaN or Infinity.
"""

from __future__ import annotations

import json
from typing import Any

import httpx
import pytest
from fastapi.testclient import TestClient

from .support import strict_json

pytestmark = pytest.mark.anyio

DEEP = "[" * 5000 + "]" * 5000
DEEPISH = "[" * 600 + "]" * 600  # decodes, but a deep copy of it would overflow the stack
NESTED = json.loads(DEEPISH)

SIMULATE_CASES = [
    # (case, body as sent, location, type)
    ("malformed JSON", '{"duration": 1', "body.14", "json_invalid"),
    ("not an object", "[1, 2]", "body", "model_attributes_type"),
    ("missing body", "", "body", "missing"),
    ("wrong type", '{"duration": "long"}', "body.duration", "float_parsing"),
    ("wrong nested type", '{"plant": 3}', "body.plant", "model_attributes_type"),
    ("unknown field", '{"speed": 1}', "body.speed", "extra_forbidden"),
    ("unknown nested field", '{"plant": {"mass": 1}}', "body.plant.mass", "extra_forbidden"),
    ("NaN", '{"duration": NaN}', "body.duration", "finite_number"),
    ("Infinity", '{"initial_state": {"x": Infinity}}', "body.initial_state.x", "finite_number"),
    ("-Infinity", '{"plant": {"gravity": -Infinity}}', "body.plant.gravity", "finite_number"),
    (
        "NaN in a list",
        '{"controller": {"beta": [NaN, 1, 1, 1]}}',
        "body.controller.beta.0",
        "finite_number",
    ),
    (
        "zero mass (under a gram)",
        '{"plant": {"cart_mass": 0}}',
        "body.plant.cart_mass",
        "greater_than_equal",
    ),
    ("negative mass", '{"model": {"pole_mass": -1}}', "body.model.pole_mass", "greater_than_equal"),
    (
        "zero length",
        '{"plant": {"pole_length": 0}}',
        "body.plant.pole_length",
        "greater_than_equal",
    ),
    (
        "negative length",
        '{"model": {"pole_length": -0.5}}',
        "body.model.pole_length",
        "greater_than_equal",
    ),
    ("zero period", '{"control_period": 0}', "body.control_period", "greater_than_equal"),
    ("negative period", '{"control_period": -0.001}', "body.control_period", "greater_than_equal"),
    ("too-large period", '{"control_period": 0.1}', "body.control_period", "less_than_equal"),
    ("zero output period", '{"output_period": 0}', "body.output_period", "greater_than"),
    (
        "output period not a multiple",
        '{"output_period": 0.0015}',
        "body.output_period",
        "not_a_multiple",
    ),
    ("zero duration", '{"duration": 0}', "body.duration", "greater_than"),
    ("shorter than a period", '{"duration": 0.0005}', "body.duration", "shorter_than_a_period"),
    (
        "LQR without a solution",
        '{"plant": {"gravity": 0}, "controller": {"kind": "lqr"}}',
        "body.controller.q",
        "no_lqr_solution",
    ),
    ("duration over 600 s", '{"duration": 600.5}', "body.duration", "less_than_equal"),
    (
        "over 2,000,000 steps",
        '{"duration": 600, "control_period": 1e-4}',
        "body.control_period",
        "too_many_steps",
    ),
    (
        "|θ0| = π/2 under api",
        '{"initial_state": {"theta": 1.5707963267948966}}',
        "body.initial_state.theta",
        "outside_normal_form",
    ),
    (
        "θ0 < -π/2 under api",
        '{"initial_state": {"theta": -2.0}}',
        "body.initial_state.theta",
        "outside_normal_form",
    ),
    (
        "too few gains",
        '{"controller": {"beta": [1, 2, 3]}}',
        "body.controller.beta",
        "wrong_gain_count",
    ),
    (
        "too many gains",
        '{"controller": {"beta": [1, 2, 3, 4, 5]}}',
        "body.controller.beta",
        "wrong_gain_count",
    ),
    (
        "no gains under lqr",
        '{"controller": {"kind": "lqr", "beta": []}}',
        "body.controller.beta",
        "wrong_gain_count",
    ),
    (
        "non-positive gain",
        '{"controller": {"beta": [1, 0, 3, 4]}}',
        "body.controller.beta.1",
        "greater_than",
    ),
    ("non-integer ell", '{"controller": {"ell": 1.5}}', "body.controller.ell", "int_from_float"),
    ("ell below 1", '{"controller": {"ell": 0}}', "body.controller.ell", "greater_than_equal"),
    ("ell as text", '{"controller": {"ell": "two"}}', "body.controller.ell", "int_parsing"),
    (
        "unknown controller",
        '{"controller": {"kind": "pid"}}',
        "body.controller.kind",
        "literal_error",
    ),
    ("unknown preset", '{"preset": "scenario-9"}', "body.preset", "unknown_preset"),
    ("preset not a string", '{"preset": 3}', "body.preset", "unknown_preset"),
    (
        "window ends before it starts",
        '{"disturbance": {"t_start": 5, "t_end": 1}}',
        "body.disturbance.t_end",
        "window_order",
    ),
    ("5,000-digit integer", '{"duration": ' + "9" * 5000 + "}", "body", "json_invalid"),
    ("nested deeper than JSON decodes", '{"duration": ' + DEEP + "}", "body", "json_invalid"),
    (
        "nested too deep to merge with a preset",
        '{"preset": "scenario-1", "x": ' + DEEPISH + "}",
        "body",
        "too_deep",
    ),
]

BATCH_CASES = [
    ("empty batch", {"base": {}}, "body", "value_error"),
    ("run nested too deep to merge", {"runs": [{"plant": {"x": NESTED}}]}, "body", "too_deep"),
    ("unknown field", {"base": {}, "runs": [{}], "seed": 1}, "body.seed", "extra_forbidden"),
    (
        "invalid base",
        {"base": {"duration": -1}, "runs": [{}]},
        "body.base.duration",
        "greater_than",
    ),
    (
        "unknown preset in base",
        {"base": {"preset": "x"}, "runs": [{}]},
        "body.base.preset",
        "unknown_preset",
    ),
    (
        "invalid run",
        {"runs": [{}, {"controller": {"beta": [1]}}]},
        "body.runs.1.controller.beta",
        "wrong_gain_count",
    ),
    (
        "NaN in a run",
        {"runs": [{"duration": float("nan")}]},
        "body.runs.0.duration",
        "finite_number",
    ),
    (
        "invalid grid value",
        {"grid": {"controller.ell": [1, 0]}},
        "body.grid.1.controller.ell",
        "greater_than_equal",
    ),
    (
        "bad grid path",
        {"grid": {"controller.bet[0]": [1]}},
        ["body", "grid", 0, "controller.bet[0]"],
        "bad_path",
    ),
    (
        "grid path out of range",
        {"grid": {"controller.beta[9]": [1]}},
        ["body", "grid", 0, "controller.beta[9]"],
        "bad_path",
    ),
    ("grid values not a list", {"grid": {"duration": 3}}, "body.grid.duration", "list_type"),
    (
        "a number for a boolean",
        {"runs": [{}], "include_trajectories": 0},
        "body.include_trajectories",
        "bool_type",
    ),
    (
        "over 10,000 runs in a grid",
        {"grid": {"duration": [1.0] * 10_001}},
        "body.grid",
        "too_many_runs",
    ),
    (
        "over 10,000 grid points",
        {"grid": {"duration": [1.0] * 101, "controller.gamma": [1.0] * 100}},
        "body.grid",
        "too_many_runs",
    ),
    ("over 10,000 listed runs", {"runs": [{}] * 10_001}, "body.runs", "too_many_runs"),
]

STREAM_CASES = [
    ("malformed JSON", "{not json", "", "json_invalid"),
    ("binary garbage", b"\xff\xfe\x00", "", "json_invalid"),
    ("not an object", "[1]", "", "dict_type"),
    ("no type", "{}", "type", "union_tag_not_found"),
    ("unknown type", '{"type": "jump"}', "type", "union_tag_invalid"),
    ("unknown field", '{"type": "pause", "for": 3}', "for", "extra_forbidden"),
    (
        "bad request",
        '{"type": "start", "request": {"controller": {"beta": [1]}}}',
        "request.controller.beta",
        "wrong_gain_count",
    ),
    (
        "NaN in the request",
        '{"type": "start", "request": {"duration": NaN}}',
        "request.duration",
        "finite_number",
    ),
    (
        "unknown preset",
        '{"type": "start", "request": {"preset": "nope"}}',
        "request.preset",
        "unknown_preset",
    ),
    (
        "|θ0| ≥ π/2",
        '{"type": "start", "request": {"initial_state": {"theta": 1.6}}}',
        "request.initial_state.theta",
        "outside_normal_form",
    ),
    ("NaN speed", '{"type": "start", "speed": NaN}', "speed", "finite_number"),
    ("negative speed", '{"type": "start", "speed": -1}', "speed", "greater_than_equal"),
    ("speed too high", '{"type": "speed", "value": 1e9}', "value", "less_than_equal"),
    ("speed without a value", '{"type": "speed"}', "value", "missing"),
    ("too large", '{"type": "start", "pad": "' + "x" * (1 << 20) + '"}', "", "too_large"),
]


def path(loc: str | list) -> list:
    """A location written ``body.runs.1.duration`` as a list (a list is left as it is)."""
    if isinstance(loc, list):
        return loc
    return [int(part) if part.isdigit() else part for part in loc.split(".") if part]


def refused_at(detail: list[dict[str, Any]], loc: str | list, kind: str) -> dict[str, Any]:
    """The error of ``detail`` at ``loc``, checked to name the rule ``kind`` in words."""
    loc = path(loc)
    matches = [error for error in detail if error["loc"] == loc]
    assert matches, f"no error at {loc}: {detail}"
    assert matches[0]["type"] == kind, matches[0]
    assert matches[0]["msg"]
    return matches[0]


@pytest.mark.parametrize(
    ("body", "loc", "kind"), [c[1:] for c in SIMULATE_CASES], ids=[c[0] for c in SIMULATE_CASES]
)
async def test_simulate_refuses(
    client: httpx.AsyncClient, body: str, loc: str | list, kind: str
) -> None:
    headers = {"content-type": "application/json"}
    response = await client.post("/api/simulate", content=body, headers=headers)
    assert response.status_code == 422
    refused_at(strict_json(response.text)["detail"], loc, kind)


@pytest.mark.parametrize(
    ("body", "loc", "kind"), [c[1:] for c in BATCH_CASES], ids=[c[0] for c in BATCH_CASES]
)
async def test_batch_refuses(
    client: httpx.AsyncClient, body: dict, loc: str | list, kind: str
) -> None:
    headers = {"content-type": "application/json"}
    response = await client.post("/api/batch", content=json.dumps(body), headers=headers)
    assert response.status_code == 422
    refused_at(strict_json(response.text)["detail"], loc, kind)


@pytest.mark.parametrize(
    ("message", "loc", "kind"), [c[1:] for c in STREAM_CASES], ids=[c[0] for c in STREAM_CASES]
)
def test_stream_refuses_and_stays_open(
    test_client: TestClient, message: str | bytes, loc: list, kind: str
) -> None:
    with test_client.websocket_connect("/api/stream") as ws:
        if isinstance(message, bytes):
            ws.send_bytes(message)
        else:
            ws.send_text(message)
        error = strict_json(ws.receive_text())
        assert error["type"] == "error"
        refused_at(error["detail"], loc, kind)
        ws.send_json({"type": "start", "request": {"duration": 0.1}, "speed": 0})
        assert [strict_json(ws.receive_text())["type"] for _ in range(3)] == [
            "meta",
            "frames",
            "done",
        ]


async def test_a_nan_input_is_echoed_as_text_not_as_nan(client: httpx.AsyncClient) -> None:
    headers = {"content-type": "application/json"}
    response = await client.post("/api/simulate", content='{"duration": NaN}', headers=headers)
    error = refused_at(strict_json(response.text)["detail"], ["body", "duration"], "finite_number")
    assert error["input"] == "nan"


async def test_a_body_over_the_size_limit_is_refused_413(client: httpx.AsyncClient) -> None:
    body = json.dumps({"runs": [{}] * 10, "pad": "x" * (9 * 1024 * 1024)})
    response = await client.post(
        "/api/batch", content=body, headers={"content-type": "application/json"}
    )
    assert response.status_code == 413


@pytest.mark.parametrize("path", ["/api/simulate", "/api/batch"])
@pytest.mark.parametrize("content_type", ["text/plain", "application/x-www-form-urlencoded", None])
async def test_a_body_that_is_not_sent_as_json_is_refused_415_saying_so(
    client: httpx.AsyncClient, path: str, content_type: str | None
) -> None:
    headers = {"content-type": content_type} if content_type else {}
    response = await client.post(path, content='{"runs": [{}]}', headers=headers)
    assert response.status_code == 415
    error = refused_at(response.json()["detail"], "header.content-type", "unsupported_media_type")
    assert "Content-Type: application/json" in error["msg"]
    assert (repr(content_type) if content_type else "none") in error["msg"]


async def test_a_json_media_type_with_a_charset_is_json(client: httpx.AsyncClient) -> None:
    headers = {"content-type": "application/json; charset=utf-8"}
    response = await client.post("/api/simulate", content='{"duration": 0.1}', headers=headers)
    assert response.status_code == 200


async def test_unknown_fields_are_answered_with_the_closest_name(
    client: httpx.AsyncClient,
) -> None:
    response = await client.post("/api/simulate", json={"controller": {"betta": [1, 2, 3, 4]}})
    error = refused_at(response.json()["detail"], "body.controller.betta", "extra_forbidden")
    assert error["msg"] == "unknown field 'betta'; did you mean 'beta'?"
    response = await client.post("/api/batch", json={"grid": {"controller.betta[0]": [1, 2]}})
    error = refused_at(
        response.json()["detail"], ["body", "grid", 0, "controller.betta[0]"], "bad_path"
    )
    assert error["msg"] == "unknown field 'betta'; did you mean controller.beta[0]?"

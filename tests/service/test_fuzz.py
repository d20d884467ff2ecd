"""Property-based fuzzing: no request the OpenAPI schema describes, valid or not, gets a 5xx.

Schemathesis generates bodies and query strings from ``/openapi.json``, both schema-valid and
deliberately invalid ones, and calls the app in-process. Every response must conform to the
document (status codes, content types, bodies) and none may be a server error. One check is
left out: "schema-valid data must be accepted", because some rules span fields and cannot be
written in JSON Schema (the gain count under ``api``, ``output_period`` a multiple of
``control_period``, the step limit): those requests are rightly refused with 422.
Bounded and deterministic: a fixed number of examples per operation, derandomized.
"""

from __future__ import annotations

import json

import schemathesis
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from schemathesis.specs.openapi.checks import positive_data_acceptance

from cartpole_ftc.service import messages

from .support import make_app

EXAMPLES = 50  # per operation and generation mode

# Queued jobs are not what is fuzzed: room for every generated one, so none is refused 503.
schema = schemathesis.openapi.from_asgi("/openapi.json", make_app(max_queued_jobs=10_000))
schema.config.generation.update(max_examples=EXAMPLES, deterministic=True)

FUZZ_SETTINGS = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=list(HealthCheck),
)


@schema.parametrize()
@FUZZ_SETTINGS
def test_no_request_gets_a_server_error(case: schemathesis.Case) -> None:
    response = case.call()
    assert response.status_code < 500, response.text[:500]
    case.validate_response(response, excluded_checks=[positive_data_acceptance])


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=20),
    lambda children: (
        st.lists(children, max_size=5) | st.dictionaries(st.text(max_size=10), children, max_size=5)
    ),
    max_leaves=20,
)
COMMAND_LIKE = st.fixed_dictionaries(
    {"type": st.sampled_from(["start", "pause", "resume", "speed", "stop", "jump"])},
    optional={"request": JSON_VALUES, "speed": JSON_VALUES, "value": JSON_VALUES},
)


@given(st.one_of(JSON_VALUES, COMMAND_LIKE))
@FUZZ_SETTINGS
def test_any_stream_message_is_a_command_or_a_clear_refusal(value: object) -> None:
    text = json.dumps(value)  # NaN and Infinity included, as a careless client would send
    try:
        command = messages.parse(text)
    except messages.BadMessageError as bad:
        detail = bad.detail
    else:
        assert command.type in {"start", "pause", "resume", "speed", "stop"}
        return
    assert detail
    assert all(error["msg"] and isinstance(error["loc"], list) for error in detail)
    json.dumps(detail, allow_nan=False)  # the refusal itself is valid JSON

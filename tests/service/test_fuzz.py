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
from collections.abc import Iterator

import pytest
import schemathesis
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from schemathesis.specs.openapi.checks import positive_data_acceptance

from cartpole_ftc.service import messages

from .support import make_app

EXAMPLES = 50  # per operation and generation mode

# Queued jobs are not what is fuzzed: room for every generated one, so none is refused 503.
schema = schemathesis.openapi.from_asgi(
    "/openapi.json", make_app(max_queued_jobs=10_000, max_client_active_jobs=10_000)
)
JSON = {"Content-Type": "application/json"}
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


# Mostly plausible values (so that a spec gets past its first rule), and the extremes.
NUMBERS = st.one_of(
    st.sampled_from([0.1, 0.5, 1.0, 2.0, 41.0]),
    st.sampled_from([1e308, -1e308, 1e-308, 0.0, 2.0**63]),
    st.floats(),
    st.integers(),
)
PATHS = st.sampled_from(
    [
        "initial_state.x",
        "plant.cart_mass",
        "controller.beta[3]",
        "controller.beta[7]",  # past the list's end
        "kicks[0].force",  # a list the base does not have
        "disturbance.amplitude",
        "controller.beta",
        "x[0][0]",
        "a..b",
    ]
)
BASES = st.fixed_dictionaries(
    {"preset": st.sampled_from(["scenario-1", "scenario-1", "lqr-baseline", "nope"])},
    optional={"duration": NUMBERS, "control_period": NUMBERS},
)
AXES = st.fixed_dictionaries(
    {"path": PATHS, "from": NUMBERS, "to": NUMBERS, "steps": st.integers(-1, 300)}
)
MONTECARLO = {
    "kind": "montecarlo",
    "samples": 4,
    "vary": {"plant.cart_mass": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True}},
}
DISTRIBUTIONS = st.fixed_dictionaries(
    {"dist": st.sampled_from(["uniform", "normal", "cauchy"])},
    optional={"low": NUMBERS, "high": NUMBERS, "std": NUMBERS, "relative": st.booleans()},
)
JOB_SPECS = st.one_of(
    st.fixed_dictionaries(
        {"kind": st.just("map"), "base": BASES, "axes": st.lists(AXES, min_size=2, max_size=2)}
    ),
    st.fixed_dictionaries(
        {
            "kind": st.just("montecarlo"),
            "base": BASES,
            "samples": st.integers(-1, 10_001),
            "vary": st.dictionaries(PATHS, DISTRIBUTIONS, max_size=3),
        },
        optional={"seed": st.integers(-1, 2**64)},
    ),
    st.fixed_dictionaries(
        {
            "kind": st.just("batch"),
            "base": BASES,
            "grid": st.dictionaries(PATHS, st.lists(NUMBERS, max_size=4), max_size=2),
        }
    ),
    st.fixed_dictionaries(
        {"kind": st.just("tune"), "base": BASES, "budget": st.integers(-1, 200_000)},
        optional={"popsize": st.integers(0, 100), "mismatch": NUMBERS},
    ),
)


@pytest.fixture(scope="module")
def jobs_api(tmp_path_factory) -> Iterator[TestClient]:
    """The app the job specs are posted to (its lifespan once for all the examples)."""
    app = make_app(data_dir=tmp_path_factory.mktemp("jobs"), max_client_active_jobs=10_000)
    with TestClient(app, raise_server_exceptions=False) as client:
        yield client


MAP_AXIS_X = {"path": "initial_state.x", "from": 0, "to": 1, "steps": 2}
UNIFORM = {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True}


@given(JOB_SPECS)
@example({**MONTECARLO, "samples": 10_000, "base": {"duration": 41}})  # past the step budget
@example({"kind": "map", "axes": [{**MAP_AXIS_X, "path": "controller.beta[7]"}, MAP_AXIS_X]})
@example({"kind": "map", "axes": [{**MAP_AXIS_X, "path": "kicks[0].force"}, MAP_AXIS_X]})
@example(
    {**MONTECARLO, "vary": {"plant.cart_mass": {"dist": "uniform", "low": -1e308, "high": 1e308}}}
)
@settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=list(HealthCheck),
)
def test_no_job_spec_gets_a_server_error(jobs_api: TestClient, spec: dict) -> None:
    response = jobs_api.post("/api/jobs", content=json.dumps(spec).encode(), headers=JSON)
    assert response.status_code in (202, 422), (spec, response.text[:500])
    if response.status_code == 202:  # not what is tested: stopped (and removed) at once
        ticket = response.json()
        jobs_api.delete(f"/api/jobs/{ticket['id']}", headers={"X-Job-Token": ticket["token"]})
    else:
        assert all(error["loc"][0] == "body" for error in response.json()["detail"])

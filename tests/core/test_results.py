"""Facts about the public result, over requests drawn at random within the schema's bounds."""

from __future__ import annotations

import json
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from cartpole_ftc import simulate

positive = st.floats(1e-3, 1e4)
length = st.floats(1e-3, 100.0)
angle = st.floats(-1.49, 1.49)
anything = st.floats(-100.0, 100.0)

requests = st.fixed_dictionaries(
    {
        "plant": st.fixed_dictionaries(
            {
                "cart_mass": positive,
                "pole_mass": positive,
                "pole_length": length,
                "gravity": st.floats(0.0, 100.0),
            }
        ),
        "controller": st.fixed_dictionaries(
            {
                "kind": st.sampled_from(["api", "lqr", "none"]),
                "beta": st.lists(st.floats(1e-3, 1e6), min_size=4, max_size=4),
                "ell": st.integers(1, 50),
                "gamma": st.floats(0.0, 1e6),
                "u_max": st.none() | st.floats(1e-3, 1e6),
            }
        ),
        "initial_state": st.fixed_dictionaries(
            {"x": anything, "x_dot": anything, "theta": angle, "theta_dot": anything}
        ),
        "disturbance": st.fixed_dictionaries(
            {
                "kind": st.sampled_from(["none", "sine", "step", "noise"]),
                "amplitude": st.floats(-1e4, 1e4),
            }
        ),
        "duration": st.floats(0.01, 2.0),
        "control_period": st.sampled_from([1e-4, 1e-3, 1e-2]),
    }
)


@settings(
    max_examples=80, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(requests)
def test_any_valid_request_gives_a_finite_result_and_any_invalid_one_a_validation_error(data):
    data["output_period"] = data["control_period"]
    try:
        result = simulate(data)
    except ValidationError as error:
        errors = error.errors()
    else:
        errors = []
    if errors:
        assert all(e["loc"] and e["msg"] for e in errors)
        return
    text = result.model_dump_json()
    assert "NaN" not in text and "Infinity" not in text
    parsed = json.loads(text)
    assert parsed["status"] in {"converged", "completed", "diverged"}
    assert (parsed["status"] == "diverged") == (parsed["reason"] is not None)
    assert all(math.isfinite(v) for v in parsed["trajectory"]["x"])
    assert parsed["t_end"] <= data["duration"] + 1e-9

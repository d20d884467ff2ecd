"""Requests for the "Try it out" of ``/docs``: real ones, each answered 200 as it stands.

FastAPI's ``openapi_examples``: Swagger UI offers them in a menu and fills in the first, so
Execute works out of the box. They are what a student would send first.
"""

from __future__ import annotations

from typing import Any

from fastapi.openapi.models import Example

SIMULATE: dict[str, Example] = {
    "scenario-1": {
        "summary": "scenario-1: the chapter's plant from x0 = [1, 0, π/3, 0]",
        "description": "Converges: settles within 1e-3 at t ≈ 15.1 s.",
        "value": {"preset": "scenario-1"},
    },
    "paper-gains-limited": {
        "summary": "the printed gains with an override: a 100 N actuator limit",
        "description": "β = (13, 12, 11, 20) still diverges, later than without the limit.",
        "value": {"preset": "paper-gains", "controller": {"u_max": 100}},
    },
    "scenario-2-faster-adaptation": {
        "summary": "scenario-2 (a sine disturbance for 20 s ≤ t < 35 s) with γ = 2",
        "value": {"preset": "scenario-2", "controller": {"gamma": 2}},
    },
    "lqr-short": {
        "summary": "the LQR baseline for 10 s",
        "value": {"preset": "lqr-baseline", "duration": 10},
    },
}

FORMAT: dict[str, Example] = {
    "json": {"summary": "the result as JSON", "value": "json"},
    "csv": {"summary": "the trajectory as CSV (a # block of metadata first)", "value": "csv"},
}

_GRID: dict[str, Any] = {
    "base": {"preset": "scenario-1"},
    "grid": {"controller.beta[0]": [0.5, 0.65, 0.8], "initial_state.theta": [0.5, 1.0]},
}

BATCH: dict[str, Example] = {
    "grid": {
        "summary": "a grid: three β1 by two initial angles (6 runs)",
        "value": _GRID,
    },
    "runs": {
        "summary": "listed runs, one of them from another preset",
        "description": "A run's preset replaces the base's as its starting point.",
        "value": {
            "base": {"preset": "scenario-1", "duration": 20},
            "runs": [
                {"controller": {"gamma": 2}},
                {"controller.beta[3]": 80},
                {"preset": "lqr-baseline"},
            ],
        },
    },
    "with-trajectories": {
        "summary": "two short runs with their trajectories",
        "value": {
            "base": {"preset": "scenario-2", "duration": 5},
            "runs": [{}, {"controller": {"ell": 2}}],
            "include_trajectories": True,
        },
    },
}

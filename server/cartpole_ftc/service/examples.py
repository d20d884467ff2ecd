"""Requests for the "Try it out" of ``/docs``: real ones, each answered 200 as it stands.

FastAPI's ``openapi_examples``: Swagger UI offers them in a menu and fills in the first, so
Execute works out of the box. They are what a student would send first. The long runs
return a sample every 0.1 s (401 rows, not 4,001): Swagger UI renders an answer of
half a megabyte slowly.
"""

from __future__ import annotations

from typing import Any

from fastapi.openapi.models import Example

SIMULATE: dict[str, Example] = {
    "scenario-1": {
        "summary": "scenario-1: the chapter's plant from x0 = [1, 0, π/3, 0]",
        "description": "Converges with the tuned gains: within 1e-3 from t ≈ 3.6 s.",
        "value": {"preset": "scenario-1", "output_period": 0.1},
    },
    "paper-gains-limited": {
        "summary": "the printed gains with an override: a 100 N actuator limit",
        "description": "β = (13, 12, 11, 20) still diverges, later than without the limit.",
        "value": {"preset": "paper-gains", "controller": {"u_max": 100}},
    },
    "scenario-2-faster-adaptation": {
        "summary": "scenario-2 (a sine disturbance for 20 s ≤ t < 35 s) with γ = 2",
        "value": {"preset": "scenario-2", "controller": {"gamma": 2}, "output_period": 0.1},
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

GAINS: dict[str, Example] = {
    "paper-gains": {
        "summary": "the printed gains β = (13, 12, 11, 20): why they fail",
        "value": {"preset": "paper-gains"},
    },
    "scenario-1": {
        "summary": "scenario-1's tuned gains β = (1.0807, 0.2829, 4.0733, 73.751)",
        "value": {"preset": "scenario-1"},
    },
    "hand-tuned": {
        "summary": "the hand-tuned gains β = (0.65, 0.23, 1.26, 97), the request's default",
        "value": {"preset": "hand-tuned"},
    },
    "ideal-chain-only": {
        "summary": "gains that pass the ideal chain's test but not the cart–pole's, at ℓ = 5",
        "value": {"controller": {"beta": [1, 1, 3, 20], "ell": 5}},
    },
}

JOBS: dict[str, Example] = {
    "batch": {
        "summary": "a batch in the background: the grid of POST /api/batch",
        "value": {"kind": "batch", **_GRID},
    },
    "map": {
        "summary": "a small region-of-attraction map: 5 × 5 initial states, 10 s each",
        "value": {
            "kind": "map",
            "base": {"preset": "scenario-1", "duration": 10},
            "axes": [
                {"path": "initial_state.x", "from": -2, "to": 2, "steps": 5},
                {"path": "initial_state.theta", "from": -1, "to": 1, "steps": 5},
            ],
        },
    },
    "montecarlo": {
        "summary": "Monte Carlo: 20 runs with the cart's mass ±20 %",
        "value": {
            "kind": "montecarlo",
            "base": {"preset": "scenario-1", "duration": 20},
            "samples": 20,
            "vary": {
                "plant.cart_mass": {"dist": "uniform", "low": -0.2, "high": 0.2, "relative": True}
            },
        },
    },
    "sweep": {
        "summary": "a sweep: the control period from 0.1 ms to 10 ms, the finite-time law's floor",
        "value": {
            "kind": "sweep",
            "base": {"preset": "hand-tuned", "duration": 20},
            "axis": {
                "path": "control_period",
                "from": 0.0001,
                "to": 0.01,
                "steps": 5,
                "scale": "log",
            },
        },
    },
}

STUDY_NAME: dict[str, Example] = {
    "floor-vs-ts": {
        "summary": "the error's floor against the control period",
        "value": "floor-vs-ts",
    },
}

STUDY_CHANGES: dict[str, Example] = {
    "shorter": {
        "summary": "the study with 5 s runs (its base's duration changed)",
        "value": {"base": {"duration": 5}},
    },
}

JOB_ID: dict[str, Example] = {
    "an id": {
        "summary": "the id that POST /api/jobs answered (this one exists on no server)",
        "value": "0123456789abcdef0123456789abcdef",
    },
}

"""The ``cartpole-ftc`` command: simulate from the shell, list presets, start the server.

    cartpole-ftc simulate --preset scenario-2 --set controller.beta=[0.6,0.2,1.3,97] --out run.csv
    cartpole-ftc check --preset paper-gains
    cartpole-ftc presets
    cartpole-ftc serve --host 127.0.0.1 --port 8000

A bad ``--set`` or request is reported on one line and the exit code is 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from cartpole_ftc.batch import apply_overrides
from cartpole_ftc.export import result_to_csv
from cartpole_ftc.merge import parse_value
from cartpole_ftc.presets import PRESETS
from cartpole_ftc.results import resolve, simulate
from cartpole_ftc.schema import SimulationResult

USAGE_ERROR = 2


class UsageError(Exception):
    """A mistake in the command line, reported on one line."""


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    args = _parser().parse_args(argv)
    try:
        return args.command(args)
    except UsageError as error:
        print(f"cartpole-ftc: error: {error}", file=sys.stderr)
        return USAGE_ERROR


def _simulate(args: argparse.Namespace) -> int:
    request = _build_request(args)
    result = simulate(request)
    print(_summary(result))
    if args.out:
        _write(result, Path(args.out))
    return 0


def _check(args: argparse.Namespace) -> int:
    from cartpole_ftc.analysis.gains import check, report

    request = _build_request(args)
    try:
        result = check(request)
    except ValidationError as error:
        raise UsageError(_one_line(error)) from None
    print(result.model_dump_json(indent=2) if args.json else report(result))
    return 0


def _presets(_: argparse.Namespace) -> int:
    for preset in PRESETS.values():
        print(f"{preset.name:14} {preset.title}")
    return 0


def _serve(args: argparse.Namespace) -> int:
    from cartpole_ftc.service.server import serve  # the web layer loads only when asked for

    serve(host=args.host, port=args.port)
    return 0


def _build_request(args: argparse.Namespace) -> Any:
    base: dict[str, Any] = {}
    if args.request:
        base = _read_json(Path(args.request))
    if args.preset:
        base["preset"] = args.preset
    overrides = dict(_parse_assignment(text) for text in args.set)
    try:
        resolved = resolve(base).model_dump()
        return resolve(apply_overrides(resolved, overrides))
    except ValidationError as error:
        raise UsageError(_one_line(error)) from None


def _parse_assignment(text: str) -> tuple[str, Any]:
    path, sep, value = text.partition("=")
    if not sep or not path:
        raise UsageError(f"--set {text!r}: expected FIELD=VALUE, e.g. controller.gamma=2")
    return path.strip(), parse_value(value)  # a bare word such as lqr stays a string


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise UsageError(f"--request {path}: {error}") from None
    if not isinstance(data, dict):
        raise UsageError(f"--request {path}: expected a JSON object")
    return data


def _one_line(error: ValidationError) -> str:
    parts = []
    for item in error.errors():
        where = ".".join(str(part) for part in item["loc"]) or "request"
        parts.append(f"{where}: {item['msg']}")
    return "; ".join(parts)


def _summary(result: SimulationResult) -> str:
    m = result.metrics
    settling = "never" if m.settling_time is None else f"{m.settling_time:.3f} s"
    lines = [
        f"status: {result.status}" + (f" ({result.reason})" if result.reason else ""),
        f"t_end: {result.t_end:.3f} s",
        f"settling_time: {settling} (tolerance {m.settling_tolerance:g})",
        f"peak_force: {m.peak_force:.4g} N",
        f"control_energy: {m.control_energy:.4g} N^2 s",
        f"iae_x: {m.iae_x:.4g} m s",
        f"iae_theta: {m.iae_theta:.4g} rad s",
        f"max_cart_excursion: {m.max_cart_excursion:.4g} m",
        f"final_g_hat: {m.final_g_hat:.4g} N",
    ]
    return "\n".join(lines)


def _write(result: SimulationResult, path: Path) -> None:
    if path.suffix == ".csv":
        text = result_to_csv(result)
    elif path.suffix == ".json":
        text = result.model_dump_json()
    else:
        raise UsageError(f"--out {path}: the file name must end in .json or .csv")
    try:
        path.write_text(text)
    except OSError as error:
        raise UsageError(f"--out {path}: {error}") from None
    print(f"wrote {path}")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cartpole-ftc",
        description="Finite-time stabilisation of the cart–pole: simulate, or serve the app.",
    )
    commands = parser.add_subparsers(required=True, metavar="COMMAND")

    sim = commands.add_parser("simulate", help="run one simulation and print its metrics")
    _request_options(sim)
    sim.add_argument("--out", metavar="FILE", help="write the run to FILE.json or FILE.csv")
    sim.set_defaults(command=_simulate)

    gains = commands.add_parser(
        "check", help="check the gains: Routh–Hurwitz, the linear limit, a probe near the set-point"
    )
    _request_options(gains)
    gains.add_argument("--json", action="store_true", help="print the check as JSON")
    gains.set_defaults(command=_check)

    listing = commands.add_parser("presets", help="list the presets")
    listing.set_defaults(command=_presets)

    serve = commands.add_parser("serve", help="start the web app and the REST API")
    serve.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback)")
    serve.add_argument("--port", type=int, default=8000, help="port (default 8000)")
    serve.set_defaults(command=_serve)
    return parser


def _request_options(command: argparse.ArgumentParser) -> None:
    """--preset, --request and --set: how every command that takes a request is given one."""
    command.add_argument("--preset", choices=sorted(PRESETS), help="start from this preset")
    command.add_argument("--request", metavar="FILE", help="start from a JSON request file")
    command.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="override a field, e.g. controller.beta=[0.6,0.2,1.3,97] or "
        "initial_state.theta=0.8 (repeatable; VALUE is JSON)",
    )


if __name__ == "__main__":
    sys.exit(main())

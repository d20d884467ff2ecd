"""The ``cartpole-ftc`` command: simulate from the shell, list presets, start the server,
play a class against it.

    cartpole-ftc simulate --preset scenario-2 --set controller.beta=[0.6,0.2,1.3,97] --out run.csv
    cartpole-ftc check --preset paper-gains
    cartpole-ftc presets
    cartpole-ftc map --preset scenario-1 --set duration=20 --out map.csv
    cartpole-ftc montecarlo --preset scenario-1 --vary plant.cart_mass=uniform:-0.2:0.2:relative
    cartpole-ftc tune --preset hand-tuned --budget 3000 --seed 0 --out tuned.json
    cartpole-ftc sweep --preset scenario-1 --axis control_period 0.0001 0.01 9 --scale log
    cartpole-ftc study decade-ratio --set controller.gamma=1
    cartpole-ftc serve --host 127.0.0.1 --port 8000
    cartpole-ftc classroom --tabs 50 --users 10 --seconds 30

A bad ``--set`` or request is reported on one line and the exit code is 2; with
``simulate --check`` the exit code is 1 when the run did not converge, and with
``simulate --check settling_time<5 --check peak_force<=17`` when a threshold (or a goal of
the preset's) fails, each failed one named.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from cartpole_ftc.analysis.map import MapSpec
from cartpole_ftc.analysis.montecarlo import MonteCarloSpec
from cartpole_ftc.analysis.studies import STUDIES
from cartpole_ftc.analysis.sweep import SweepResult, SweepSpec, point_value
from cartpole_ftc.analysis.tune import TuneSpec, tune_summary
from cartpole_ftc.batch import apply_overrides
from cartpole_ftc.bounds import capped, more_errors_message
from cartpole_ftc.executors.choice import open_executor
from cartpole_ftc.export import result_to_csv
from cartpole_ftc.goals import Goal, GoalError, GoalResult, assess, parse_goal, verdict
from cartpole_ftc.merge import parse_value
from cartpole_ftc.presets import PRESETS
from cartpole_ftc.progress import progress_bar
from cartpole_ftc.results import resolve, simulate
from cartpole_ftc.schema import Metrics, SimulationResult
from cartpole_ftc.settings import get_settings
from cartpole_ftc.systems.registry import system_of

USAGE_ERROR = 2
CHECK_FAILED = 1  # simulate --check: the run did not converge, or a goal failed
CONVERGED = "converged"  # what a bare --check asks
OUTPUT_FORMATS = (".json", ".csv")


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
    out = _output_path(args.out) if args.out else None  # refused before a long run, not after
    thresholds = [_goal(text) for text in args.check if text != CONVERGED]
    request = _build_request(args)
    result = simulate(request)
    print(_summary(result))
    checked = assess(thresholds, result.metrics)
    for line in (result.goals or []) + checked:
        print(f"goal {verdict(line)}")
    if out:
        _write(result, out)
    if not args.check:
        return 0
    failures = _failures(result, checked, converge=CONVERGED in args.check)
    for failure in failures:
        print(f"cartpole-ftc: check failed: {failure}", file=sys.stderr)
    return CHECK_FAILED if failures else 0


def _goal(text: str) -> Goal:
    """A --check threshold, or a usage error naming its metric, operator or number."""
    try:
        return Goal.model_validate(parse_goal(text))
    except GoalError as error:
        raise UsageError(f"--check {text!r}: {error}") from None


def _failures(result: SimulationResult, checked: list[GoalResult], converge: bool) -> list[str]:
    """What a --check found wrong: the run did not converge (a bare --check asks it), a goal
    of the request or a threshold of the command line failed."""
    failed = []
    if converge and result.status != CONVERGED:
        ended = {"never_caught": "was never caught", "lost": "lost the pole"}
        failed.append(f"the run {ended.get(result.status, result.status)}, not converged")
    return failed + [verdict(g) for g in (result.goals or []) + checked if not g.passed]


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

    if args.dask:
        os.environ["CARTPOLE_FTC_DASK_SCHEDULER"] = args.dask
        get_settings.cache_clear()
    serve(host=args.host, port=args.port)
    return 0


def _classroom(args: argparse.Namespace) -> int:
    _check_classroom(args)
    # the load's clients (httpx, websockets, viser's protocol) load only when asked for
    from cartpole_ftc.classroom.load import play_class, play_class_on_own_server

    play = (args.tabs, args.users, args.seconds)
    if args.url is None:
        play_class_on_own_server(*play)
    else:
        play_class(args.url.rstrip("/"), args.pid, *play)
    return 0


def _check_classroom(args: argparse.Namespace) -> None:
    for name in ("tabs", "users"):
        if getattr(args, name) < 0:
            raise UsageError(f"--{name} {getattr(args, name)}: must be 0 or more")
    if not 0 < args.seconds < math.inf:
        raise UsageError(f"--seconds {args.seconds:g}: must be a number of seconds above 0")
    if (args.url is None) != (args.pid is None):
        raise UsageError("--url and --pid go together (--pid: to read the server's memory, CPU)")
    if args.pid is not None and not Path(f"/proc/{args.pid}").is_dir():
        raise UsageError(f"--pid {args.pid}: no such process on this machine")


def _map(args: argparse.Namespace) -> int:
    given = {
        "axes": [_axis(text) for text in args.axis] or None,
        "stop_when_settled": False if args.full_runs else None,
    }
    spec = _spec(MapSpec, args, given)
    result = _run(spec, args, "map")
    n = spec.axes[1].steps
    print(f"map of {spec.cells} cells ({spec.axes[0].path} × {spec.axes[1].path}, {n} a row)")
    print(", ".join(f"{status}: {count}" for status, count in result.counts.items()))
    if args.out:
        _write_text(Path(args.out), {".csv": result.to_csv, ".json": _json(result)})
    return 0


def _montecarlo(args: argparse.Namespace) -> int:
    vary = dict(_vary(text) for text in args.vary) or None
    given = {"samples": args.samples, "seed": args.seed, "vary": vary, "bins": args.bins}
    spec = _spec(MonteCarloSpec, args, given)
    result = _run(spec, args, "montecarlo")
    low, high = result.success_interval
    settling = result.settling_time.quantiles
    worst = result.worst_case
    print(f"success rate: {result.success_rate:.4f} (95 % Wilson interval {low:.4f}–{high:.4f})")
    print(", ".join(f"{status}: {count}" for status, count in result.counts.items()))
    if settling:
        print(
            "settling_time quantiles [s]: " + ", ".join(f"{k} {v:.3f}" for k, v in settling.items())
        )
    print(f"worst case: sample {worst.index}, {worst.status}, values {worst.values}")
    if args.out:
        _write_text(Path(args.out), {".json": _json(result)})
    return 0


def _tune(args: argparse.Namespace) -> int:
    given = {
        "budget": args.budget,
        "seed": args.seed,
        "objective": args.objective,
        "tune_ell": args.tune_ell or None,
        "tune_gamma": args.tune_gamma or None,
        "peak_force_limit": args.peak_force_limit,
        "excursion_limit": args.excursion_limit,
        "max_saturation": args.max_saturation,
    }
    spec = _spec(TuneSpec, args, given)
    try:
        result = _run(spec, args, "tune", note=_tune_note)
    except KeyboardInterrupt:
        print("cartpole-ftc: tune cancelled", file=sys.stderr)
        return 130
    if args.out:
        _write_text(Path(args.out), {".json": _json(result)})
    print(tune_summary(result))
    return 0 if result.feasible else 1


def _sweep(args: argparse.Namespace) -> int:
    axis = _axis(args.axis) if args.axis else None
    if axis is not None and args.scale:
        axis["scale"] = args.scale
    series = dict(_series(text) for text in args.series) or None
    spec = _spec(SweepSpec, args, {"axis": axis, "series": series})
    _report_sweep(_run(spec, args, "sweep"), ("metrics.settling_time", "metrics.peak_force"), args)
    return 0


def _study(args: argparse.Namespace) -> int:
    study = STUDIES[args.name]
    overrides = dict(_parse_assignment(text) for text in args.set)
    try:
        spec = study.spec(overrides)
    except ValidationError as error:
        raise UsageError(_one_line(error)) from None
    print(f"{study.title}\n{study.sentence}")
    if study.theory:
        print(f"theory: {study.theory}")
    _report_sweep(_run(spec, args, "sweep"), study.shows, args)
    return 0


def _studies(_: argparse.Namespace) -> int:
    for study in STUDIES.values():
        print(f"{study.name:20} {study.title}")
    return 0


def _report_sweep(result: SweepResult, shows: Any, args: argparse.Namespace) -> None:
    """One line per point: value, series, status, the quantities shown, the theory's value."""
    print(f"{result.axis.path} swept, {len(result.points)} points; {result.model_note}")
    theory = result.theory.values if result.theory else None
    names = [name.removeprefix("metrics.") for name in shows]
    print(
        "  ".join([result.axis.path, "series", "status", *names] + (["theory"] if theory else []))
    )
    for index, point in enumerate(result.points):
        cells = [f"{point.value:.4g}", point.series, point.status]
        cells += [_number(point_value(point, name)) for name in shows]
        if theory:
            cells.append(_number(theory[index % len(theory)]))
        print("  ".join(cells))
    if args.out:
        _write_text(Path(args.out), {".csv": result.to_csv, ".json": _json(result)})


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:.4g}"


def _series(text: str) -> tuple[str, Any]:
    """NAME=JSON: a named series, the base's overrides as a JSON object."""
    name, sep, value = text.partition("=")
    parsed = parse_value(value) if sep else None
    if not name or not isinstance(parsed, dict):
        raise UsageError(
            f'--series {text!r}: expected NAME=JSON, e.g. \'LQR={{"controller": '
            '{"kind": "lqr"}}\''
        )
    return name, parsed


def _tune_note(report: Any) -> str:
    if report.best_objective is None:
        return report.note or "no feasible gains yet"
    beta = ", ".join(f"{b:.3g}" for b in report.best_controller["beta"])
    return f"worst case {report.best_objective:.4g}, β = ({beta})"


def _spec(model: Any, args: argparse.Namespace, given: dict[str, Any]) -> Any:
    """The job spec from --spec FILE, the base request from --preset/--request/--set, and
    the command's own options (those given)."""
    data = _read_json(Path(args.spec)) if args.spec else {}
    if args.preset or args.request or args.set or "base" not in data:
        data["base"] = _build_request(args).model_dump()
    data.update({key: value for key, value in given.items() if value is not None})
    try:
        return model.model_validate(data)
    except ValidationError as error:
        raise UsageError(_one_line(error)) from None


def _run(
    spec: Any, args: argparse.Namespace, label: str, note: Callable[[Any], str] | None = None
) -> Any:
    """Prepare and execute a job spec on the chosen executor, with a progress bar; ``note``
    turns a job's progress report (when it gives one) into words beside the bar."""
    try:
        work = spec.prepare(get_settings())
    except ValidationError as error:
        raise UsageError(_one_line(error)) from None
    executor = open_executor(args.dask or get_settings().dask_scheduler, args.workers)
    started = time.perf_counter()
    done = 0

    try:
        with progress_bar(work.total, label) as advance:

            def counted(runs: int) -> None:
                nonlocal done
                done += runs
                advance(runs)

            extra = {"on_progress": lambda report: advance(0, note(report))} if note else {}
            result = work.execute(executor, counted, **extra)
    finally:
        executor.close()
    print(f"{done} runs in {time.perf_counter() - started:.2f} s")
    return result


def _axis(values: list[str]) -> dict[str, Any]:
    path, *numbers = values
    try:
        start, stop, steps = float(numbers[0]), float(numbers[1]), int(numbers[2])
    except ValueError:
        raise UsageError(f"--axis {' '.join(values)}: expected PATH FROM TO STEPS") from None
    return {"path": path, "from": start, "to": stop, "steps": steps}


def _vary(text: str) -> tuple[str, dict[str, Any]]:
    """PATH=uniform:LOW:HIGH[:relative], PATH=normal:MEAN:STD[:relative] or PATH={json}."""
    path, sep, value = text.partition("=")
    parsed = parse_value(value)
    if isinstance(parsed, dict) and sep:
        return path, parsed
    dist, *rest = value.split(":")
    relative = rest[-1:] == ["relative"]
    numbers = rest[:-1] if relative else rest
    try:
        a, b = (float(number) for number in numbers)
    except ValueError:
        raise UsageError(
            f"--vary {text!r}: expected PATH=uniform:LOW:HIGH or PATH=normal:MEAN:STD, "
            "optionally followed by :relative"
        ) from None
    names = ("low", "high") if dist == "uniform" else ("mean", "std")
    return path, {"dist": dist, names[0]: a, names[1]: b, "relative": relative}


def _json(result: Any) -> Callable[[], str]:
    return lambda: result.model_dump_json(by_alias=True)


def _write_text(path: Path, writers: dict[str, Callable[[], str]]) -> None:
    if path.suffix not in writers:
        raise UsageError(f"--out {path}: the file name must end in {' or '.join(writers)}")
    try:
        path.write_text(writers[path.suffix]())
    except OSError as error:
        raise UsageError(f"--out {path}: {error}") from None
    print(f"wrote {path}")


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
    try:
        return path.strip(), parse_value(value)  # a bare word such as lqr stays a string
    except ValueError as error:
        raise UsageError(f"--set {path.strip()}: {error}") from None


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
    shown, more = capped(error.errors())
    for item in shown:
        where = ".".join(str(part) for part in item["loc"]) or "request"
        parts.append(f"{where}: {item['msg']}")
    if more:
        parts.append(more_errors_message(more))
    return "; ".join(parts)


def _summary(result: SimulationResult) -> str:
    m = result.metrics
    units = system_of(result.request).UNITS
    force = units["force"]
    settling = "never" if m.settling_time is None else f"{m.settling_time:.3f} s"
    lines = [
        f"status: {result.status}" + (f" ({result.reason})" if result.reason else ""),
        f"t_end: {result.t_end:.3f} s",
        f"settling_time: {settling} (tolerance {m.settling_tolerance:g})",
        f"peak_force: {m.peak_force:.4g} {force}",
        f"control_energy: {m.control_energy:.4g} {units['energy']}",
        f"iae_x: {m.iae_x:.4g} {units['iae_x']}",
        f"iae_theta: {m.iae_theta:.4g} rad s",
        f"max_cart_excursion: {m.max_cart_excursion:.4g} {units['excursion']}",
        f"final_g_hat: {m.final_g_hat:.4g} {force}",
        f"saturation: {100 * m.saturation:.3g} % of the control periods at the actuator limit",
        f"chatter: {_steady(m.chatter, lambda c: f'{c:.4g} {force} RMS of u_k - u_(k-1)')}",
        "steady_rms: "
        + _steady(
            m.steady_rms,
            lambda r: units["steady_x"].format(r.x) + f", theta {r.theta:.3g} rad",
        ),
        "error_decades: last above "
        + ", ".join(
            f"{d.level:.0e}: " + ("not settled" if d.time is None else f"{d.time:.3f} s")
            for d in m.error_decades
        ),
        *_swing_lines(m),
    ]
    return "\n".join(lines)


def _swing_lines(m: Metrics) -> list[str]:
    """A swing-up's lines of the summary: when it was caught, how often, how often lost."""
    if m.catches is None:
        return []
    first = "never caught" if m.swing_up_time is None else f"{m.swing_up_time:.3f} s"
    last = "" if m.last_catch_time is None else f", the last at {m.last_catch_time:.3f} s"
    return [f"swing_up_time: {first}", f"catches: {m.catches}{last}, losses: {m.losses}"]


def _steady(value: Any, text: Callable[[Any], str]) -> str:
    """A metric of the duration's last quarter, or why there is none."""
    if value is None:
        return "none (the run ended before the last quarter of its duration)"
    return text(value) + " over the last quarter"


def _output_path(name: str) -> Path:
    path = Path(name)
    if path.suffix not in OUTPUT_FORMATS:
        raise UsageError(f"--out {path}: the file name must end in .json or .csv")
    if not path.parent.is_dir():
        raise UsageError(f"--out {path}: the folder {path.parent} does not exist")
    return path


def _write(result: SimulationResult, path: Path) -> None:
    text = result_to_csv(result) if path.suffix == ".csv" else result.model_dump_json()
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
    sim.add_argument(
        "--check",
        nargs="?",
        action="append",
        const=CONVERGED,
        default=[],
        metavar="METRIC<VALUE",
        help=f"exit with {CHECK_FAILED} unless the goals hold (for scripts and grading): alone, "
        "that the run converged and met the preset's goals; with a threshold such as "
        "settling_time<5, peak_force<=17 or steady_rms.theta<0.002 (operators < <= > >= ==), "
        "that it holds too (repeatable; quote it in the shell)",
    )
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
    serve.add_argument("--dask", metavar="ADDRESS", help="run jobs on this Dask scheduler")
    serve.set_defaults(command=_serve)

    room = commands.add_parser(
        "classroom",
        help="play a class against a server before the lesson, and report",
        description="Play a class at once against a server, each member from an address of "
        "its own on loopback: tabs of the 3D page pressing Run, REST users simulating, a bad "
        "student's attacks, a health probe; then print the tabs' pose rates, health latency, "
        "the users' answers, each attack's outcome, and the server's memory and CPU.",
    )
    room.add_argument("--tabs", type=int, default=50, help="tabs of the 3D page (default 50)")
    room.add_argument("--users", type=int, default=10, help="REST users (default 10)")
    room.add_argument(
        "--seconds", type=float, default=30.0, help="how long to measure (default 30)"
    )
    room.add_argument("--url", help="a running server (default: start one on a free port)")
    room.add_argument("--pid", type=int, help="with --url: the server's process id")
    room.set_defaults(command=_classroom)

    roa = commands.add_parser("map", help="map where the controller works over two fields")
    _job_options(roa)
    roa.add_argument(
        "--axis",
        nargs=4,
        action="append",
        default=[],
        metavar=("PATH", "FROM", "TO", "STEPS"),
        help="an axis (give two; default initial_state.x -3 3 41, initial_state.theta -1.4 1.4 41)",
    )
    roa.add_argument(
        "--full-runs",
        action="store_true",
        help="run every cell to its end (by default a run ends once it has settled for good)",
    )
    roa.add_argument("--out", metavar="FILE", help="write the cells to FILE.csv or FILE.json")
    roa.set_defaults(command=_map)

    mc = commands.add_parser("montecarlo", help="success rate under uncertain fields")
    _job_options(mc)
    mc.add_argument("--samples", type=int, help="number of runs (default 1000)")
    mc.add_argument("--seed", type=int, help="seed of the draws (default 0)")
    mc.add_argument("--bins", type=int, help="bars of each histogram (default 20)")
    mc.add_argument(
        "--vary",
        action="append",
        default=[],
        metavar="PATH=DIST",
        help="a field's distribution: uniform:LOW:HIGH or normal:MEAN:STD, with :relative for "
        "base × (1 + draw), e.g. plant.cart_mass=uniform:-0.2:0.2:relative (repeatable)",
    )
    mc.add_argument("--out", metavar="FILE", help="write the result to FILE.json")
    mc.set_defaults(command=_montecarlo)

    tuner = commands.add_parser("tune", help="search for gains whose worst case is best")
    _job_options(tuner)
    tuner.add_argument("--budget", type=int, help="runs the search may spend (default 3000)")
    tuner.add_argument("--seed", type=int, help="seed of the search (default 0)")
    tuner.add_argument(
        "--objective",
        choices=("settling_time", "itae", "control_energy"),
        help="minimised worst case (default settling_time)",
    )
    tuner.add_argument("--tune-ell", action="store_true", help="search ℓ too")
    tuner.add_argument("--tune-gamma", action="store_true", help="search γ too")
    tuner.add_argument(
        "--peak-force-limit",
        type=float,
        metavar="N",
        help="feasible: peak |u| ≤ N newtons (default: the rig actuator's force at its limit, "
        "a DC motor's stall force; 300 without one)",
    )
    tuner.add_argument(
        "--excursion-limit",
        type=float,
        metavar="M",
        help="feasible: max |x| ≤ M metres (default: the rig track's half-length; 10 without one)",
    )
    tuner.add_argument(
        "--max-saturation",
        type=float,
        metavar="SHARE",
        help="feasible: the actuator at its limit in at most this share of the control periods "
        "(default 0.2); a case that trips the rig is never feasible",
    )
    tuner.add_argument("--out", metavar="FILE", help="write the result to FILE.json")
    tuner.set_defaults(command=_tune)

    sweep = commands.add_parser("sweep", help="sweep one field and print the metrics per point")
    _job_options(sweep)
    sweep.add_argument(
        "--axis",
        nargs=4,
        metavar=("PATH", "FROM", "TO", "STEPS"),
        help="the swept field (or mismatch: ±fraction on M, m, l, the worst of 8 corners)",
    )
    sweep.add_argument("--scale", choices=("linear", "log"), help="spacing of the points")
    sweep.add_argument(
        "--series",
        action="append",
        default=[],
        metavar="NAME=JSON",
        help='a named variant of the base swept too, e.g. \'LQR={"controller": {"kind": '
        '"lqr"}}\' (repeatable)',
    )
    sweep.add_argument("--out", metavar="FILE", help="write the points to FILE.csv or FILE.json")
    sweep.set_defaults(command=_sweep)

    study = commands.add_parser("study", help="run a named study (see: cartpole-ftc studies)")
    study.add_argument("name", choices=sorted(STUDIES), help="the study")
    study.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="change the study's base, e.g. controller.gamma=1 (repeatable; VALUE is JSON)",
    )
    study.add_argument("--workers", type=int, default=get_settings().workers, help="threads")
    study.add_argument("--dask", metavar="ADDRESS", help="run on this Dask scheduler")
    study.add_argument("--out", metavar="FILE", help="write the points to FILE.csv or FILE.json")
    study.set_defaults(command=_study)

    listing = commands.add_parser("studies", help="list the named studies")
    listing.set_defaults(command=_studies)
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


def _job_options(command: argparse.ArgumentParser) -> None:
    """The request options, and where a job's spec and runs come from."""
    _request_options(command)
    command.add_argument("--spec", metavar="FILE", help="start from a JSON job spec file")
    command.add_argument("--workers", type=int, default=get_settings().workers, help="threads")
    command.add_argument("--dask", metavar="ADDRESS", help="run on this Dask scheduler")


if __name__ == "__main__":
    sys.exit(main())

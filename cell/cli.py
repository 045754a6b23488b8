"""The `workcell` command line: run, sweep, compare, check, schema, sequence, replay, robot
demo|precision|calibrate|workvolume.

Every `CellError` becomes one line on stderr and exit code 2; no traceback reaches the user for
bad input.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from cell.batch_console import Progress as _Progress
from cell.batch_console import terminate_as_interrupt
from cell.errors import CellError

EXIT_BAD_INPUT = 2


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="workcell",
        description="Simulate an industrial robot work cell in MuJoCo and report its cycle time.")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = sub.add_parser("run", help="run a scenario headless and print the cycle-time report")
    run.add_argument("scenario", nargs="?", help="scenario file or name (default: robot_centred)")
    run.add_argument("--parts", type=int, help="stop after N finished parts")
    run.add_argument("--duration", type=float, metavar="S", help="stop after S simulated seconds")
    run.add_argument("--seed", type=int, help="random seed (arrivals, events)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="a scenario key and its value, e.g. transfer.speed_mps=0.08 (TOML "
                          "value; repeat for more keys; machines.1.KEY for [[machines]])")
    run.add_argument("--json", metavar="PATH|-", help="write the report as JSON ('-' for stdout)")
    run.add_argument("--rrd", metavar="PATH", help="write a Rerun recording of the run")
    run.add_argument("--rrd-rate", type=float, default=30.0, metavar="HZ",
                     help="frames per simulated second in the recording (default 30)")
    run.add_argument("--timeline", metavar="PNG", help="draw the cell's Gantt timeline to a PNG")
    run.add_argument("--quiet", action="store_true", help="no progress bar")

    sw = sub.add_parser("sweep", help="run a scenario over a grid of values and seeds, in "
                        "parallel", description="Run a scenario over every combination of the "
                        "--set values and the seeds, in worker processes; print a table, "
                        "optionally write JSON and a picture.")
    sw.add_argument("scenario", nargs="?", help="scenario file or name (default: the sweep "
                    "file's, else robot_centred)")
    sw.add_argument("--file", metavar="TOML", help="a sweep file: a base scenario and a [grid] "
                    "of values or [[points]] (see examples/sweep_machining.toml)")
    sw.add_argument("--set", action="append", default=[], metavar="KEY=V1,V2",
                    help="a scenario key and its values, e.g. machine.machining_time_s=4,6,8 "
                         "(TOML values; repeat for more keys; machines.1.KEY for [[machines]])")
    sw.add_argument("--seeds", metavar="LIST", help="seeds, e.g. 1,2,3 or 1-4 (default: the "
                    "scenario's run.seed)")
    sw.add_argument("--parts", type=int, help="stop each run after N finished parts")
    sw.add_argument("--duration", type=float, metavar="S", help="stop each run after S simulated seconds")
    sw.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="worker processes (default: one per CPU)")
    sw.add_argument("--json", metavar="PATH|-", help="write the results as JSON ('-' for stdout)")
    sw.add_argument("--png", metavar="PATH", help="draw cycle time and throughput to a PNG")
    sw.add_argument("--csv", metavar="PATH|-", help="write the results as CSV, a row per point")
    sw.add_argument("--journal", metavar="PATH", help="append each point to PATH (JSON lines) "
                    "as it finishes; the same command run again with the same PATH resumes, "
                    "running only the points missing from it. Failed points are in it too and "
                    "are not run again: fix the grid and start a new journal for them")
    _backend_flags(sw)
    sw.add_argument("--quiet", action="store_true", help="no progress bar")

    cmp = sub.add_parser("compare", help="run several scenarios and set their figures side by "
                         "side", description="Run each scenario (in parallel workers) and print "
                         "one table side by side: throughput, cycle time, utilization, waits, "
                         "losses, floor area, parts per robot-hour and per square metre.")
    cmp.add_argument("scenarios", nargs="+", metavar="SCENARIO", help="scenario files or names")
    cmp.add_argument("--parts", type=int, help="stop each run after N finished parts")
    cmp.add_argument("--duration", type=float, metavar="S",
                     help="stop each run after S simulated seconds")
    cmp.add_argument("--seed", type=int, help="random seed of every run (default: each "
                     "scenario's run.seed)")
    cmp.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="a scenario key and one value, set in every scenario (repeat for more)")
    cmp.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                     help="worker processes (default: one per CPU)")
    cmp.add_argument("--json", metavar="PATH|-", help="write a list, one entry per scenario "
                     "(its report and its `compare` columns), as JSON ('-' for stdout)")
    cmp.add_argument("--csv", metavar="PATH|-", help="write the comparison's columns as CSV")
    cmp.add_argument("--png", metavar="PATH", help="draw throughput and utilization bars and "
                     "each layout's steady cycle to a PNG")
    _backend_flags(cmp)
    cmp.add_argument("--quiet", action="store_true", help="no progress bar")

    chk = sub.add_parser("check", help="validate a scenario (keys, types, ranges, reach)")
    chk.add_argument("scenario", nargs="?")

    sub.add_parser("schema", help="print the JSON Schema of the report (`run --json`)")

    seq = sub.add_parser("sequence", help="print the cell controller's state table")
    seq.add_argument("scenario", nargs="?")

    rep = sub.add_parser("replay", help="open a Rerun recording in the viewer")
    rep.add_argument("path")
    rep.add_argument("--web", action="store_true", help="serve the web viewer on 127.0.0.1")
    rep.add_argument("--port", type=int, default=9090, help="web viewer port (default 9090)")
    rep.add_argument("--grpc-port", type=int, default=9876,
                     help="port of the viewer's gRPC proxy (default 9876)")

    robot = sub.add_parser("robot", help="the robot alone")
    robot_sub = robot.add_subparsers(dest="robot_command", required=True, metavar="ROBOT_COMMAND")
    demo = robot_sub.add_parser("demo", help="move arm6 through a taught program and print it")
    demo.add_argument("--motion", choices=("slew", "joint", "linear"), default="joint")
    prec = robot_sub.add_parser("precision", help="control and spatial resolution of arm6, and "
                                "its ISO 9283 pose accuracy AP and repeatability RP")
    prec.add_argument("--seed", type=int, default=1, help="seed of the servo's noise (default 1)")
    prec.add_argument("--cycles", type=int, default=30, help="cycles of the pose test (default 30)")
    prec.add_argument("--json", metavar="PATH|-", help="write the figures as JSON ('-' for stdout)")
    cal = robot_sub.add_parser("calibrate", help="identify arm6's DH errors from tracker "
                               "measurements; AP before and after")
    cal.add_argument("--seed", type=int, default=1, help="seed of configurations and noise (default 1)")
    cal.add_argument("--poses", type=int, default=50, metavar="L",
                     help="measured configurations (default 50)")
    cal.add_argument("--noise-mm", type=float, default=0.02, metavar="S",
                     help="tracker noise per axis, mm (default 0.02)")
    cal.add_argument("--json", metavar="PATH|-", help="write the figures as JSON ('-' for stdout)")
    wv = robot_sub.add_parser("workvolume", help="a robot configuration's work volume and reach")
    wv.add_argument("--kind", choices=("arm6", "polar", "cylindrical", "cartesian"),
                    help="the configuration (default: all four)")
    wv.add_argument("--png", metavar="PATH", help="draw the side and top views of the envelope")
    wv.add_argument("--rrd", metavar="PATH", help="write the envelope as a Rerun recording")
    return p


def _backend_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--backend", default="local", metavar="local|ray",
                   help="where the runs execute: local worker processes (default) or Ray "
                        "(pip install -e '.[ray]')")
    p.add_argument("--address", metavar="ADDR", help="with --backend ray: join the Ray cluster "
                   "at ADDR (e.g. 10.0.0.5:6379); default: start a local Ray of --workers CPUs")


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return _dispatch(args)
    except CellError as exc:
        print(f"workcell: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("workcell: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:   # e.g. `workcell sequence | head`: the reader left, nothing to say
        sys.stderr.close()
        return 0


def _dispatch(args: argparse.Namespace) -> int:
    if args.command == "run":
        return _run(args)
    if args.command == "sweep":
        return _sweep(args)
    if args.command == "compare":
        return _compare(args)
    if args.command == "check":
        from cell.check import check_scenario
        print(check_scenario(args.scenario))
        return 0
    if args.command == "schema":
        from cell.report.schema import schema_text
        print(schema_text(), end="")
        return 0
    if args.command == "sequence":
        from cell.sequence import describe_sequence
        print(describe_sequence(args.scenario))
        return 0
    if args.command == "replay":
        from cell.recording.replay import replay
        replay(Path(args.path), web=args.web, port=args.port, grpc_port=args.grpc_port)
        return 0
    if args.command == "robot" and args.robot_command == "workvolume":
        from cell.workvolume import robot_workvolume
        print(robot_workvolume(args.kind, args.png, args.rrd))
        return 0
    if args.command == "robot":
        return _robot(args)
    raise AssertionError(args.command)


def _robot(args: argparse.Namespace) -> int:
    if args.robot_command == "precision":
        from cell.precision.precision_report import format_precision, precision_report
        report = precision_report(seed=args.seed, cycles=args.cycles)
        _print_report(report, format_precision(report), args.json)
        return 0
    if args.robot_command == "calibrate":
        from cell.precision.calibration_report import calibration_report, format_calibration
        report = calibration_report(seed=args.seed, poses=args.poses, noise_mm=args.noise_mm)
        _print_report(report, format_calibration(report), args.json)
        return 0
    from cell.demo import robot_demo
    print(robot_demo(args.motion))
    return 0


def _print_report(report: dict, text: str, json_path: str | None) -> None:
    """The text to stdout, or the JSON to stdout with '-'; also the JSON to a file when given."""
    if json_path == "-":
        json.dump(report, sys.stdout, indent=2)
        print()
        return
    print(text)
    if json_path:
        try:
            Path(json_path).write_text(json.dumps(report, indent=2))
        except OSError as exc:
            raise CellError(f"{json_path}: cannot write the JSON report: {exc.strerror}") from None


def _check_run_values(parts: int | None, duration: float | None, seed: int | None) -> None:
    """--parts, --duration and --seed within the ranges of the scenario keys they override."""
    import dataclasses

    from cell.errors import ScenarioError
    from cell.scenario.schema import RunSpec
    meta = {f.name: f.metadata for f in dataclasses.fields(RunSpec)}
    for flag, key, value in (("--parts", "parts", parts), ("--duration", "duration_s", duration),
                             ("--seed", "seed", seed)):
        lo, hi = meta[key]["lo"], meta[key]["hi"]
        if value is not None and not lo <= value <= hi:
            raise ScenarioError(f"{flag}: expected a value in [{lo}, {hi}] (it overrides run.{key}), "
                                f"got {value}")


def _check_run_flags(args: argparse.Namespace) -> None:
    """`workcell run`'s flags: the run values and --rrd-rate."""
    from cell.errors import ScenarioError
    _check_run_values(args.parts, args.duration, args.seed)
    if not 1.0 <= args.rrd_rate <= 1000.0:
        raise ScenarioError(f"--rrd-rate: expected frames per second in [1, 1000], got {args.rrd_rate}")


def _run(args: argparse.Namespace) -> int:
    from cell.compare import parse_overrides
    from cell.report import format_report
    from cell.runner import run_scenario
    _check_run_flags(args)
    report = run_scenario(args.scenario, parts=args.parts, duration_s=args.duration,
                          seed=args.seed, rrd=args.rrd, rrd_rate_hz=args.rrd_rate,
                          progress=not args.quiet and sys.stderr.isatty(),
                          overrides=parse_overrides(args.set))
    if args.json == "-":
        json.dump(report, sys.stdout, indent=2)
        print()
    else:
        print(format_report(report))
        if args.json:
            try:
                Path(args.json).write_text(json.dumps(report, indent=2))
            except OSError as exc:
                raise CellError(f"{args.json}: cannot write the JSON report: {exc.strerror}") from None
    if args.timeline:
        from cell.timeline import draw_timeline
        draw_timeline(report, Path(args.timeline))
    return 0


def _check_journal_path(args: argparse.Namespace) -> None:
    """--journal names a file of its own, not one of the outputs (which would overwrite it)."""
    if not args.journal:
        return
    for flag, out in (("--json", args.json), ("--csv", args.csv), ("--png", args.png),
                      ("--file", args.file)):
        if out and out != "-" and os.path.abspath(out) == os.path.abspath(args.journal):
            raise CellError(f"--journal {args.journal}: the same file as {flag}; expected a "
                            "file of its own (e.g. sweep.jsonl)")


def _sweep(args: argparse.Namespace) -> int:
    from cell import sweep
    from cell.backend import WorkerLost, check_backend
    from cell.csv_table import write_csv
    from cell.scenario import load
    from cell.sweep_file import SweepFile, read_sweep_file
    _check_run_values(args.parts, args.duration, None)
    check_backend(args.backend, args.address)
    _check_journal_path(args)
    sf = (read_sweep_file(args.file, args.scenario) if args.file
          else SweepFile(scenario=args.scenario))
    parts = args.parts if args.parts is not None else sf.parts
    duration = args.duration if args.duration is not None else sf.duration_s
    sets = sf.grid + [sweep.parse_set(a) for a in args.set]
    seeds = (sweep.parse_seeds(args.seeds) if args.seeds else
             sf.seeds or [load(sf.scenario).run.seed])
    with _Progress("sweep", args.quiet) as bar:
        def resumed(done: int, total: int) -> None:
            bar.resume(done, total)
            print(f"resumed {done} of {total} points from {args.journal}", file=sys.stderr)
        try:
            with terminate_as_interrupt():
                result = sweep.sweep(sf.scenario, sets, seeds, parts=parts,
                                     duration_s=duration, workers=args.workers,
                                     on_point=bar.done, points=sf.points, backend=args.backend,
                                     address=args.address, file=args.file,
                                     journal=args.journal, on_resume=resumed)
        except KeyboardInterrupt:
            if args.journal:
                print(f"workcell: interrupted; the finished points are in {args.journal}: "
                      "run the same command again to resume", file=sys.stderr)
                return 130
            raise
        except WorkerLost as exc:
            if args.journal:
                raise WorkerLost(f"{exc}; the finished points are in {args.journal}: run the "
                                 "same command again to resume") from None
            raise
    if args.json == "-":
        sweep.write_json(result, "-")
    else:
        print(sweep.format_table(result), end="")
        if args.json:
            sweep.write_json(result, args.json)
    if args.csv:
        write_csv(sweep.csv_rows(result), args.csv)
    if args.png:
        sweep.picture(result, Path(args.png))
    failed = sweep.failed_lines(result)
    for line in failed:
        print(f"workcell: {line}", file=sys.stderr)
    return EXIT_BAD_INPUT if failed else 0


def _compare(args: argparse.Namespace) -> int:
    import time

    from cell import compare
    from cell.csv_table import write_csv
    _check_run_values(args.parts, args.duration, args.seed)
    overrides = compare.parse_overrides(args.set)
    w0 = time.perf_counter()
    with _Progress("compare", args.quiet) as bar:
        entries = compare.compare(args.scenarios, parts=args.parts, duration_s=args.duration,
                                  seed=args.seed, overrides=overrides, workers=args.workers,
                                  backend=args.backend, address=args.address, on_case=bar.done)
    if args.json == "-":
        json.dump(entries, sys.stdout, indent=2)
        print()
    else:
        print(compare.format_table(entries, time.perf_counter() - w0), end="")
        if args.json:
            try:
                Path(args.json).write_text(json.dumps(entries, indent=2) + "\n")
            except OSError as exc:
                raise CellError(f"{args.json}: cannot write the JSON: {exc.strerror}") from None
    if args.csv:
        write_csv([{"scenario": e["scenario"], **e["compare"]} for e in entries], args.csv)
    if args.png:
        from cell.compare_picture import draw_comparison
        draw_comparison(entries, args.png)
    return 0

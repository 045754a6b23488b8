"""Parameter sweeps: one scenario run over a grid of values and seeds, in worker processes.

    workcell sweep robot_centred --set machine.machining_time_s=4,6,8 --seeds 1-3 --workers 2

Each `--set KEY=V1,V2,...` is one axis of the grid (values are TOML: numbers, true/false,
"strings" or bare words, [lists]); `--seeds` is another. A sweep file (cell.sweep_file) gives
a grid or a list of points as well. Every point is the scenario with those keys replaced
(checked like the file itself before anything runs: a bad key or value is one line naming it)
run headless to its report, by `--workers` local processes or on Ray (cell.backend). Points
come back in grid order whatever the workers' order, so the same sweep gives the same results
on either backend; each point's report is the one `workcell run` gives for that scenario and
seed. A point that fails when it runs (a CellError, e.g. a station its values put out of reach)
is a row with its `error` and no figures, and the others run. With a journal
(cell.sweep_journal) every finished point is on disk as it finishes and a sweep run again with
the same journal runs only the points missing from it.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import os
import time
import tomllib
from pathlib import Path
from typing import Any, Callable

from cell import __version__
from cell import backend as backends
from cell import sweep_journal
from cell.errors import CellError, ScenarioError
from cell.scenario import load, resolve_path
from cell.scenario.schema import RunSpec

# Figures of each point's report kept in the sweep's table and JSON (the report's own keys).
FIGURES = ("parts_released", "parts_completed", "parts_in_process", "parts_waiting",
           "parts_scrapped", "parts_missed", "cycle_time_s", "analytic_cycle_time_s",
           "throughput_per_hour", "first_part_s", "lead_time_s", "sim_time_s", "wall_time_s",
           "realtime_factor")
# The keys of every row, as a journal's lines must hold them too ("error": None for a run).
ROW_KEYS = ("index", "set", "seed", "robot", *FIGURES, "utilization", "interlock_waits_s",
            "scrapped", "error")


@dataclasses.dataclass(frozen=True)
class Point:
    """One run of the sweep: the values set, the seed, the run's length."""
    index: int
    values: tuple[tuple[str, Any], ...]
    seed: int

    def label(self) -> str:
        return _label(dict(self.values))


def _label(values: dict[str, Any]) -> str:
    return ", ".join(f"{k}={_text(v)}" for k, v in values.items()) or "as in the file"


def parse_set(arg: str) -> tuple[str, list[Any]]:
    """`KEY=V1,V2,...` as (key, values); values are TOML values, or bare words as strings."""
    key, sep, rhs = arg.partition("=")
    key = key.strip()
    if not sep or not key or not rhs.strip():
        raise ScenarioError(f"--set {arg}: expected KEY=VALUE[,VALUE...], e.g. "
                            "machine.machining_time_s=4,6,8")
    try:
        values = tomllib.loads(f"v = [{rhs}]")["v"]
    except tomllib.TOMLDecodeError:
        values = [_value(item.strip(), arg) for item in rhs.split(",")]
    if not values:
        raise ScenarioError(f"--set {arg}: expected at least one value after '='")
    return key, values


def _value(text: str, arg: str) -> Any:
    if not text:
        raise ScenarioError(f"--set {arg}: expected a value between the commas")
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text   # a bare word: a string (gripper.kind=double)


def parse_seeds(text: str) -> list[int]:
    """`1,2,5` or `1-4` (or both, `1-3,7`): the seeds, in the order given."""
    seeds: list[int] = []
    meta = {f.name: f.metadata for f in dataclasses.fields(RunSpec)}["seed"]
    for item in text.split(","):
        a, dash, b = item.strip().partition("-")
        try:
            first, last = int(a), int(b) if dash else int(a)
        except ValueError:
            raise ScenarioError(f"--seeds {text}: expected seeds such as 1,2,3 or 1-4, "
                                f"got '{item.strip()}'") from None
        if last < first:
            raise ScenarioError(f"--seeds {text}: expected a range low-high, got '{item.strip()}'")
        for s in range(first, last + 1):
            if not meta["lo"] <= s <= meta["hi"]:
                raise ScenarioError(f"--seeds {text}: expected seeds in [{meta['lo']}, "
                                    f"{meta['hi']}] (each overrides run.seed), got {s}")
            seeds.append(s)
    if len(set(seeds)) != len(seeds):
        raise ScenarioError(f"--seeds {text}: expected each seed once")
    return seeds


def grid(sets: list[tuple[str, list[Any]]], seeds: list[int],
         base: list[dict[str, Any]] | None = None) -> list[Point]:
    """Every combination of the values, each with every seed: the first key varies slowest.

    `base` (a sweep file's points) are crossed with the grid, each base point slower than it.
    """
    keys = [k for k, _ in sets]
    if len(set(keys)) != len(keys):
        twice = sorted({k for k in keys if keys.count(k) > 1})
        raise ScenarioError(f"--set {twice[0]}: expected each key once (give all its values "
                            "in one --set, comma-separated)")
    for b in base or ():
        for k in keys:
            if k in b:
                raise ScenarioError(f"--set {k}: the sweep file sets this key too; expected "
                                    "it in one of them")
    points = []
    for b in base or [{}]:
        for combo in itertools.product(*(v for _, v in sets)):
            for seed in seeds:
                points.append(Point(len(points), (*b.items(), *zip(keys, combo)), seed))
    return points


def point_keys(points: list[Point]) -> list[str]:
    """The keys the points set, in the order they first appear."""
    return list(dict.fromkeys(k for p in points for k, _ in p.values))


def check_points(scenario: str | None, points: list[Point]) -> None:
    """Load every point's scenario once, so a bad key or value stops the sweep before it runs."""
    seen = set()
    for p in points:
        if _key(p.values) in seen:
            continue
        seen.add(_key(p.values))
        load(scenario, dict(p.values))


def _key(values: Any) -> str:
    """A hashable key of a point's values (they may hold lists, e.g. a position)."""
    return json.dumps(list(values.items()) if isinstance(values, dict) else list(values))


def run_point(scenario: str | None, point: Point, parts: int | None,
              duration_s: float | None) -> dict[str, Any]:
    """Run one point to its report; the sweep's row (its figures, utilization and waits)."""
    from cell.runner import build_cell, run_cell, scenario_with
    sc = scenario_with(load(scenario, dict(point.values)), parts, duration_s, point.seed)
    cell = build_cell(sc)
    report = run_cell(cell, sc.run.parts, sc.run.duration_s)
    row: dict[str, Any] = {"index": point.index, "set": dict(point.values), "seed": point.seed,
                           "robot": sc.robot.name}
    row.update({k: report.get(k) for k in FIGURES})
    row["utilization"] = report["utilization"]
    row["interlock_waits_s"] = report["interlock_waits_s"]
    row["scrapped"] = report["scrapped"]
    row["error"] = None
    return row


def failed_row(scenario: str | None, point: Point, error: str) -> dict[str, Any]:
    """The row of a point whose run failed: its values, seed and error; no figures (None)."""
    try:
        robot = load(scenario, dict(point.values)).robot.name
    except CellError:
        robot = None
    row = dict.fromkeys(ROW_KEYS)
    row.update({"index": point.index, "set": dict(point.values), "seed": point.seed,
                "robot": robot, "error": error.replace("\n", " ")})
    return row


def _task(args: tuple[str | None, Point, int | None, float | None]) -> dict[str, Any]:
    try:
        return run_point(*args)
    except CellError as exc:   # e.g. a station out of reach: this point fails, the others run
        return failed_row(args[0], args[1], str(exc))


def sweep(scenario: str | None, sets: list[tuple[str, list[Any]]], seeds: list[int], *,
          parts: int | None = None, duration_s: float | None = None, workers: int = 1,
          on_point: Callable[[int, int], None] | None = None,
          points: list[dict[str, Any]] | None = None, backend: str = "local",
          address: str | None = None, file: str | None = None,
          journal: str | Path | None = None,
          on_resume: Callable[[int, int], None] | None = None) -> dict[str, Any]:
    """Run the grid of `points` x `sets` x `seeds` on `backend` (`workers` local processes, or
    Ray: cell.backend); rows in grid order. `file` is the sweep file the grid came from.

    `journal`: a path where each finished point is appended (cell.sweep_journal); the points
    already in it are not run again (`on_resume(resumed, total)` is told how many), and
    `on_point(done, total)` counts them as done.
    """
    if workers < 1:
        raise ScenarioError(f"--workers: expected 1 or more worker processes, got {workers}")
    backends.check_backend(backend, address)
    grid_points = grid(sets, seeds, points)
    check_points(scenario, grid_points)
    name = load(scenario).name
    head = None if journal is None else sweep_journal.header(
        version=__version__, scenario=name, scenario_file=resolve_path(scenario), grid=sets,
        points=points or [], seeds=seeds, parts=parts, duration_s=duration_s, file=file)
    expected = [(json.loads(json.dumps(dict(p.values))), p.seed) for p in grid_points]
    w0 = time.perf_counter()
    with sweep_journal.open_journal(journal, head, expected, ROW_KEYS) as jr:
        rows = dict(jr.rows)
        total = len(grid_points)
        if rows and on_resume is not None:
            on_resume(len(rows), total)
        if rows and on_point is not None:
            on_point(len(rows), total)
        tasks = [(scenario, p, parts, duration_s) for p in grid_points if p.index not in rows]
        for row in backends.run_tasks(_task, tasks, workers, backend=backend, address=address):
            rows[row["index"]] = jr.append(row)
            if on_point is not None:
                on_point(len(rows), total)
    return {"scenario": name, "keys": point_keys(grid_points), "seeds": seeds,
            "workers": workers, "wall_time_s": time.perf_counter() - w0,
            "points": [rows[i] for i in sorted(rows)], "file": file}


def failed_lines(result: dict[str, Any]) -> list[str]:
    """One line per point that failed, naming it and its error."""
    return [f"sweep point {r['index']} ({_label(r['set'])}, seed {r['seed']}): {r['error']}"
            for r in result["points"] if r.get("error")]


def summary_rows(result: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per combination of values: the mean (and range) over the seeds of each figure."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for row in result["points"]:
        groups.setdefault(_key(row["set"]), []).append(row)
    out = []
    for rows in groups.values():
        agg: dict[str, Any] = {"set": dict(rows[0]["set"]), "seeds": [r["seed"] for r in rows]}
        for k in ("cycle_time_s", "throughput_per_hour", "parts_completed",
                  "analytic_cycle_time_s"):
            xs = [x for x in (_figure(r, k) for r in rows) if x is not None]
            agg[k] = sum(xs) / len(xs) if xs else None
            agg[f"{k}_range"] = (min(xs), max(xs)) if xs else None
        out.append(agg)
    return out


def format_table(result: dict[str, Any]) -> str:
    """The sweep as a text table: one row per point (a failed one with its reason)."""
    from rich.console import Console
    from rich.table import Table
    failed = any(r.get("error") for r in result["points"])
    t = Table(title=f"sweep of {result['scenario']}: {len(result['points'])} runs, "
                    f"{result['workers']} worker(s), {result['wall_time_s']:.1f} s")
    for col in (*result["keys"], "seed", "finished", "released", "scrapped", "cycle s",
                "analytic s", "parts/h", "robot busy"):
        t.add_column(col, justify="right")
    if failed:
        t.add_column("failed", justify="left", ratio=1)
    for r in result["points"]:
        cells = [_text(r["set"][k]) if k in r["set"] else "-" for k in result["keys"]]
        cells.append(str(r["seed"]))
        if r.get("error"):
            t.add_row(*cells, "failed", *("-" * 6), r["error"])
            continue
        robot = _robot_busy(r)
        t.add_row(*cells,
                  str(r["parts_completed"]), str(r["parts_released"]), str(r["parts_scrapped"]),
                  _num(_figure(r, "cycle_time_s"), 2), _num(r["analytic_cycle_time_s"], 2),
                  _num(r["throughput_per_hour"], 0),
                  "-" if robot is None else f"{100 * robot:.0f} %", *([""] if failed else []))
    con = Console(width=160, record=True, file=open(os.devnull, "w"))
    con.print(t)
    return con.export_text()


def _robot_busy(row: dict[str, Any]) -> float | None:
    """The robot's busy share of the run (the report's utilization, under the robot's name)."""
    return (row["utilization"] or {}).get(row["robot"], {}).get("busy")


def _figure(row: dict[str, Any], key: str) -> float | None:
    """A number of the row: the mean of the cycle times; None where the run had none."""
    x = row.get(key)
    if isinstance(x, dict):
        x = x.get("mean")
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return None
    return float(x)


def picture(result: dict[str, Any], path: Path) -> None:
    """Cycle time and throughput against the first key, drawn to a PNG (cell.sweep_picture)."""
    from cell.sweep_picture import draw_sweep
    draw_sweep(result, path)


def write_json(result: dict[str, Any], path: str) -> None:
    text = json.dumps(result, indent=2, default=_jsonable)
    if path == "-":
        print(text)
        return
    try:
        Path(path).write_text(text + "\n")
    except OSError as exc:
        raise CellError(f"{path}: cannot write the JSON: {exc.strerror}") from None


def csv_rows(result: dict[str, Any]) -> list[dict[str, Any]]:
    """The sweep's points as rows for a CSV table: index, the keys set, seed, the figures,
    utilization and waits (dotted columns, cell.csv_table)."""
    rows = []
    ran = next((r for r in result["points"] if not r.get("error")), None)
    for r in result["points"]:
        row: dict[str, Any] = {"index": r["index"]}
        row.update({k: r["set"].get(k) for k in result["keys"]})
        if r.get("error") and ran is not None:   # a failed point: the columns of a run, empty
            r = {**_blank(ran), **{k: r[k] for k in ("seed", "robot", "error")}}
        row.update({k: v for k, v in r.items() if k not in ("index", "set")})
        rows.append(row)
    return rows


def _blank(x: Any) -> Any:
    """`x` with every value None, its dicts kept as dicts (a failed row's CSV columns)."""
    return {k: _blank(v) for k, v in x.items()} if isinstance(x, dict) else None


def _jsonable(x: Any) -> Any:
    if isinstance(x, tuple):
        return list(x)
    raise TypeError(f"not JSON: {type(x).__name__}")


def _text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_text(x) for x in v) + "]"
    return str(v)


def _num(v: Any, digits: int) -> str:
    return "-" if v is None else f"{v:.{digits}f}"

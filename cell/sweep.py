"""Parameter sweeps: one scenario run over a grid of values and seeds, in worker processes.

    workcell sweep robot_centred --set machine.machining_time_s=4,6,8 --seeds 1-3 --workers 2

Each `--set KEY=V1,V2,...` is one axis of the grid (values are TOML: numbers, true/false,
"strings" or bare words, [lists]); `--seeds` is another. A sweep file (cell.sweep_file) gives
a grid or a list of points as well. Every point is the scenario with those keys replaced
(checked like the file itself before anything runs: a bad key or value is one line naming it)
run headless to its report, by `--workers` local processes or on Ray (cell.backend). Points
come back in grid order whatever the workers' order, so the same sweep gives the same results
on either backend; each point's report is the one `workcell run` gives for that scenario and
seed.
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

from cell import backend as backends
from cell.errors import CellError, ScenarioError
from cell.scenario import load
from cell.scenario.schema import RunSpec

# Figures of each point's report kept in the sweep's table and JSON (the report's own keys).
FIGURES = ("parts_released", "parts_completed", "parts_in_process", "parts_waiting",
           "parts_scrapped", "parts_missed", "cycle_time_s", "analytic_cycle_time_s",
           "throughput_per_hour", "first_part_s", "lead_time_s", "sim_time_s", "wall_time_s",
           "realtime_factor")


@dataclasses.dataclass(frozen=True)
class Point:
    """One run of the sweep: the values set, the seed, the run's length."""
    index: int
    values: tuple[tuple[str, Any], ...]
    seed: int

    def label(self) -> str:
        return ", ".join(f"{k}={_text(v)}" for k, v in self.values) or "as in the file"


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
    return row


def _task(args: tuple[str | None, Point, int | None, float | None]) -> dict[str, Any]:
    point = args[1]
    try:
        return run_point(*args)
    except CellError as exc:   # e.g. a station out of reach: say which point
        raise type(exc)(f"sweep point {point.index} ({point.label()}, seed {point.seed}): "
                        f"{exc}") from None


def sweep(scenario: str | None, sets: list[tuple[str, list[Any]]], seeds: list[int], *,
          parts: int | None = None, duration_s: float | None = None, workers: int = 1,
          on_point: Callable[[int, int], None] | None = None,
          points: list[dict[str, Any]] | None = None, backend: str = "local",
          address: str | None = None, file: str | None = None) -> dict[str, Any]:
    """Run the grid of `points` x `sets` x `seeds` on `backend` (`workers` local processes, or
    Ray: cell.backend); rows in grid order. `file` is the sweep file the grid came from."""
    if workers < 1:
        raise ScenarioError(f"--workers: expected 1 or more worker processes, got {workers}")
    backends.check_backend(backend, address)
    grid_points = grid(sets, seeds, points)
    check_points(scenario, grid_points)
    tasks = [(scenario, p, parts, duration_s) for p in grid_points]
    rows: list[dict[str, Any]] = []
    w0 = time.perf_counter()
    for row in backends.run_tasks(_task, tasks, workers, backend=backend, address=address):
        rows.append(row)
        if on_point is not None:
            on_point(len(rows), len(tasks))
    rows.sort(key=lambda r: r["index"])
    name = load(scenario).name
    return {"scenario": name, "keys": point_keys(grid_points), "seeds": seeds,
            "workers": workers, "wall_time_s": time.perf_counter() - w0, "points": rows,
            "file": file}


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
    """The sweep as a text table: one row per point."""
    from rich.console import Console
    from rich.table import Table
    t = Table(title=f"sweep of {result['scenario']}: {len(result['points'])} runs, "
                    f"{result['workers']} worker(s), {result['wall_time_s']:.1f} s")
    for col in (*result["keys"], "seed", "finished", "released", "scrapped", "cycle s",
                "analytic s", "parts/h", "robot busy"):
        t.add_column(col, justify="right")
    for r in result["points"]:
        robot = _robot_busy(r)
        t.add_row(*(_text(r["set"][k]) if k in r["set"] else "-" for k in result["keys"]),
                  str(r["seed"]),
                  str(r["parts_completed"]), str(r["parts_released"]), str(r["parts_scrapped"]),
                  _num(_figure(r, "cycle_time_s"), 2), _num(r["analytic_cycle_time_s"], 2),
                  _num(r["throughput_per_hour"], 0),
                  "-" if robot is None else f"{100 * robot:.0f} %")
    con = Console(width=160, record=True, file=open(os.devnull, "w"))
    con.print(t)
    return con.export_text()


def _robot_busy(row: dict[str, Any]) -> float | None:
    """The robot's busy share of the run (the report's utilization, under the robot's name)."""
    return row["utilization"].get(row["robot"], {}).get("busy")


def _figure(row: dict[str, Any], key: str) -> float | None:
    """A number of the row: the mean of the cycle times; None where the run had none."""
    x = row.get(key)
    if isinstance(x, dict):
        x = x.get("mean")
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return None
    return float(x)


def picture(result: dict[str, Any], path: Path) -> None:
    """Cycle time and throughput against the first key (one line per value of the second key;
    the spread over the seeds as error bars), or per seed when nothing was set."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    keys = result["keys"]
    rows = summary_rows(result)
    if not keys:
        pts = result["points"]
        xs = [str(r["seed"]) for r in pts]
        ax.bar(xs, [_figure(r, "cycle_time_s") or 0.0 for r in pts])
        bx.bar(xs, [_figure(r, "throughput_per_hour") or 0.0 for r in pts])
        for a in (ax, bx):
            a.set_xlabel("seed")
    elif any(k not in r["set"] for r in rows for k in keys):
        _point_bars(ax, bx, rows)   # points that set different keys: one bar each
    else:
        first = keys[0]
        lines: dict[str, tuple[list, list[dict[str, Any]]]] = {}
        for r in rows:
            rest = [(k, v) for k, v in r["set"].items() if k != first]
            lines.setdefault(_key(rest), (rest, []))[1].append(r)
        numeric = all(isinstance(r["set"][first], (int, float))
                      and not isinstance(r["set"][first], bool) for r in rows)
        for rest, rs in lines.values():
            label = ", ".join(f"{k}={_text(v)}" for k, v in rest) or None
            xs = [r["set"][first] if numeric else _text(r["set"][first]) for r in rs]
            for a, key in ((ax, "cycle_time_s"), (bx, "throughput_per_hour")):
                ys = [r[key] if r[key] is not None else math.nan for r in rs]
                err = [[y - (r[f"{key}_range"] or (y, y))[0] for y, r in zip(ys, rs)],
                       [(r[f"{key}_range"] or (y, y))[1] - y for y, r in zip(ys, rs)]]
                a.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=label)
        for a in (ax, bx):
            a.set_xlabel(first)
            if len(lines) > 1:
                a.legend(fontsize=8)
    ax.set_ylabel("cycle time, s")
    bx.set_ylabel("parts per hour")
    ax.set_title(f"{result['scenario']}: cycle time")
    bx.set_title("throughput")
    n_seeds = len(result["seeds"])
    spread = "; bars: range over the seeds" if n_seeds > 1 else ""
    fig.suptitle(f"sweep of {len(result['points'])} runs ({n_seeds} seed{'s' * (n_seeds > 1)} "
                 f"per point{spread})", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _point_bars(ax: Any, bx: Any, rows: list[dict[str, Any]]) -> None:
    """A bar per point (its mean over the seeds, the range as error bars), labelled by its set."""
    labels = ["\n".join(f"{k}={_text(v)}" for k, v in r["set"].items()) or "as in the file"
              for r in rows]
    for a, key in ((ax, "cycle_time_s"), (bx, "throughput_per_hour")):
        ys = [r[key] if r[key] is not None else 0.0 for r in rows]
        err = [[y - (r[f"{key}_range"] or (y, y))[0] for y, r in zip(ys, rows)],
               [(r[f"{key}_range"] or (y, y))[1] - y for y, r in zip(ys, rows)]]
        a.bar(range(len(rows)), ys, yerr=err, capsize=3)
        a.set_xticks(range(len(rows)), labels, fontsize=6)
        a.set_xlabel("point")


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
    for r in result["points"]:
        row: dict[str, Any] = {"index": r["index"]}
        row.update({k: r["set"].get(k) for k in result["keys"]})
        row.update({k: v for k, v in r.items() if k not in ("index", "set")})
        rows.append(row)
    return rows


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

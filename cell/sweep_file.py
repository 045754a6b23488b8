"""A sweep written as a file (`workcell sweep --file sweep.toml`): a base scenario plus a grid of
values or a list of points.

    scenario = "robot_centred"      # a name in scenarios/, or a path (relative to this file)
    seeds = [1, 2]                  # or "1-3"; default: the scenario's run.seed
    parts = 6                       # the run limits, as --parts and --duration give them
    duration_s = 900.0

    [grid]                          # every combination, the first key varying slowest
    machine.machining_time_s = [4.0, 6.0, 8.0]
    gripper.kind = ["parallel", "double"]

    [[points]]                      # or: the points one by one (crossed with the grid if both)
    gripper.kind = "double"
    machine.machining_time_s = 4.0

Keys under `[grid]` and `[[points]]` are scenario keys written with dots (TOML makes them nested
tables; they are read back as the dotted keys `--set` takes). Every key is checked: an unknown
key of the file, a wrong type, or a scenario key the scenario does not have is one line naming
the file and the key.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path
from typing import Any

from cell.errors import ScenarioError
from cell.scenario import load
from cell.scenario.schema import RunSpec

KEYS = ("scenario", "seeds", "parts", "duration_s", "grid", "points")


@dataclasses.dataclass(frozen=True)
class SweepFile:
    """What a sweep file says; None where it says nothing (the command line or the scenario
    decides)."""
    path: Path | None = None
    scenario: str | None = None
    seeds: list[int] | None = None
    parts: int | None = None
    duration_s: float | None = None
    grid: list[tuple[str, list[Any]]] = dataclasses.field(default_factory=list)
    points: list[dict[str, Any]] = dataclasses.field(default_factory=list)


def read_sweep_file(path: str | Path, scenario: str | None = None) -> SweepFile:
    """Read and check a sweep file; ScenarioError names the file and the key. A `scenario`
    given (on the command line) replaces the file's."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such sweep file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: malformed TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: cannot read the sweep file: {exc}") from None
    for key in data:
        if key not in KEYS:
            raise ScenarioError(f"{path}: {key}: unknown key (expected one of {', '.join(KEYS)})")
    named = data.get("scenario")
    if named is not None and not (isinstance(named, str) and named):
        raise ScenarioError(f"{path}: scenario: expected a scenario name or path as a string")
    if scenario is None and named is not None:
        scenario = _scenario(path, named)
        try:
            load(scenario)
        except ScenarioError as exc:
            raise ScenarioError(f"{path}: scenario: {exc}") from None
    sf = SweepFile(path=path, scenario=scenario, seeds=_seeds(path, data),
                   parts=_run_value(path, data, "parts", int),
                   duration_s=_run_value(path, data, "duration_s", float),
                   grid=_grid(path, data.get("grid")), points=_points(path, data.get("points")))
    _check_scenario_keys(sf)
    return sf


def _scenario(path: Path, name: str) -> str:
    """A path relative to the sweep file where it names a file there, else the name as given."""
    beside = path.parent / name
    return str(beside) if beside.is_file() else name


def _seeds(path: Path, data: dict[str, Any]) -> list[int] | None:
    from cell.sweep import parse_seeds
    raw = data.get("seeds")
    if raw is None:
        return None
    if isinstance(raw, list) and raw and all(isinstance(s, int) and not isinstance(s, bool)
                                             for s in raw):
        text = ",".join(str(s) for s in raw)
    elif isinstance(raw, str):
        text = raw
    else:
        raise ScenarioError(f"{path}: seeds: expected a list of integers or a string such as "
                            f"\"1-4\", got {raw!r}")
    try:
        return parse_seeds(text)
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: seeds: {exc}") from None


def _run_value(path: Path, data: dict[str, Any], key: str, kind: type) -> Any:
    """`parts` or `duration_s`, in the range of the run.* key it sets."""
    raw = data.get(key)
    if raw is None:
        return None
    ok = (isinstance(raw, int) if kind is int else isinstance(raw, (int, float)))
    if isinstance(raw, bool) or not ok:
        raise ScenarioError(f"{path}: {key}: expected {'an integer' if kind is int else 'a number'}"
                            f", got {raw!r}")
    meta = {f.name: f.metadata for f in dataclasses.fields(RunSpec)}[key]
    if not meta["lo"] <= raw <= meta["hi"]:
        raise ScenarioError(f"{path}: {key}: expected a value in [{meta['lo']}, {meta['hi']}] "
                            f"(it sets run.{key}), got {raw}")
    return kind(raw)


def _dotted(table: dict[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """The leaves of nested TOML tables as (dotted key, value)."""
    out: list[tuple[str, Any]] = []
    for k, v in table.items():
        key = f"{prefix}{k}"
        out += _dotted(v, key + ".") if isinstance(v, dict) else [(key, v)]
    return out


def _grid(path: Path, raw: Any) -> list[tuple[str, list[Any]]]:
    if raw is None:
        return []
    if not isinstance(raw, dict):
        raise ScenarioError(f"{path}: grid: expected a table [grid] of key = [values]")
    out = []
    for key, values in _dotted(raw):
        if not isinstance(values, list) or not values:
            raise ScenarioError(f"{path}: grid.{key}: expected a non-empty list of values, "
                                f"got {values!r}")
        out.append((key, values))
    return out


def _points(path: Path, raw: Any) -> list[dict[str, Any]]:
    if raw is None:
        return []
    if not isinstance(raw, list) or not raw or not all(isinstance(p, dict) for p in raw):
        raise ScenarioError(f"{path}: points: expected one or more [[points]] tables")
    out = []
    for i, p in enumerate(raw):
        values = dict(_dotted(p))
        if not values:
            raise ScenarioError(f"{path}: points[{i}]: expected at least one key = value")
        out.append(values)
    return out


def _check_scenario_keys(sf: SweepFile) -> None:
    """Every value of the grid and the points loads into the scenario; else the key's line."""
    checks = [(f"grid.{k}", k, v) for k, values in sf.grid for v in values]
    checks += [(f"points[{i}].{k}", k, v) for i, p in enumerate(sf.points) for k, v in p.items()]
    grid_keys = {k for k, _ in sf.grid}
    for i, p in enumerate(sf.points):
        for k in p:
            if k in grid_keys:
                raise ScenarioError(f"{sf.path}: points[{i}].{k}: the key is in [grid] too; "
                                    "expected it in one of them")
    for where, key, value in checks:
        try:
            load(sf.scenario, {key: value})
        except ScenarioError as exc:
            raise ScenarioError(f"{sf.path}: {where}: {exc}") from None

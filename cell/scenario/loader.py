"""Load a scenario TOML file into frozen dataclasses, checking every key.

Errors name the file, the key path and what was expected, e.g.
`scenarios/x.toml: machine.machining_time_s: expected a number >= 0.1, got -3`.
"""

from __future__ import annotations

import dataclasses
import difflib
import tomllib
import types
import typing
from pathlib import Path
from typing import Any

from cell.errors import ScenarioError
from cell.paths import SCENARIOS_DIR
from cell.scenario.inline_check import no_inline_tables, with_inline
from cell.scenario.schema import Scenario

DEFAULT_SCENARIO = SCENARIOS_DIR / "robot_centred.toml"


def resolve_path(name: str | Path | None) -> Path:
    """A scenario path as given, or a bare name looked up in scenarios/ (with or without .toml)."""
    if name is None:
        return DEFAULT_SCENARIO
    path = Path(name)
    if path.exists():
        return path
    for candidate in (SCENARIOS_DIR / path.name, SCENARIOS_DIR / f"{path.name}.toml"):
        if candidate.exists():
            return candidate
    known = ", ".join(sorted(p.stem for p in SCENARIOS_DIR.glob("*.toml")))
    raise ScenarioError(f"{name}: no such scenario file (ready ones in scenarios/: {known})")


def load(name: str | Path | None = None,
         overrides: typing.Mapping[str, Any] | None = None) -> Scenario:
    """Read and validate a scenario file; see `resolve_path` for how `name` is found.

    `overrides` maps dotted keys (`machine.machining_time_s`, `machines.1.xyz`: a number picks
    an entry of a `[[...]]` list) to TOML values that replace the file's (what `workcell sweep
    --set` passes). The file is checked first, then the result, whose errors name the file
    "with --set" and the key.
    """
    path, data = _read(name)
    scenario = _validate(data, str(path), str(path))   # reads `data`, never changes it
    if not overrides:
        return scenario
    label = f"{path} with --set"
    for key, value in overrides.items():
        _override(data, key, value, label)
    return _validate(data, label, str(path))


def _override(data: dict[str, Any], key: str, value: Any, file: str) -> None:
    """Set dotted `key` of the TOML table `data` to `value`, making tables as needed."""
    parts = key.split(".")
    if not all(parts):
        raise ScenarioError(f"{file}: {key}: expected a dotted key such as "
                            "machine.machining_time_s")
    node: Any = data
    for i, part in enumerate(parts[:-1]):
        where = ".".join(parts[:i + 1])
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ScenarioError(f"{file}: {where}: expected an index below {len(node)} "
                                    f"of the [[{'.'.join(parts[:i])}]] list, got '{part}'")
            node = node[int(part)]
        elif isinstance(node, dict):
            node = node.setdefault(part, {})
        else:
            raise ScenarioError(f"{file}: {where}: expected a table to set {key} in, got "
                                f"{_show(node)}")
    if not isinstance(node, dict):
        raise ScenarioError(f"{file}: {'.'.join(parts[:-1])}: expected a table to set {key} in, "
                            f"got {_show(node)}")
    node[parts[-1]] = value


def _read(name: str | Path | None) -> tuple[Path, dict[str, Any]]:
    """The scenario file's path and its TOML table."""
    path = resolve_path(name)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: malformed TOML: {exc}") from None
    except UnicodeDecodeError:
        raise ScenarioError(f"{path}: not a text file (expected a TOML scenario)") from None
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read: {exc.strerror}") from None
    return path, data


def _validate(data: dict[str, Any], file: str, source: str) -> Scenario:
    """The Scenario of a TOML table; errors name `file`."""
    scenario = from_dict(Scenario, data, file)
    _check_part(scenario, file)
    scenario = _one_or_many(scenario, data, file, "machine", "machines", "one machining centre")
    scenario = _one_or_many(scenario, data, file, "pallet", "pallets", "one output pallet")
    if scenario.in_line:
        scenario = with_inline(scenario, data, file)
    else:
        no_inline_tables(scenario, data, file)
        scenario = _with_robots(scenario, data, file)
    scenario = _with_rail(scenario, data, file)
    return dataclasses.replace(scenario, source=source)


def _unique(items: tuple[Any, ...], key: str, file: str) -> None:
    """Each entry of the `[[key]]` list has a name of its own."""
    seen: dict[str, int] = {}
    for k, item in enumerate(items):
        if item.name in seen:
            raise ScenarioError(f"{file}: {key}[{k}].name: expected a name of its own, got "
                                f"'{item.name}' (the name of {key}[{seen[item.name]}])")
        seen[item.name] = k


def _one_or_many(scenario: Scenario, data: dict[str, Any], file: str, one: str, many: str,
                 what: str) -> Scenario:
    """`[[many]]` instead of `[one]` (`what` the one is): non-empty, unique names; `one` is then
    the first of them."""
    if many not in data:
        return scenario
    if one in data:
        raise ScenarioError(f"{file}: {one}, {many}: expected either [{one}] ({what}) or "
                            f"[[{many}]] (several), not both")
    items = getattr(scenario, many)
    if not items:
        raise ScenarioError(f"{file}: {many}: expected at least one [[{many}]] table, got none")
    _unique(items, many, file)
    return dataclasses.replace(scenario, **{one: items[0]})


def _with_robots(scenario: Scenario, data: dict[str, Any], file: str) -> Scenario:
    """`[[robots]]` instead of `[robot]`: unique names, each robot's kind checked; with several
    robots each names the machines it serves and its pallet, every machine and pallet has
    exactly one robot, and the safety devices (measured for one arm) are off."""
    if "robots" in data and "robot" in data:
        raise ScenarioError(f"{file}: robot, robots: expected either [robot] (one robot) or "
                            "[[robots]] (several), not both")
    if "robots" not in data:
        robot = _robot_kind(scenario, scenario.robot, data.get("robot", {}), "robot", file)
        _robot_stations(scenario, robot, "robot", file)
        return dataclasses.replace(scenario, robot=robot)
    if not scenario.robots:
        raise ScenarioError(f"{file}: robots: expected at least one [[robots]] table, got none")
    _unique(scenario.robots, "robots", file)
    robots = tuple(_robot_kind(scenario, r, raw, f"robots[{k}]", file)
                   for k, (r, raw) in enumerate(zip(scenario.robots, data["robots"])))
    several = len(robots) > 1
    if several and scenario.safety.enabled:
        raise ScenarioError(f"{file}: safety.enabled: the safety devices are laid out and "
                            "measured for a cell with one robot; expected false with "
                            f"{len(robots)} [[robots]]")
    served: dict[str, str] = {}
    placed: dict[str, str] = {}
    for k, robot in enumerate(robots):
        key = f"robots[{k}]"
        if several and not robot.machines:
            raise ScenarioError(f"{file}: {key}.machines: expected the names of the machines "
                                f"{robot.name} serves (a cell with several robots says which "
                                "robot serves which machine)")
        if several and not robot.pallet:
            raise ScenarioError(f"{file}: {key}.pallet: expected the name of the pallet "
                                f"{robot.name} places on")
        _robot_stations(scenario, robot, key, file)
        for name in robot.machines:
            if name in served:
                raise ScenarioError(f"{file}: {key}.machines: machine '{name}' is already "
                                    f"served by {served[name]}; expected each machine served by "
                                    "one robot")
            served[name] = robot.name
        if robot.pallet in placed:
            raise ScenarioError(f"{file}: {key}.pallet: pallet '{robot.pallet}' is already "
                                f"{placed[robot.pallet]}'s; expected a pallet of its own")
        placed[robot.pallet] = robot.name
    if several:
        idle = [mc.name for mc in scenario.all_machines if mc.name not in served]
        if idle:
            raise ScenarioError(f"{file}: robots: machine '{idle[0]}' is served by no robot; "
                                "expected it in one robot's machines")
        unused = [p.name for p in scenario.all_pallets if p.name not in placed]
        if unused:
            raise ScenarioError(f"{file}: robots: pallet '{unused[0]}' has no robot; expected "
                                "it as one robot's pallet")
    return dataclasses.replace(scenario, robots=robots if "robots" in data else (),
                               robot=robots[0])


def _with_rail(scenario: Scenario, data: dict[str, Any], file: str) -> Scenario:
    """layout = mobile: one arm6 on the carriage of `[rail]` (its base above the track start at
    the carriage height, no pedestal); its safety devices are laid out around the whole track
    (`_track_safety_keys`); `[rail]` only with that layout."""
    if not scenario.mobile:
        if "rail" in data:
            raise ScenarioError(f"{file}: rail: a floor track belongs to layout = \"mobile\"; "
                                f"expected no [rail] table with layout = \"{scenario.layout}\"")
        for k, rb in enumerate(scenario.all_robots):
            if rb.rail:
                key = f"robots[{k}]" if scenario.robots else "robot"
                raise ScenarioError(f"{file}: {key}.rail: a robot on a floor track needs "
                                    "layout = \"mobile\" and a [rail] table; expected no rail")
        return scenario
    if "rail" not in data:
        raise ScenarioError(f"{file}: rail: expected a [rail] table (the floor track the robot "
                            "stands on) with layout = \"mobile\"")
    rail, robot = scenario.rail, scenario.robot
    key = "robots[0]" if scenario.robots else "robot"
    raw = data["robots"][0] if scenario.robots else data.get("robot", {})
    if len(scenario.all_robots) > 1:
        raise ScenarioError(f"{file}: robots: the mobile layout has one robot on the track; "
                            f"expected one [[robots]] table, got {len(scenario.all_robots)}")
    _track_safety_keys(data, file)
    if scenario.safety.enabled and abs(rail.yaw_deg / 90.0 - round(rail.yaw_deg / 90.0)) > 1e-9:
        raise ScenarioError(f"{file}: rail.yaw_deg: the fence of a mobile cell runs along the "
                            "world axes with its track; expected a multiple of 90 with [safety] "
                            f"enabled, got {rail.yaw_deg:g}")
    if robot.kind != "arm6":
        raise ScenarioError(f"{file}: {key}.kind: expected arm6 on the floor track (its IK is "
                            f"solved at each track position), got '{robot.kind}'")
    if "base_xyz" in raw or "pedestal" in raw:
        what = "base_xyz" if "base_xyz" in raw else "pedestal"
        raise ScenarioError(f"{file}: {key}.{what}: the robot stands on the carriage of rail "
                            f"'{rail.name}' (rail.start_xy, rail.carriage_height_m); expected no "
                            f"{what} with layout = \"mobile\"")
    if robot.rail and robot.rail != rail.name:
        raise ScenarioError(f"{file}: {key}.rail: expected '{rail.name}' (the cell's [rail]), "
                            f"got '{robot.rail}'")
    if rail.home_m > rail.length_m:
        raise ScenarioError(f"{file}: rail.home_m: expected a track position in [0, "
                            f"{rail.length_m:g}] m (rail.length_m), got {rail.home_m:g}")
    on_rail = dataclasses.replace(robot, rail=rail.name, pedestal=False,
                                  base_xyz=(*rail.start_xy, rail.carriage_height_m))
    return dataclasses.replace(scenario, robot=on_rail,
                               robots=(on_rail,) if scenario.robots else ())


# `[safety]` keys of the fixed cell's square guard that a mobile cell sizes from its track's
# travel and the arm's reach instead (cell.build.safety_track_layout).
TRACK_SIZED_SAFETY_KEYS: tuple[str, ...] = ("fence_side_m", "fence_centre_xy", "mat_xy",
                                            "mat_yaw_deg", "mat_size_m")


def _track_safety_keys(data: dict[str, Any], file: str) -> None:
    """A mobile cell's `[safety]` leaves the fence's size and place and the mats to the track."""
    given = [k for k in TRACK_SIZED_SAFETY_KEYS if k in data.get("safety", {})]
    if given:
        raise ScenarioError(f"{file}: safety.{given[0]}: the fence and the floor mats of a mobile "
                            "cell are sized from the track's travel and the arm's reach "
                            "(rail.length_m); expected no safety."
                            f"{given[0]} with layout = \"mobile\"")


def _robot_stations(scenario: Scenario, robot: Any, key: str, file: str) -> None:
    """The machines and the pallet a robot names exist in the cell."""
    machines = [mc.name for mc in scenario.all_machines]
    for i, name in enumerate(robot.machines):
        if name not in machines:
            raise ScenarioError(f"{file}: {key}.machines[{i}]: expected one of the cell's "
                                f"machines ({', '.join(machines)}), got '{name}'")
    if len(set(robot.machines)) != len(robot.machines):
        raise ScenarioError(f"{file}: {key}.machines: a machine is named twice")
    pallets = [p.name for p in scenario.all_pallets]
    if robot.pallet and robot.pallet not in pallets:
        raise ScenarioError(f"{file}: {key}.pallet: expected one of the cell's pallets "
                            f"({', '.join(pallets)}), got '{robot.pallet}'")


def _robot_kind(scenario: Scenario, robot: Any, raw: dict[str, Any], key: str,
                file: str) -> Any:
    """`<key>.model` follows `<key>.kind` (an explicit model must be the same); a gantry and
    the safety devices are checked against what this layout can do with them."""
    if "model" in raw and robot.model != robot.kind:
        raise ScenarioError(f"{file}: {key}.model: expected '{robot.kind}' (the model of "
                            f"{key}.kind = '{robot.kind}') or no model key, got '{robot.model}'")
    if robot.kind == "cartesian" and scenario.layout == "robot_centred":
        raise ScenarioError(f"{file}: {key}.kind: a cartesian gantry reaches down from above and "
                            "cannot load a machining centre through its door; expected arm6, "
                            "cylindrical or polar for the robot_centred layout")
    if robot.kind != "arm6" and scenario.safety.enabled:
        raise ScenarioError(f"{file}: safety.enabled: the safety distances and brakes are "
                            f"measured on arm6 only; expected false with {key}.kind = "
                            f"'{robot.kind}'")
    if robot.kind != "arm6" and robot.home_deg and len(robot.home_deg) != 6:
        raise ScenarioError(f"{file}: {key}.home_deg: expected six joint values, got "
                            f"{len(robot.home_deg)}")
    return dataclasses.replace(robot, model=robot.kind)


def _check_part(scenario: Scenario, file: str) -> None:
    """A box part has three edges, a cylinder a diameter and a height, all in (0, 0.2] m."""
    part = scenario.part
    want = 3 if part.shape == "box" else 2
    what = "x y z edges" if part.shape == "box" else "diameter and height"
    if len(part.size_m) != want:
        raise ScenarioError(f"{file}: part.size_m: expected {want} numbers ({what}) for a "
                            f"{part.shape}, got {len(part.size_m)}")
    if not all(0.0 < v <= 0.2 for v in part.size_m):
        raise ScenarioError(f"{file}: part.size_m: expected sizes in (0, 0.2] m, got {list(part.size_m)}")


def from_dict(cls: type, data: Any, file: str, keypath: str = "") -> Any:
    """Build dataclass `cls` from a TOML table, checking names, types and ranges."""
    if not isinstance(data, dict):
        raise ScenarioError(f"{file}: {keypath or 'top level'}: expected a table, got {_show(data)}")
    fields = {f.name: f for f in dataclasses.fields(cls) if f.name != "source"}
    hints = typing.get_type_hints(cls)
    values = {}
    for key, raw in data.items():
        where = f"{keypath}.{key}" if keypath else key
        if key not in fields:
            close = difflib.get_close_matches(key, fields, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ScenarioError(
                f"{file}: {where}: unknown key{hint}; expected one of: {', '.join(sorted(fields))}")
        values[key] = _convert(hints[key], fields[key].metadata, raw, file, where)
    return cls(**values)


def _convert(tp: Any, meta: typing.Mapping[str, Any], raw: Any, file: str, where: str) -> Any:
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return from_dict(tp, raw, file, where)
    if tp is bool:
        if not isinstance(raw, bool):
            raise ScenarioError(f"{file}: {where}: expected true or false, got {_show(raw)}")
        return raw
    if tp is int:
        if isinstance(raw, bool) or not isinstance(raw, int):
            raise ScenarioError(f"{file}: {where}: expected an integer{_range(meta)}, got {_show(raw)}")
        return _check_range(raw, meta, file, where, "an integer")
    if tp is float:
        if isinstance(raw, bool) or not isinstance(raw, (int, float)):
            raise ScenarioError(f"{file}: {where}: expected a number{_range(meta)}, got {_show(raw)}")
        return _check_range(float(raw), meta, file, where, "a number")
    if tp is str:
        if not isinstance(raw, str):
            raise ScenarioError(f"{file}: {where}: expected a string, got {_show(raw)}")
        choices = meta.get("choices")
        if choices and raw not in choices:
            raise ScenarioError(f"{file}: {where}: expected one of {', '.join(choices)}, got '{raw}'")
        return raw
    if origin is tuple:
        (item_tp, _) = typing.get_args(tp)
        if not isinstance(raw, list):
            raise ScenarioError(f"{file}: {where}: expected a list, got {_show(raw)}")
        length = meta.get("length")
        if length is not None and len(raw) != length:
            raise ScenarioError(f"{file}: {where}: expected a list of {length} numbers, got {len(raw)}")
        return tuple(_convert(item_tp, {}, v, file, f"{where}[{i}]") for i, v in enumerate(raw))
    if origin is dict:
        _, val_tp = typing.get_args(tp)
        if not isinstance(raw, dict):
            raise ScenarioError(f"{file}: {where}: expected a table, got {_show(raw)}")
        return types.MappingProxyType(
            {k: _convert(val_tp, {}, v, file, f"{where}.{k}") for k, v in raw.items()})
    raise ScenarioError(f"{file}: {where}: cannot read a value of type {tp}")  # schema bug


def _check_range(value: float, meta: typing.Mapping[str, Any], file: str, where: str, what: str):
    lo, hi = meta.get("lo"), meta.get("hi")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ScenarioError(f"{file}: {where}: expected {what}{_range(meta)}, got {value}")
    return value


def _range(meta: typing.Mapping[str, Any]) -> str:
    lo, hi = meta.get("lo"), meta.get("hi")
    if lo is not None and hi is not None:
        return f" in [{lo}, {hi}]"
    if lo is not None:
        return f" >= {lo}"
    if hi is not None:
        return f" <= {hi}"
    return ""


def _show(raw: Any) -> str:
    kind = {bool: "a boolean", int: "an integer", float: "a number", str: "a string",
            list: "a list", dict: "a table"}.get(type(raw), type(raw).__name__)
    text = repr(raw)
    return f"{kind} {text if len(text) < 40 else text[:37] + '...'}"

"""Checks of an in-line cell's scenario (layout = "in_line") beyond each key's type and range.

The transfer's length is a whole number of pitches (nests at k * pitch_m, at least a load nest,
one station nest and an unload nest); each station stands at a nest between them, has a robot of
its own and names a seam; each seam is a start point and lines and arcs of non-zero length (an
arc's three points not on one line). The machine-tending tables (conveyor, machines, pallets,
rail) and the safety devices (laid out around one robot) belong to the other layouts.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from cell.errors import ScenarioError

# Tables of the machine-tending layouts that an in-line cell does not have (its robots carry a
# sealing nozzle, its parts come from the loader, it has no injected events).
NOT_IN_LINE = ("conveyor", "machine", "machines", "pallet", "pallets", "rail", "robot", "gripper",
               "faults", "events")
# Tables a transfer kind does not use, by kind: the walking beam's loader fills the load nest at
# every index, so it has no arrival schedule.
NOT_WITH_KIND = {"intermittent": ("arrivals",),
                 "continuous": ("arrivals",)}   # its loader is geared to the belt's travel
# Keys of a [[robots]] table that belong to the machine-tending layouts.
ROBOT_KEYS_NOT_IN_LINE = ("machines", "pallet", "rail", "approach_height_m", "motion")
# The in-line cell's own tables.
IN_LINE_ONLY = ("transfer", "stations", "seams", "part_types")
# A station's x_m lies on a nest within this, m.
NEST_TOL_M = 1e-6
# Shortest segment of a seam, m; an arc's points farther than this from one line.
MIN_SEGMENT_M = 1e-4


def no_inline_tables(scenario: Any, data: dict[str, Any], file: str) -> None:
    """Another layout has no transfer, stations or seams."""
    for key in IN_LINE_ONLY:
        if key in data:
            raise ScenarioError(f"{file}: {key}: belongs to layout = \"in_line\"; expected no "
                                f"{key} with layout = \"{scenario.layout}\"")


def nest_count(length_m: float, pitch_m: float) -> int:
    """Nests of a transfer of `length_m` at `pitch_m`: load nest, length / pitch more."""
    return int(round(length_m / pitch_m)) + 1


def _unique(items: tuple[Any, ...], key: str, file: str) -> None:
    seen: dict[str, int] = {}
    for k, item in enumerate(items):
        if item.name in seen:
            raise ScenarioError(f"{file}: {key}[{k}].name: expected a name of its own, got "
                                f"'{item.name}' (the name of {key}[{seen[item.name]}])")
        seen[item.name] = k


def with_inline(scenario: Any, data: dict[str, Any], file: str) -> Any:
    """The checked scenario of an in-line cell, its `robot` the first of `[[robots]]`."""
    for key in NOT_IN_LINE:
        if key in data:
            what = "[[robots]] beside the transfer" if key == "robot" else "no such table"
            raise ScenarioError(f"{file}: {key}: not part of layout = \"in_line\"; expected "
                                f"{what}")
    for key in NOT_WITH_KIND.get(scenario.transfer.kind, ()):
        if key in data:
            raise ScenarioError(f"{file}: {key}: not used with transfer.kind = "
                                f"\"{scenario.transfer.kind}\"; expected no [{key}] table")
    for key, what in (("transfer", "a [transfer] table"), ("robots", "[[robots]] tables"),
                      ("stations", "[[stations]] tables"), ("seams", "[[seams]] tables")):
        if key not in data or (key != "transfer" and not getattr(scenario, key)):
            raise ScenarioError(f"{file}: {key}: expected {what} with layout = \"in_line\"")
    if scenario.safety.enabled:
        raise ScenarioError(f"{file}: safety.enabled: the safety devices are laid out around one "
                            "robot; expected false with layout = \"in_line\"")
    for name in ("robots", "stations", "seams"):
        _unique(getattr(scenario, name), name, file)
    robots = tuple(dataclasses.replace(r, model=r.kind) for r in scenario.robots)
    for k, raw in enumerate(data["robots"]):
        for key in ROBOT_KEYS_NOT_IN_LINE:
            if key in raw:
                raise ScenarioError(f"{file}: robots[{k}].{key}: not used by a station robot of "
                                    "layout = \"in_line\"; expected no such key")
    for k, r in enumerate(robots):
        if r.kind != "arm6":
            raise ScenarioError(f"{file}: robots[{k}].kind: expected arm6 at an in-line station "
                                f"(its seam is traced with Pieper's closed-form IK), got '{r.kind}'")
    from cell.scenario.nsync_check import MIX_KINDS, check_mix, check_nsync, no_nsync_keys
    if scenario.transfer.kind == "non_synchronous":   # carriers: stations anywhere, buffers
        check_nsync(scenario, robots, file)
    else:
        no_nsync_keys(scenario, data, file)
        if scenario.transfer.kind in MIX_KINDS:
            check_mix(scenario, file)
        _check_transfer(scenario.transfer, file)
        _check_stations(scenario, robots, file)
    for k, seam in enumerate(scenario.seams):
        _check_seam(seam, f"seams[{k}]", file)
    if scenario.transfer.kind == "continuous":
        from cell.scenario.continuous_check import check_continuous
        check_continuous(scenario, file)
    return dataclasses.replace(scenario, robots=robots, robot=robots[0])


def _check_transfer(tf: Any, file: str) -> None:
    n = tf.length_m / tf.pitch_m
    if abs(n - round(n)) * tf.pitch_m > NEST_TOL_M or round(n) < 2:
        raise ScenarioError(f"{file}: transfer.length_m: expected a whole number (2 or more) of "
                            f"pitches of {tf.pitch_m:g} m (transfer.pitch_m), got {tf.length_m:g}")


def _check_stations(scenario: Any, robots: tuple[Any, ...], file: str) -> None:
    tf = scenario.transfer
    n = nest_count(tf.length_m, tf.pitch_m)
    names = [r.name for r in robots]
    seams = [s.name for s in scenario.seams]
    used_robot: dict[str, str] = {}
    used_nest: dict[int, str] = {}
    for k, st in enumerate(scenario.stations):
        key = f"stations[{k}]"
        if st.robot not in names:
            raise ScenarioError(f"{file}: {key}.robot: expected one of the robots "
                                f"({', '.join(names)}), got '{st.robot}'")
        if st.robot in used_robot:
            raise ScenarioError(f"{file}: {key}.robot: robot '{st.robot}' already works at "
                                f"station {used_robot[st.robot]}; expected a robot of its own")
        used_robot[st.robot] = st.name
        if st.seam not in seams:
            raise ScenarioError(f"{file}: {key}.seam: expected one of the seams "
                                f"({', '.join(seams)}), got '{st.seam}'")
        if tf.kind == "continuous":   # a belt has no nests: the tracking window places the work
            continue
        nest = st.x_m / tf.pitch_m
        if abs(nest - round(nest)) * tf.pitch_m > NEST_TOL_M or not 0 < round(nest) < n - 1:
            raise ScenarioError(f"{file}: {key}.x_m: expected a nest between the load and the "
                                f"unload nest (a multiple of transfer.pitch_m = {tf.pitch_m:g} m "
                                f"in (0, {tf.length_m:g}) m), got {st.x_m:g}")
        if round(nest) in used_nest:
            raise ScenarioError(f"{file}: {key}.x_m: nest at {st.x_m:g} m already holds station "
                                f"{used_nest[round(nest)]}; expected a nest of its own")
        used_nest[round(nest)] = st.name
    idle = [r.name for r in robots if r.name not in used_robot]
    if idle:
        raise ScenarioError(f"{file}: robots: robot '{idle[0]}' works at no station; expected "
                            "it as one station's robot")


def _check_seam(seam: Any, key: str, file: str) -> None:
    if not seam.segments:
        raise ScenarioError(f"{file}: {key}.segments: expected at least one line or arc")
    p = np.asarray(seam.start, dtype=float)
    for i, seg in enumerate(seam.segments):
        where = f"{key}.segments[{i}]"
        to = np.asarray(seg.to, dtype=float)
        if seg.kind == "line" and seg.via:
            raise ScenarioError(f"{file}: {where}.via: a line has no via point; expected "
                                "kind = \"arc\" or no via")
        if seg.kind == "arc":
            if len(seg.via) != 3:
                raise ScenarioError(f"{file}: {where}.via: expected the arc's via point, three "
                                    f"numbers, got {len(seg.via)}")
            via = np.asarray(seg.via, dtype=float)
            if np.linalg.norm(np.cross(via - p, to - p)) < MIN_SEGMENT_M * max(
                    np.linalg.norm(to - p), MIN_SEGMENT_M):
                raise ScenarioError(f"{file}: {where}.via: the arc's start, via and end lie on "
                                    "one line; expected a point off the chord")
        if np.linalg.norm(to - p) < MIN_SEGMENT_M:
            raise ScenarioError(f"{file}: {where}.to: expected a point at least "
                                f"{MIN_SEGMENT_M * 1000:g} mm from the segment's start")
        p = to

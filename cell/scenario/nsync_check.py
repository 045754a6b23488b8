"""Checks of a non-synchronous (power-and-free) line's scenario beyond each key's type and range.

The carriers' loop must be buildable (`cell.devices.carrier_geometry.LoopGeometry.problems`):
the load station and the stations in line order, each far enough from the one before for its
buffer, room for the carriers at the start; the mix has part types of their own names that fit
a carrier; every station has a robot of its own and programs that name part types and seams.
The carrier keys belong to this transfer kind only (`no_nsync_keys` for the others).
"""

from __future__ import annotations

from typing import Any

from cell.devices import carrier_geometry as G
from cell.errors import ScenarioError

# [transfer] keys of the carrier loop, and the range of carrier lengths its model is laid out
# for (the lift platform, the lug and the locating hole inside one carrier), m.
NSYNC_TRANSFER_KEYS = ("carriers", "buffer_capacity", "lift_time_s", "load_x_m", "load_time_s")
PITCH_RANGE_M = (0.16, 0.60)
SPEED_RANGE_MPS = (0.05, 0.5)    # accumulating pallet conveyors: 0.1-0.4 m/s
# Other transfer kinds that run a mix of part types (`[[part_types]]`, station `programs`): the
# walking beam's line controller tracks each nest's part type from the load nest on.
MIX_KINDS = ("intermittent",)


def no_nsync_keys(scenario: Any, data: dict[str, Any], file: str) -> None:
    """Another transfer kind has no carriers, and no part types or programs by type unless it
    runs a mix (`MIX_KINDS`)."""
    kind = scenario.transfer.kind
    for key in NSYNC_TRANSFER_KEYS:
        if key in data.get("transfer", {}):
            raise ScenarioError(f"{file}: transfer.{key}: belongs to kind = \"non_synchronous\"; "
                                f"expected no {key} with kind = \"{kind}\"")
    if kind in MIX_KINDS:   # a mix of part types, tracked nest by nest
        return
    if "part_types" in data:
        raise ScenarioError(f"{file}: part_types: belongs to kind = \"non_synchronous\" (tags on "
                            f"carriers); expected none with kind = \"{kind}\"")
    for k, st in enumerate(data.get("stations", [])):
        if isinstance(st, dict) and "programs" in st:
            raise ScenarioError(f"{file}: stations[{k}].programs: belongs to kind = "
                                f"\"non_synchronous\"; expected one seam with kind = \"{kind}\"")


def geometry(scenario: Any) -> G.LoopGeometry:
    """The loop of the scenario's transfer and stations (loop frame, m)."""
    tf = scenario.transfer
    return G.LoopGeometry(length_m=tf.length_m, height_m=tf.height_m, pitch_m=tf.pitch_m,
                          speed_mps=tf.speed_mps, load_x_m=tf.load_x_m,
                          station_names=tuple(s.name for s in scenario.stations),
                          station_x_m=tuple(s.x_m for s in scenario.stations),
                          buffer_capacity=tf.buffer_capacity, carriers=tf.carriers)


def program_of(station: Any, part_type: str) -> str:
    """The seam `station` works on `part_type` ('' none)."""
    return station.programs.get(part_type, station.seam)


def check_nsync(scenario: Any, robots: tuple[Any, ...], file: str) -> None:
    """Raise `ScenarioError` (one line naming the key) for the first problem of the line."""
    tf = scenario.transfer
    for key, value, (lo, hi) in (("pitch_m", tf.pitch_m, PITCH_RANGE_M),
                                 ("speed_mps", tf.speed_mps, SPEED_RANGE_MPS)):
        if not lo <= value <= hi:
            raise ScenarioError(f"{file}: transfer.{key}: expected a number in [{lo}, {hi}] for "
                                f"the carriers of kind = \"non_synchronous\", got {value:g}")
    types = scenario.part_types
    if not types:
        raise ScenarioError(f"{file}: part_types: expected [[part_types]] tables (the mix) with "
                            "kind = \"non_synchronous\"")
    names: dict[str, int] = {}
    for k, pt in enumerate(types):
        if pt.name in names or not pt.name:
            raise ScenarioError(f"{file}: part_types[{k}].name: expected a name of its own, got "
                                f"'{pt.name}'")
        names[pt.name] = k
        x, y, z = pt.size_m
        if not (0.01 <= x <= tf.pitch_m and 0.01 <= y <= G.CARRIER_WIDTH_M and 0.005 <= z <= 0.5):
            raise ScenarioError(f"{file}: part_types[{k}].size_m: expected a box that fits its "
                                f"carrier (x in [0.01, {tf.pitch_m:g}], y in [0.01, "
                                f"{G.CARRIER_WIDTH_M:g}], z in [0.005, 0.5]), got {list(pt.size_m)}")
    if sum(pt.share for pt in types) <= 0.0:
        raise ScenarioError(f"{file}: part_types[0].share: expected shares that add up to more "
                            "than 0")
    _check_stations(scenario, robots, names, file)
    for problem in geometry(scenario).problems():
        raise ScenarioError(f"{file}: stations: {problem}")


def _check_stations(scenario: Any, robots: tuple[Any, ...], types: dict[str, int],
                    file: str) -> None:
    seams = {s.name for s in scenario.seams}
    robot_names = [r.name for r in robots]
    used: dict[str, str] = {}
    last_x = scenario.transfer.load_x_m
    for k, st in enumerate(scenario.stations):
        key = f"stations[{k}]"
        if st.robot not in robot_names:
            raise ScenarioError(f"{file}: {key}.robot: expected one of the robots "
                                f"({', '.join(robot_names)}), got '{st.robot}'")
        if st.robot in used:
            raise ScenarioError(f"{file}: {key}.robot: robot '{st.robot}' already works at "
                                f"station {used[st.robot]}; expected a robot of its own")
        used[st.robot] = st.name
        if st.x_m <= last_x:
            raise ScenarioError(f"{file}: {key}.x_m: expected stations in line order after the "
                                f"load station and the one before ({last_x:g} m), got {st.x_m:g}")
        last_x = st.x_m
        for part_type, seam in st.programs.items():
            if part_type not in types:
                raise ScenarioError(f"{file}: {key}.programs.{part_type}: expected a part type "
                                    f"of [[part_types]] ({', '.join(types)})")
            if seam and seam not in seams:
                raise ScenarioError(f"{file}: {key}.programs.{part_type}: expected one of the "
                                    f"seams ({', '.join(sorted(seams))}) or '', got '{seam}'")
        if any(t not in st.programs for t in types) and st.seam not in seams:
            raise ScenarioError(f"{file}: {key}.seam: expected one of the seams "
                                f"({', '.join(sorted(seams))}) for the part types without a "
                                f"program, got '{st.seam}'")
    idle = [r for r in robot_names if r not in used]
    if idle:
        raise ScenarioError(f"{file}: robots: robot '{idle[0]}' works at no station; expected "
                            "it as one station's robot")


def check_mix(scenario: Any, file: str) -> None:
    """The part types and programs of a line of `MIX_KINDS` (its parts are the `[part]` box: a
    type's size_m is that box)."""
    types = scenario.part_types
    names: dict[str, int] = {}
    for k, pt in enumerate(types):
        if pt.name in names or not pt.name:
            raise ScenarioError(f"{file}: part_types[{k}].name: expected a name of its own, got "
                                f"'{pt.name}'")
        names[pt.name] = k
        if tuple(pt.size_m) != tuple(scenario.part.size_m):
            raise ScenarioError(f"{file}: part_types[{k}].size_m: the nests hold the [part] box; "
                                f"expected {list(scenario.part.size_m)}, got {list(pt.size_m)}")
    if types and sum(pt.share for pt in types) <= 0.0:
        raise ScenarioError(f"{file}: part_types[0].share: expected shares that add up to more "
                            "than 0")
    seams = {s.name for s in scenario.seams}
    for k, st in enumerate(scenario.stations):
        if st.programs and not types:
            raise ScenarioError(f"{file}: stations[{k}].programs: expected [[part_types]] "
                                "tables (the mix) the programs name")
        for part_type, seam in st.programs.items():
            if part_type not in names:
                raise ScenarioError(f"{file}: stations[{k}].programs.{part_type}: expected a "
                                    f"part type of [[part_types]] ({', '.join(names)})")
            if seam not in seams:
                raise ScenarioError(f"{file}: stations[{k}].programs.{part_type}: expected one "
                                    f"of the seams ({', '.join(sorted(seams))}), got '{seam}'")

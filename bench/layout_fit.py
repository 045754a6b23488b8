"""How many machining centres fit around one arm6: the verdict comes from building the cells.

Each candidate layout is the two-machine cell (scenarios/robot_centred_2mc.toml) with its
machines and pallet replaced through the loader's overrides, so every layout check of the
composition runs on it: the footprints (machines against each other, the conveyor and the
pallet), the reach of every taught point (IK at load), the robot zones. A layout that builds is
then run for a short slice and its first collision of the robot (the report's `contacts`) is the
verdict on it. Nothing here is a remembered answer: a change to a model or a check changes it.
"""

from __future__ import annotations

import math
from collections import Counter
from typing import Any

from cell.errors import CellError
from cell.runner import build_cell, run_cell
from cell.scenario import load

BASE_SCENARIO = "robot_centred_2mc"
# Machines face the robot on the world axes (robot zones are boxes along them): distance from
# the robot's axis to a machine's origin, m; 0.8 m is the ready cells' (scenarios/*.toml).
MACHINE_RADII_M = (0.8, 0.9, 1.0)
# The pallet between two stations, on a ring about the robot, m: the ready cells' 0.62 m and a
# little farther out.
PALLET_RADII_M = (0.62, 0.7)
MACHINE_TIME_S = 6.0
APPROACH_CLEARANCE_M = 0.25


def _machine(k: int, angle_deg: float, radius_m: float) -> dict[str, Any]:
    """Machine mc<k+1> at `angle_deg` about the robot, its door facing the robot."""
    a = math.radians(angle_deg)
    return {"name": f"mc{k + 1}", "xyz": [round(radius_m * math.cos(a), 4),
                                         round(radius_m * math.sin(a), 4), 0.0],
            "yaw_deg": (angle_deg + 180.0) % 360.0, "machining_time_s": MACHINE_TIME_S,
            "approach_clearance_m": APPROACH_CLEARANCE_M}


def candidates(n_machines: int) -> list[dict[str, Any]]:
    """Overrides of the base cell placing `n_machines` machines on the free sides (the conveyor
    holds +x) and the pallet on a diagonal between stations."""
    sides = (270.0, 180.0, 90.0, 0.0)[:n_machines]   # -y, -x, +y, then +x over the conveyor
    pallet_angles = (45.0, -45.0, 135.0, -135.0, 20.0, -20.0, -30.0)   # -20, -30: past the pick
    out = []
    for r_mc in MACHINE_RADII_M:
        for r_pal in PALLET_RADII_M:
            for ang in pallet_angles:
                a = math.radians(ang)
                out.append({"machines": [_machine(k, s, r_mc) for k, s in enumerate(sides)],
                            "pallet.xyz": [round(r_pal * math.cos(a), 4),
                                           round(r_pal * math.sin(a), 4), 0.0]})
    return out


def _placement(overrides: dict[str, Any]) -> str:
    machines = ", ".join(f"{m['name']} {m['xyz'][:2]}" for m in overrides["machines"])
    return f"{machines}; pallet {overrides['pallet.xyz'][:2]}"


def try_layouts(n_machines: int, run_s: float) -> dict[str, Any]:
    """Build every candidate with `n_machines`; run the first that builds for `run_s`.

    Returns the candidates tried with the error each build raised, and for the first layout that
    builds its placement, the parts it finished and its first robot collision (or None).
    """
    rejected: list[dict[str, str]] = []
    for overrides in candidates(n_machines):
        try:
            scenario = load(BASE_SCENARIO, overrides=overrides)
            cell = build_cell(scenario)
        except CellError as exc:
            rejected.append({"placement": _placement(overrides), "error": str(exc),
                             "kind": type(exc).__name__})
            continue
        report = run_cell(cell, 0, run_s)
        contacts = sorted(report["contacts"], key=lambda c: c["t"])
        return {"machines": n_machines, "builds": True, "placement": _placement(overrides),
                "rejected": rejected, "run_s": run_s,
                "parts_completed": report["parts_completed"],
                "first_collision": contacts[0] if contacts else None}
    return {"machines": n_machines, "builds": False, "placement": None, "rejected": rejected,
            "run_s": 0.0, "parts_completed": 0, "first_collision": None}


def verdict(result: dict[str, Any]) -> str:
    """One sentence on `try_layouts`' result, from what the build and the run said."""
    n = result["machines"]
    if not result["builds"]:
        kinds = Counter(r["kind"] for r in result["rejected"])
        why = ", ".join(f"{k} {c}" for k, c in sorted(kinds.items()))
        first = result["rejected"][0]["error"] if result["rejected"] else "no candidate"
        return (f"{n} machines: not measured: none of the {len(result['rejected'])} placements "
                f"tried builds ({why}); the first: {first}")
    hit = result["first_collision"]
    if hit is None:
        return (f"{n} machines: {result['placement']} builds and ran {result['run_s']:g} s "
                f"without a collision ({result['parts_completed']} parts)")
    return (f"{n} machines: {result['placement']} builds, but at t = {hit['t']:.2f} s "
            f"{hit['a']} touches {hit['b']} ({result['parts_completed']} parts in {result['run_s']:g} s)")

"""bench/physics_profile.py: its geom groups follow the compiled cell's bodies, and its phases
account for every physics step the loop takes (the steps not coasted). Nothing here looks at how
fast anything was."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _profile_module():
    spec = importlib.util.spec_from_file_location("bench_physics_profile",
                                                  ROOT / "bench" / "physics_profile.py")
    mod = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules["bench_physics_profile"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_groups_follow_the_bodies() -> None:
    from cell.runner import build_cell, scenario_with
    from cell.scenario import load
    cell = build_cell(scenario_with(load("robot_centred"), 0, 1.0, 1))
    m = cell.plant.m
    groups, names = _profile_module().geom_groups(m, cell.cmap.part_bodies)
    for g in cell.cmap.part_geoms:
        assert names[groups[int(g)]] == "part"
    jaw = m.body("mc1/clamp_jaw").id
    seat = m.body("mc1/seat").id
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        if b == jaw:
            assert names[groups[g]] == "clamp"
        elif b == seat:
            assert names[groups[g]] == "fixture"
        elif b == 0:
            assert names[groups[g]] == "floor"
    for g in sorted(next(iter(cell.plant.grippers.values())).tool.pad_geoms):
        assert names[groups[g]] == "gripper"


@pytest.mark.parametrize("sim_s", [12.0])
def test_phases_account_for_every_step(sim_s: float) -> None:
    r = _profile_module().profile("robot_centred", sim_s)
    dt_s = 0.002
    total = round(sim_s / dt_s)
    coasted = round(r["coasted_s"] / dt_s)
    assert sum(p["steps"] for p in r["phases"].values()) == r["steps_stepped"] == total - coasted
    assert sum(p["physics_share"] for p in r["phases"].values()) == pytest.approx(1.0)
    assert r["scans"] == round(sim_s / 0.010)
    for f in r["what_if"].values():   # a part out of collision never adds contacts
        assert f["freed_ncon"] <= f["as_is_ncon"]

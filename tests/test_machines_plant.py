"""A cell with several machining centres, plant and build side: scenario, model, map, program,
signal image, part accounting, quiescence, faults.

References from outside the code under test: MuJoCo's own names, site positions after
`mj_kinematics` and its contact list; the scenario's own numbers. The layouts turn the robot's
base by 45 deg so that every station lies inside J1's +-170 deg (a machine straight behind an
unturned base, at 180 deg, is out of J1's range).
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from cell.build.assemble import device_spec, footprint_corners, polygons_overlap
from cell.build.cellmap import compile_cell
from cell.build.frames import yaw_quat
from cell.build.program import build_program
from cell.errors import ScenarioError
from cell.compose.cell import _watch
from cell.scenario import load
from cell.scenario.events import EventSpec
from cell.signals import SignalImage
from cell.sim.faults import FaultInjector
from cell.sim.plant import Plant
from cell.sim.quiescence import Quiescence
from controllers.sequences import MACHINE_JOBS

HEAD = """
name = "machines_test"
[run]
parts = 0
duration_s = 10.0
[robot]
base_yaw_deg = 45.0
[arrivals]
start_s = 1000.0
"""


def _machine(name: str, xyz: str, yaw_deg: float, machining_time_s: float = 6.0) -> str:
    """A `[[machines]]` table."""
    return (f"[[machines]]\nname = \"{name}\"\nxyz = {xyz}\nyaw_deg = {yaw_deg}\n"
            f"machining_time_s = {machining_time_s}\n")


MC1 = _machine("mc1", "[0.0, -0.80, 0.0]", 90.0)
MC2 = _machine("mc2", "[-0.80, 0.0, 0.0]", 0.0, machining_time_s=0.2)
# A third machine where the pallet stood: the conveyor then comes in from +x, the pallet stands
# between it and mc1.
MC3 = _machine("mc3", "[0.0, 0.80, 0.0]", -90.0) + """
[conveyor]
pick_xyz = [0.62, 0.0, 0.0]
yaw_deg = 180.0
[pallet]
xyz = [0.62, -0.42, 0.0]
yaw_deg = 90.0
"""
SCAN_S = 0.01


def _load(tmp_path: Path, text: str, name: str = "cell.toml"):
    path = tmp_path / name
    path.write_text(text)
    return load(path)


@pytest.fixture(scope="module")
def two(tmp_path_factory):
    scenario = _load(tmp_path_factory.mktemp("two"), HEAD + MC1 + MC2)
    cmap = compile_cell(scenario)
    return scenario, cmap, build_program(scenario, cmap)


def _plant(scenario, cmap) -> tuple[Plant, SignalImage]:
    plant = Plant(cmap, scenario)
    img = SignalImage()
    plant.declare(img)
    return plant, img


def test_machines_load_and_machine_is_the_first(two) -> None:
    scenario, _, _ = two
    assert [mc.name for mc in scenario.all_machines] == ["mc1", "mc2"]
    assert scenario.machine == scenario.machines[0]
    assert scenario.machines[1].machining_time_s == 0.2
    assert load("robot_centred").all_machines == (load("robot_centred").machine,)


def test_cell_map_has_each_machine_by_its_mujoco_names(two) -> None:
    _, cmap, _ = two
    m, A, S, G = (cmap.model, mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_SITE,
                  mujoco.mjtObj.mjOBJ_GEOM)
    assert [mc.name for mc in cmap.machines] == ["mc1", "mc2"]
    for mc in cmap.machines:
        assert mujoco.mj_id2name(m, A, mc.door_act) == f"{mc.name}/door"
        assert mujoco.mj_id2name(m, A, mc.spindle_act) == f"{mc.name}/spindle"
        assert mujoco.mj_id2name(m, S, mc.fixture_site) == f"{mc.name}/fixture"
        assert mujoco.mj_id2name(m, G, mc.lamp_geom) == f"{mc.name}/lamp"
        assert all(m.body(b).name.startswith(f"{mc.name}/") for b in mc.bodies)
    a, b = cmap.machines
    assert not a.bodies & b.bodies
    acts = {a.door_act, b.door_act, a.clamp_act, b.clamp_act, a.spindle_act, b.spindle_act}
    assert len(acts) == 6
    assert cmap.machine_bodies == a.bodies | b.bodies


def test_one_machine_map() -> None:
    cmap = compile_cell(load("robot_centred"))
    (mc,) = cmap.machines
    m = cmap.model
    assert mc.name == "mc1" and m.actuator(mc.door_act).name == "mc1/door"
    assert m.site(mc.fixture_site).name == "mc1/fixture" and m.geom(mc.lamp_geom).name == "mc1/lamp"
    assert mc.bodies == cmap.machine_bodies


def test_machines_stand_where_the_scenario_puts_them(two) -> None:
    scenario, cmap, _ = two
    d = mujoco.MjData(cmap.model)
    mujoco.mj_kinematics(cmap.model, d)
    for spec in scenario.all_machines:
        fixture = d.site(f"{spec.name}/fixture").xpos
        np.testing.assert_allclose(fixture[:2], spec.xyz[:2], atol=1e-12)
        # +x of the machine points out through its door toward the robot at the origin
        out = d.site(f"{spec.name}/approach").xpos - fixture
        assert float(out[:2] @ -fixture[:2]) > 0.0


def test_program_has_each_machines_jobs_points_and_zone(two) -> None:
    _, cmap, program = two
    for mc in ("mc1", "mc2"):
        assert {f"{j}.{mc}" for j in MACHINE_JOBS} <= set(program.jobs)
        points = {f"{p}.{mc}" for p in ("mc_fixture", "mc_above", "mc_approach")}
        assert points <= set(program.points)
    assert not set(MACHINE_JOBS) & set(program.jobs)   # no plain machine job with two machines
    assert set(program.zones) == {"mc1", "mc2"}
    assert [mv.point for mv in program.jobs["load.mc2"].moves] == [
        "mc_approach.mc2@gA", "mc_above.mc2@gA", "mc_fixture.mc2@gA"]


@pytest.mark.parametrize("mc", ["mc1", "mc2"])
def test_taught_points_put_the_tcp_at_each_machine(two, mc: str) -> None:
    """MuJoCo's forward kinematics of each taught joint vector reaches its Cartesian point; the
    fixture point is over the machine's own fixture site, inside its zone, the approach outside."""
    _, cmap, program = two
    m = cmap.model
    d = mujoco.MjData(m)
    tcp = cmap.tools["gA"].tcp_site
    for point in ("mc_fixture", "mc_above", "mc_approach"):
        d.qpos[cmap.robot_qpos] = program.points[f"{point}.{mc}@gA"]
        mujoco.mj_kinematics(m, d)
        np.testing.assert_allclose(d.site_xpos[tcp], program.points[f"{point}.{mc}"][:3, 3],
                                   atol=1e-4)
    d.qpos[cmap.robot_qpos] = program.points[f"mc_fixture.{mc}@gA"]
    mujoco.mj_kinematics(m, d)
    fixture = d.site(f"{mc}/fixture").xpos
    assert np.hypot(*(d.site_xpos[tcp] - fixture)[:2]) < 0.03
    lo, hi = program.zones[mc]
    assert np.all(lo <= fixture) and np.all(fixture <= hi)
    approach = program.points[f"mc_approach.{mc}"][:3, 3]
    assert not (np.all(lo <= approach) and np.all(approach <= hi))


def test_taught_points_touch_no_device(two) -> None:
    """With the doors open (as the plant starts them), MuJoCo finds no contact between the robot
    and any other body at any taught point."""
    _, cmap, program = two
    m = cmap.model
    d = mujoco.MjData(m)
    for mc in cmap.machines:
        d.qpos[m.jnt_qposadr[m.actuator_trnid[mc.door_act, 0]]] = mc.door_range[1]
    touching = []
    for name, q in program.points.items():
        if q.shape != (6,):
            continue
        d.qpos[cmap.robot_qpos] = q
        mujoco.mj_forward(m, d)
        for c in d.contact[:d.ncon]:
            robot = [int(m.geom_bodyid[g]) in cmap.robot_bodies for g in (c.geom1, c.geom2)]
            if robot[0] != robot[1] and c.dist < 0.0:
                touching.append((name, m.geom(c.geom1).name, m.geom(c.geom2).name))
    assert touching == []


def test_three_machines_compile_and_are_reached(tmp_path: Path) -> None:
    scenario = _load(tmp_path, HEAD + MC1 + MC2 + MC3)
    cmap = compile_cell(scenario)
    program = build_program(scenario, cmap)
    assert [mc.name for mc in cmap.machines] == ["mc1", "mc2", "mc3"]
    assert {f"unload.{mc}" for mc in ("mc1", "mc2", "mc3")} <= set(program.jobs)


def test_one_machine_as_a_list_takes_the_names_of_several(tmp_path: Path) -> None:
    """One naming rule for one machine or several: `load.mc1`, `mc_fixture.mc1`."""
    scenario = _load(tmp_path, HEAD + MC1)
    cmap = compile_cell(scenario)
    program = build_program(scenario, cmap)
    assert {f"{j}.mc1" for j in MACHINE_JOBS} <= set(program.jobs)
    assert "mc_fixture.mc1" in program.points
    assert not set(MACHINE_JOBS) & set(program.jobs)


def test_image_has_each_machines_signals(two) -> None:
    scenario, cmap, _ = two
    plant, img = _plant(scenario, cmap)
    for mc in ("mc1", "mc2"):
        for key in ("door_open", "door_closed", "clamp_closed", "clamp_open", "part_present",
                    "spindle_running"):
            assert img.kind(f"{mc}.{key}") == "DI"
        for key, initial in (("door_cmd", True), ("clamp_cmd", False), ("spindle_cmd", False),
                             ("lamp", 0)):
            assert img.kind(f"{mc}.{key}") == "DO" and img[f"{mc}.{key}"] == initial
    # One block per device in composition order: the conveyor, each machine, the pallet, the
    # gripper.
    assert [b.name for b in plant.blocks] == ["cv1", "mc1", "mc2", "pal1", "r1.gA"]


def test_plant_reads_and_drives_each_machine(two) -> None:
    scenario, cmap, _ = two
    plant, img = _plant(scenario, cmap)
    m, d = plant.m, plant.d
    for mc in ("mc1", "mc2"):   # reset opens every door
        assert d.joint(f"{mc}/door").qpos[0] == m.joint(f"{mc}/door").range[1]
    img["mc2.door_cmd"] = False
    img["mc2.spindle_cmd"] = True
    img["mc2.lamp"] = 3
    plant.apply_outputs(0.0, img, SCAN_S)
    assert d.actuator("mc2/door").ctrl[0] == m.joint("mc2/door").range[0]
    assert d.actuator("mc1/door").ctrl[0] == m.joint("mc1/door").range[1]
    assert d.actuator("mc2/spindle").ctrl[0] == m.actuator("mc2/spindle").ctrlrange[1]
    assert d.actuator("mc1/spindle").ctrl[0] == 0.0
    assert tuple(m.geom("mc2/lamp").rgba) == pytest.approx((0.9, 0.1, 0.1, 1.0))
    assert tuple(m.geom("mc1/lamp").rgba) != tuple(m.geom("mc2/lamp").rgba)
    d.joint("mc2/door").qpos[0] = 0.0   # closed
    d.joint("mc2/spindle").qvel[0] = 80.0
    mujoco.mj_forward(m, d)
    plant.read_inputs(img)
    assert img["mc2.door_closed"] and not img["mc2.door_open"] and img["mc2.spindle_running"]
    assert img["mc1.door_open"] and not img["mc1.door_closed"] and not img["mc1.spindle_running"]


def _seat_part(plant: Plant, machine: str):
    """A released raw part resting on `machine`'s fixture (pose from MuJoCo's site position)."""
    part = plant.ledger.release(0.0)
    part.where = "released"
    adr = plant.cmap.part_qpos[part.body]
    plant.d.qpos[adr:adr + 3] = plant.d.site(f"{machine}/fixture").xpos + (0, 0, plant.half[2])
    plant.d.qpos[adr + 3:adr + 7] = (1, 0, 0, 0)
    mujoco.mj_kinematics(plant.m, plant.d)
    return part


def test_a_part_on_mc2s_fixture_is_machined_by_mc2(two) -> None:
    scenario, cmap, _ = two
    plant, img = _plant(scenario, cmap)
    part = _seat_part(plant, "mc2")
    img["mc1.spindle_running"] = img["mc1.clamp_closed"] = True   # the other machine's: no effect
    plant.update_parts(0.0, img, SCAN_S)
    assert part.where == "fixture:mc2" and part.state == "in_process" and part.machining_s == 0.0
    img["mc2.spindle_running"] = img["mc2.clamp_closed"] = True
    scans = round(scenario.machines[1].machining_time_s / SCAN_S)
    for k in range(scans):
        assert not part.machined
        plant.update_parts((k + 1) * SCAN_S, img, SCAN_S)
    assert part.machined and part.where == "fixture:mc2"


def test_one_machine_names_its_fixture_like_several() -> None:
    scenario = load("robot_centred")
    plant, img = _plant(scenario, compile_cell(scenario))
    part = _seat_part(plant, "mc1")
    plant.update_parts(0.0, img, SCAN_S)
    assert part.where == "fixture:mc1"


def test_contact_watch_groups_every_machine(two) -> None:
    _, cmap, _ = two
    mask, names = _watch(cmap)
    m = cmap.model
    for mc in cmap.machines:
        geoms = [g for g in range(m.ngeom) if int(m.geom_bodyid[g]) in mc.bodies]
        assert geoms and all(names[int(mask[g])] == "machine" for g in geoms)


def test_quiescence_lets_every_spindle_turn(two) -> None:
    scenario, cmap, _ = two
    plant, _ = _plant(scenario, cmap)
    quiet = Quiescence(plant, SimpleNamespace(moving=False))
    m, d = plant.m, plant.d
    spindles = [int(m.joint(f"{mc}/spindle").dofadr[0]) for mc in ("mc1", "mc2")]
    assert [quiet._sp_dof] + [dof for dof, _, _ in quiet._more_spindles] == spindles
    d.qvel[:] = 0.0
    d.qacc[:] = 0.0
    d.tree_awake[:] = 1
    d.qvel[spindles] = 80.0
    adrs = [int(m.joint(f"{mc}/spindle").qposadr[0]) for mc in ("mc1", "mc2")]
    # With their twins (the default) both spindles may run up or down during a coast, and the
    # coast steps each alone: at 80 rad/s with the servo commanding 0, they run down.
    assert quiet.use_twins and quiet.still()
    d.qacc[spindles[1]] = -100.0
    assert quiet.still()
    d.qacc[spindles[1]] = 0.0
    angles = d.qpos[adrs].copy()
    quiet.coast(5)
    quiet.flush()
    turned = d.qpos[adrs] - angles
    assert np.all((turned > 0.0) & (turned < 80.0 * 5 * m.opt.timestep))
    assert np.all(d.qvel[spindles] < 80.0)
    # Without them, each spindle coasts held at a steady speed, within its own tolerance.
    quiet.use_twins = False
    d.qvel[spindles] = 80.0
    d.qacc[:] = 0.0
    assert quiet.still()
    (_, _, tol), = quiet._more_spindles
    d.qacc[spindles[1]] = 0.5 * tol
    assert quiet.still()
    d.qacc[spindles[1]] = 2.0 * tol
    assert not quiet.still()
    d.qacc[spindles[1]] = 0.0
    angles = d.qpos[adrs].copy()
    quiet.coast(5)
    turned = d.qpos[adrs] - angles
    np.testing.assert_allclose(turned, 80.0 * 5 * m.opt.timestep, rtol=1e-12)


def test_machine_fault_targets_any_machine(two) -> None:
    scenario, cmap, _ = two
    plant, img = _plant(scenario, cmap)
    for mc in ("mc1", "mc2"):
        img.declare(f"{mc}.fault", "DI", False)
    inj = FaultInjector(plant, [EventSpec(t_s=1.0, kind="machine_fault", target="mc2"),
                                EventSpec(t_s=1.0, kind="machine_fault")], img)
    assert [f.target for f in inj.faults] == ["mc2", "mc1"]
    inj.read(1.5, img)
    assert img["mc2.fault"] and img["mc1.fault"]
    with pytest.raises(ScenarioError, match="machines: mc1, mc2"):
        FaultInjector(plant, [EventSpec(kind="machine_fault", target="mc9")], img)


MACHINE_TABLE = """
[machine]
name = "mc1"
"""
MC2_ON_MC1 = _machine("mc2", "[0.30, -0.80, 0.0]", 90.0)
MC2_ON_PALLET = _machine("mc2", "[0.0, 0.90, 0.0]", -90.0)
MC2_ON_BELT = _machine("mc2", "[0.80, 0.60, 0.0]", 0.0)
MC2_OUT_OF_REACH = _machine("mc2", "[-1.60, 0.0, 0.0]", 0.0)


@pytest.mark.parametrize("text, match", [
    (HEAD + MACHINE_TABLE + MC1, r"machine, machines: expected either \[machine\]"),
    (HEAD + MC1 + MC1, r"machines\[1\]\.name: .*'mc1' \(the name of machines\[0\]\)"),
    ("machines = []\n" + HEAD, "machines: expected at least one"),
])
def test_loader_rejects(tmp_path: Path, text: str, match: str) -> None:
    with pytest.raises(ScenarioError, match=match) as err:
        _load(tmp_path, text)
    assert "\n" not in str(err.value) and str(tmp_path / "cell.toml") in str(err.value)


@pytest.mark.parametrize("text, match", [
    (HEAD + MC1 + MC2_ON_MC1, r"machines\[1\]\.xyz: machine mc2 .* overlaps machine mc1"),
    (HEAD + MC1 + MC2_ON_PALLET, r"machines\[1\]\.xyz: machine mc2 .* overlaps pallet pal1"),
    (HEAD + MC1 + MC2_ON_BELT, r"machines\[1\]\.xyz: machine mc2 .* overlaps conveyor cv1"),
    (HEAD + MC1 + MC2 + "[safety]\nenabled = true\nfence_side_m = 2.0\n",
     r"machines\[0\]\.xyz: machine mc1 .* stands across the safety fence"),
    (HEAD + MC1 + MC2_OUT_OF_REACH,
     r"machines\[1\]\.(xyz|approach_clearance_m): point 'mc_\w+\.mc2' .* out of reach"),
])
def test_layout_rejects(tmp_path: Path, text: str, match: str) -> None:
    scenario = _load(tmp_path, text)
    with pytest.raises(ScenarioError, match=match) as err:
        build_program(scenario, compile_cell(scenario))
    assert "\n" not in str(err.value) and str(tmp_path / "cell.toml") in str(err.value)


def _enclosure_distance_m(xyz2, yaw2_deg: float) -> float:
    """MuJoCo's smallest signed distance between the collision geoms of two machining centres,
    mc1 where the scenarios put it and mc2 at `xyz2`, `yaw2_deg` (capped at 0.1 m)."""
    spec = mujoco.MjSpec()
    for name, xyz, yaw in (("mc1", (0.0, -0.8, 0.0), 90.0), ("mc2", xyz2, yaw2_deg)):
        frame = spec.worldbody.add_frame(pos=list(xyz), quat=yaw_quat(np.radians(yaw)))
        spec.attach(device_spec("machining_centre"), prefix=f"{name}/", frame=frame)
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    geoms = {mc: [g for g in range(m.ngeom) if m.geom_contype[g] and
                  m.body(int(m.geom_bodyid[g])).name.startswith(f"{mc}/")] for mc in ("mc1", "mc2")}
    return min(mujoco.mj_geomDistance(m, d, a, b, 0.1, None)
               for a in geoms["mc1"] for b in geoms["mc2"])


# The footprint is the box around every geom seen from above: the enclosure fills it but for the
# door's 16 mm in front of the front wall beside the door (models/machining_centre/README.md).
# So enclosures that MuJoCo finds intersecting have overlapping footprints, and footprints that
# overlap put the enclosures within twice that strip of each other.
DOOR_STRIP_M = 0.016


@pytest.mark.parametrize("seed", range(4))
def test_footprint_overlap_agrees_with_mujocos_distance(seed: int) -> None:
    rng = np.random.default_rng(seed)
    seen = set()
    for _ in range(12):
        r, a = rng.uniform(0.6, 1.3), rng.uniform(-np.pi, np.pi)
        xyz2 = (r * np.cos(a), -0.8 + r * np.sin(a), 0.0)
        yaw2 = float(rng.uniform(-180.0, 180.0))
        overlap = polygons_overlap(footprint_corners("machining_centre", (0.0, -0.8, 0.0), 90.0),
                                   footprint_corners("machining_centre", xyz2, yaw2))
        dist = _enclosure_distance_m(xyz2, yaw2)
        if dist < 0.0:
            assert overlap
        if dist > 2 * DOOR_STRIP_M + 1e-6:
            assert not overlap
        seen.add(overlap)
    assert seen == {True, False}

"""The gripper block's vacuum switch and holding limit, on the grippers' own test stands.

References: the vacuum switch closes -tau ln(1 - f) after the cup sealed (the closed form of the
first-order build-up, with tau and f read from the model file's custom numerics); the grip force
the block measures from MuJoCo's constraint forces equals m (a - g) of the part in the air, with
the part's acceleration from MuJoCo's own dynamics (mj_rnePostConstraint); a part whose weight
and lift exceed F = dp A drops in a fast lift and is held in a slow one (m (g + a) against dp A
worked by hand below); the README quotes the model's numbers.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.build.assemble import WELD_SOLREF
from cell.build.cellmap import ToolMap
from cell.signals import SignalImage
from cell.sim.blocks.grip_hold import VACUUM_KEYS, GripRating, grip_force_w, grip_rows_force_w
from cell.sim.blocks.gripper import OVERLOAD_REASON, GripperIO
from cell.sim.parts import Part

MODELS_DIR: Path = Path(__file__).resolve().parents[1] / "models"
G = 9.81                 # m/s^2, MuJoCo's default gravity (the scenes keep it)
SCAN_S = 0.010           # the cell's PLC scan
LIFT_M = 0.2
HEAVY_KG = 3.0           # m g = 29.4 N: under 0.8 x 42.4 = 33.9 N at the switch, held still
SLOW_MPS2 = 0.5          # 3.0 x (9.81 + 0.5) = 30.9 N < 33.9 N: held
FAST_MPS2 = 9.81         # 3.0 x (9.81 + 9.81) = 58.9 N > 42.4 N: dropped
RIGS = {"gripper_vacuum": ("cup", ("cup_touch",), None, True, "tcp"),
        "gripper_parallel": ("fingers", ("pad_l", "pad_r"), "finger_pos", False, "tcp")}


class Accounts:
    """The plant's part accounts for one part in pool body 0 (cell.sim.blocks.gripper)."""

    def __init__(self) -> None:
        self.part = Part(id=0, body=0, released_s=0.0)
        self.drops: list[tuple[float, str]] = []
        self.events: list[str] = []

    def part_of_body(self, body: int) -> Part | None:
        return self.part if body == 0 else None

    def picked(self, part: Part, holder: str) -> None:
        part.where = f"robot:{holder}"

    def released(self, part: Part) -> None:
        part.where = "released"

    def dropped(self, t: float, part: Part, holder: str, reason: str) -> None:
        part.where = "dropped"
        self.drops.append((t, reason))

    def log(self, t: float, level: str, kind: str, detail: str) -> None:
        self.events.append(kind)


class Rig:
    """A gripper's scene.xml with a grasp weld to its part, driven by the gripper block."""

    def __init__(self, gripper: str, part_kg: float) -> None:
        spec = mujoco.MjSpec.from_file(str(MODELS_DIR / gripper / "scene.xml"))
        spec.geom("part").mass = part_kg
        spec.add_equality(type=mujoco.mjtEq.mjEQ_WELD, name="gA/hold0", name1="gA/gripper",
                          name2="part", objtype=mujoco.mjtObj.mjOBJ_BODY, active=False,
                          solref=list(WELD_SOLREF))
        m = spec.compile()
        d = mujoco.MjData(m)
        if m.nkey:
            mujoco.mj_resetDataKeyframe(m, d, m.key("open").id)
        act_name, sensors, position, vacuum, tcp = RIGS[gripper]
        act = m.actuator("gA/" + act_name).id
        lo, hi = m.actuator_ctrlrange[act]
        pad_bodies = {m.site_bodyid[m.sensor_objid[m.sensor("gA/" + s).id]] for s in sensors}
        self.tool = ToolMap(
            name="gA", tcp_site=m.site("gA/" + tcp).id, actuator=act,
            sensor_adr=tuple(int(m.sensor_adr[m.sensor("gA/" + s).id]) for s in sensors),
            position_adr=int(m.sensor_adr[m.sensor("gA/" + position).id]) if position else None,
            vacuum=vacuum, palm_body=m.body("gA/gripper").id, welds=np.array([m.equality("gA/hold0").id]),
            ctrl_open=float(lo if vacuum else hi), ctrl_closed=float(hi if vacuum else lo),
            pad_geoms=frozenset(g for g in range(m.ngeom) if m.geom_bodyid[g] in pad_bodies))
        self.m, self.d = m, d
        self.part_body = m.body("part").id
        self.part_dof = int(m.jnt_dofadr[m.joint("part").id])
        self.accounts = Accounts()
        self.block = GripperIO("r1", self.tool, m, d, np.array([self.part_body]),
                               np.array([m.geom("part").id]), 0.12, self.accounts)
        self.image = SignalImage()
        self.block.declare(self.image)
        self.block.reset()
        self.lift_ref = 0.0
        mujoco.mj_step(m, d, nstep=100)   # the part settles on the table
        self.z0 = self.part_z()

    def part_z(self) -> float:
        return float(self.d.xpos[self.part_body, 2])

    def scan(self, close: bool, on_scan=None) -> None:
        """One PLC scan: inputs, the close command, outputs, then the physics until the next."""
        t = float(self.d.time)
        self.image.set_time(t)
        self.block.read(t, self.image)
        self.image["r1.gA.close"] = close
        self.block.write(t, self.image, SCAN_S)
        if on_scan is not None:
            on_scan()
        self.d.ctrl[self.m.actuator("lift").id] = self.lift_ref
        mujoco.mj_step(self.m, self.d, nstep=round(SCAN_S / self.m.opt.timestep))

    def hold(self, duration_s: float, on_scan=None) -> None:
        for _ in range(round(duration_s / SCAN_S)):
            self.scan(True, on_scan)

    def lift(self, accel_mps2: float, on_scan=None) -> None:
        """Raise the stand `LIFT_M` with a bang-bang profile of `accel_mps2`, gripper closed."""
        t_total = 2.0 * math.sqrt(LIFT_M / accel_mps2)
        t0 = float(self.d.time)
        while float(self.d.time) - t0 < t_total + 0.3:
            t = float(self.d.time) - t0
            if t < t_total / 2:
                self.lift_ref = 0.5 * accel_mps2 * t * t
            elif t < t_total:
                self.lift_ref = LIFT_M - 0.5 * accel_mps2 * (t_total - t) ** 2
            else:
                self.lift_ref = LIFT_M
            self.scan(True, on_scan)


def _numeric(m: mujoco.MjModel, key: str) -> float:
    return float(m.numeric("gA/" + key).data[0])


def test_the_vacuum_switch_closes_after_the_build_up_to_its_set_point() -> None:
    rig = Rig("gripper_vacuum", 0.2)
    tau, fraction = _numeric(rig.m, "vacuum_tau_s"), _numeric(rig.m, "vacuum_switch_fraction")
    sealed, switched, t_close = None, None, float(rig.d.time)
    for _ in range(100):
        rig.scan(True)
        if sealed is None and rig.block.sealed_at is not None:
            sealed = rig.block.sealed_at
        rig.block.read(float(rig.d.time), rig.image)
        if rig.image["r1.gA.grasp_ok"]:
            switched = float(rig.d.time) - SCAN_S   # the scan that welded
            break
    assert sealed is not None and switched is not None
    expected = -tau * math.log(1.0 - fraction)          # 0.193 s for tau 0.12 s, f 0.8
    assert expected <= switched - sealed < expected + SCAN_S + 1e-9
    assert sealed - t_close < 0.05                      # the cup seals within its close ramp


@pytest.mark.parametrize("gripper", sorted(RIGS))
def test_the_grip_force_is_mujocos_constraint_force_on_the_part(gripper: str) -> None:
    """In the air the gripper alone holds the part: its force on it (MuJoCo's qfrc_constraint,
    and the same from the weld's and pad contacts' efc rows) is m (a - g), with a from MuJoCo's
    own dynamics; hanging still the load is the part's weight."""
    rig = Rig(gripper, 0.5)
    rig.hold(0.6)
    assert rig.block.held is rig.accounts.part
    mass = float(rig.m.body_mass[rig.part_body])
    errors = []

    def compare() -> None:
        if rig.d.ncon and np.any(rig.d.contact.geom[:rig.d.ncon] == rig.m.geom("table").id):
            return   # still on the table: the table carries part of it
        m, d = rig.m, rig.d
        mujoco.mj_forward(m, d)   # constraint forces and accelerations of one and the same state
        args = (m, d, int(rig.tool.welds[0]), rig.part_dof, m.geom("part").id,
                rig.block._pad_mask)
        force = grip_force_w(*args)
        np.testing.assert_allclose(grip_rows_force_w(*args), force, atol=1e-6 * mass * G)
        mujoco.mj_rnePostConstraint(m, d)
        acc = np.zeros(6)
        mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_BODY, rig.part_body, acc, 0)
        errors.append(float(np.linalg.norm(force - mass * acc[3:])))   # acc[3:] = a - g

    rig.lift(0.5 * G, compare)
    assert len(errors) > 20
    assert max(errors) < 0.02 * mass * G
    rig.hold(0.3)
    assert rig.block.load_n == pytest.approx(mass * G, rel=0.02)


@pytest.mark.parametrize("accel_mps2, held", [(SLOW_MPS2, True), (FAST_MPS2, False)])
def test_a_part_too_heavy_for_the_cup_drops_in_a_fast_lift_and_is_held_in_a_slow_one(
        accel_mps2: float, held: bool) -> None:
    rig = Rig("gripper_vacuum", HEAVY_KG)
    rating = GripRating.of(rig.m, rig.tool)
    assert HEAVY_KG * (G + SLOW_MPS2) < rating.switch_fraction * rating.capacity_n(
        rating.full_vacuum_pa) < HEAVY_KG * (G + FAST_MPS2)
    rig.hold(0.6)                          # sealed, switched, the vacuum near full
    assert rig.block.held is rig.accounts.part
    rig.lift(accel_mps2)
    rig.hold(0.5)                          # a dropped part has fallen back on the table
    if held:
        assert rig.accounts.drops == [] and rig.block.held is rig.accounts.part
        assert rig.part_z() - rig.z0 == pytest.approx(LIFT_M, abs=5e-3)
    else:
        assert [reason for _, reason in rig.accounts.drops] == [OVERLOAD_REASON]
        assert "grasp_overload" in rig.accounts.events
        assert rig.block.held is None and not rig.image["r1.gA.grasp_ok"]
        assert rig.part_z() == pytest.approx(rig.z0, abs=2e-3)


def test_the_cup_rating_is_the_adhesion_gain_and_the_readme_quotes_the_model() -> None:
    rig = Rig("gripper_vacuum", 0.2)
    rating = GripRating.of(rig.m, rig.tool)
    gain = float(rig.m.actuator_gainprm[rig.tool.actuator, 0])
    assert rating.capacity_n(rating.full_vacuum_pa) == pytest.approx(gain, rel=1e-3)
    readme = (MODELS_DIR / "gripper_vacuum" / "README.md").read_text()
    for key in VACUUM_KEYS:
        row = re.search(rf"^\|\s*`{key}`\s*\|\s*([0-9.]+)", readme, re.MULTILINE)
        assert row is not None, key
        assert float(row.group(1)) == _numeric(rig.m, key)


def test_the_friction_grip_rating_is_mu_times_pads_times_force_limit() -> None:
    rig = Rig("gripper_parallel", 0.2)
    rating = GripRating.of(rig.m, rig.tool)
    assert rating.capacity_n() == pytest.approx(1.0 * 2 * 60.0)   # gripper_parallel README


def test_in_the_cell_an_overloaded_cup_drops_the_part_and_it_is_scrapped_as_grasp_overload(
        ) -> None:
    """A 2 kg part on the vacuum cell's cup at full robot speed: m (g + a) passes dp A = 42.4 N in
    the first transfer move (held at 0.3 of the speed, measured: peak 0.86 of the capacity)."""
    import dataclasses

    from cell.runner import build_cell, scenario_with
    from cell.scenario import load

    sc = scenario_with(load("robot_centred_vacuum"), 1, 10.0, None)
    sc = dataclasses.replace(sc, part=dataclasses.replace(sc.part, mass_kg=2.0))
    cell = build_cell(sc)
    cell.sim.advance(10.0)
    part = cell.plant.ledger.parts[0]
    assert part.scrap_reason == OVERLOAD_REASON
    kinds = [e["kind"] for e in cell.events]
    assert kinds.index("grasp_overload") < kinds.index("part_dropped") < kinds.index("part_scrapped")
    assert cell.image["alarm.part_dropped"]

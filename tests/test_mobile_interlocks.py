"""The rail interlocks of the mobile cell (scenarios/mobile_rail.toml): the robot program waits
for `tr1.in_position` and `tr1.zone.<station>` before its work at a station.

References: MuJoCo's own state (the carriage's slide joint qpos and qvel when a station's
approach starts) against the rail's in-position window (1 mm, still below 1 mm/s), the track
positions of the scenario's stations, and the robot controller driven by hand (no MuJoCo).
"""

from __future__ import annotations

import numpy as np
import pytest

from cell.runner import build_cell, run_cell
from cell.scenario import load
from cell.sequence import describe_sequence

NAME = "mobile_rail"
RUN_S = 70.0            # the first parts through all three machines
IN_POSITION_M = 0.001   # the rail's in-position window (cell.sim.blocks.rail)
STILL_MPS = 0.001       # and the carriage still


class _Watch:
    """The robot's servo, noting MuJoCo's carriage state whenever a move with WAITs starts."""

    def __init__(self, robot, d, qpos: int, dof: int) -> None:
        self.robot, self.d, self.qpos, self.dof = robot, d, qpos, dof
        self.starts: list[tuple[str, float, float, float]] = []

    def __getattr__(self, name):
        return getattr(self.robot, name)

    def servo(self, t, q):
        r = self.robot
        before = (r.job, r.move_index, r.scaler.s)
        out = r.servo(t, q)
        if r.plans and r.move_index < len(r.plans) and before[:2] == (r.job, r.move_index) \
                and before[2] == 0.0 and r.scaler.s > 0.0:
            plan = r.plans[r.move_index]
            if plan.move.wait_for:
                self.starts.append((plan.move.wait_for[1], float(plan.trajectory.q_start[0]),
                                    float(self.d.qpos[self.qpos]), float(self.d.qvel[self.dof])))
        return out


@pytest.fixture(scope="module")
def run() -> dict:
    scenario = load(NAME)
    cell = build_cell(scenario)
    m, d, rail = cell.plant.m, cell.plant.d, cell.cmap.rails[0]
    watch = _Watch(cell.robot, d, rail.qpos_adr, int(m.jnt_dofadr[m.actuator_trnid[rail.act, 0]]))
    cell.sim.robot = watch
    report = run_cell(cell, 0, RUN_S)
    return {"cell": cell, "scenario": scenario, "report": report, "starts": watch.starts}


def test_no_station_approach_starts_with_the_carriage_out_of_position(run):
    starts = run["starts"]
    zones = {z for z, *_ in starts}
    assert {"tr1.zone.cv1", "tr1.zone.pal1", "tr1.zone.mc1", "tr1.zone.mc2",
            "tr1.zone.mc3"} <= zones                     # every station was worked at
    for zone, target, qpos, qvel in starts:
        assert abs(qpos - target) <= IN_POSITION_M, zone
        assert abs(qvel) <= STILL_MPS, zone


def test_each_station_is_worked_at_its_place_on_the_track(run):
    x0 = run["scenario"].rail.start_xy[0]
    for mc in run["scenario"].all_machines:
        at = [qpos for zone, _, qpos, _ in run["starts"] if zone == f"tr1.zone.{mc.name}"]
        assert at and np.allclose(at, mc.xyz[0] - x0, atol=0.002)   # the machine's x on the track


def test_the_waits_are_named_in_the_report(run):
    waits = run["report"]["interlock_waits_s"]
    assert waits["tr1.in_position"] > 0.0        # the carriage settles after each travel
    for st in ("cv1", "pal1", "mc1", "mc2", "mc3"):
        assert f"tr1.zone.{st}" in waits


def test_workcell_sequence_shows_the_waits():
    text = describe_sequence(NAME)
    for st in ("mc1", "mc2", "mc3", "cv1", "pal1"):
        assert f"wait    tr1.in_position and tr1.zone.{st}" in text


def test_the_robot_holds_a_move_until_its_interlocks_are_seen_on():
    rc = build_cell(load(NAME)).robot
    rc.servo(0.0, rc.q_setpoint)
    rc.start_job("pick")
    t = 0.0
    while rc.move_index == 0:               # the travel to the pick, followed exactly
        t += 0.004
        rc.servo(t, rc.q_setpoint)
    held = rc.q_setpoint.copy()
    for _ in range(50):                     # no scan has seen the inputs: held at the start
        t += 0.004
        assert np.array_equal(rc.servo(t, held), held)
    rc.interlocks.read({**{s: False for s in rc.interlocks.signals}, "tr1.in_position": True})
    t += 0.004
    assert np.array_equal(rc.servo(t, held), held)      # the zone is still off
    rc.interlocks.read({s: True for s in rc.interlocks.signals})
    t += 0.004
    assert not np.array_equal(rc.servo(t, held), held)  # both on: the approach starts
    assert rc.interlock_waits_s()["tr1.zone.cv1"] > 0.0


def test_a_wait_longer_than_the_job_timeout_is_a_fault():
    rc = build_cell(load(NAME)).robot
    rc.servo(0.0, rc.q_setpoint)
    rc.start_job("pick")
    t = 0.0
    while rc.move_index == 0:
        t += 0.004
        rc.servo(t, rc.q_setpoint)
    while not rc.fault and t < rc.timeout_s + 1.0:
        t += 0.004
        rc.servo(t, rc.q_setpoint)
    assert rc.fault and rc.fault_reason.startswith("interlock:")
    assert "tr1.in_position" in rc.fault_reason and not rc.moving

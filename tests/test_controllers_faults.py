"""Fault paths of the cell controller against the fake plant: timeouts, retries, drops, faults.

Each test injects one fault into the fake plant (tests/fakeplant.py) or forces a sensor (the
harness's force table) and checks, from the signal image and the plant's own record: the named
alarm is raised when the fault becomes detectable (within a scan or two, or after the stated
timeout / debounce), the cell does not act on the faulty signal, it recovers once the fault is gone
and finishes parts again, with every part accounted for and no physical violation.
"""

from __future__ import annotations

import pytest

from cell.fault_report import faults_figures, merge
from controllers.fault_config import FaultConfig
from controllers.conveyor import EYE_CLEAR_RESTART_S
from controllers.machine import MACHINE_TIMEOUTS_S
from fakeplant import FakeTimes
from harness import SCAN_S, Force, Harness

TOL_S = 3 * SCAN_S  # detection latency: the plant's step, the controllers' scan, rounding


def _alarm_times(h: Harness, name: str) -> list[tuple[float, bool]]:
    sig = f"alarm.{name}"
    return [(t, bool(v)) for t, n, v in h.image.changes if n == sig]


def _first_change(h: Harness, name: str, value: object, after: float = 0.0) -> float:
    return next(t for t, n, v in h.image.changes if n == name and v == value and t >= after)


def _accounted(h: Harness) -> None:
    """Every released part is on the conveyor, in the cell, on a pallet or dropped, once."""
    p = h.plant
    in_cell = {g.holding.pid for g in p.grippers.values() if g.holding is not None}
    in_cell |= {p.fixture.pid} if p.fixture is not None else set()
    conveyor = [q.pid for q in p.queue] + ([p.at_pick.pid] if p.at_pick is not None else [])
    done = [q.pid for q in p.slots if q is not None] + [q.pid for x in p.pallets_done for q in x]
    dropped = [q.pid for q in p.dropped]
    assert sorted([*in_cell, *conveyor, *done, *dropped]) == list(range(p.parts_released()))


@pytest.mark.parametrize("variant", ["single", "double"])
def test_a_normal_run_raises_no_alarm(variant: str) -> None:
    h = Harness(variant)
    h.run_for(120.0)
    assert h.cell.places >= 5
    assert h.cell.faults.alarms.records == []
    assert h.cell.faults.halted == [] and h.cell.faults.episodes == []


@pytest.mark.parametrize("misses", [1, 2])
def test_a_missed_grasp_is_retried(misses: int) -> None:
    h = Harness()
    assert h.run_until(lambda x: x.cell.state == "picking", 30.0)
    h.plant.miss_grasps = misses
    t0 = h.t
    assert h.run_until(lambda x: x.cell.picks == 1, t0 + 20.0)
    sup = h.cell.faults
    assert sup.retries_total == misses and sup.alarms.records == []
    closes = [t for t, n, v in h.image.changes if n == "r1.gA.close" and v is True and t >= t0]
    assert len(closes) == misses + 1
    # each retry: the grasp timeout after the close, then the gripper opens again
    gaps = [b - a for a, b in zip(closes, closes[1:])]
    ft = FakeTimes()
    for gap in gaps:
        assert FaultConfig().grasp_timeout_s + ft.gripper_s <= gap <= (
            FaultConfig().grasp_timeout_s + ft.gripper_s + TOL_S)
    assert h.run_until(lambda x: x.cell.places >= 2, h.t + 60.0)
    assert h.plant.violations == []
    _accounted(h)


@pytest.mark.parametrize("with_reset_button", [False, True])
def test_a_grasp_missed_every_retry_alarms_and_waits_for_reset(with_reset_button: bool) -> None:
    h = Harness()
    if with_reset_button:
        h.image.declare("safety.reset", "DI", False)
    assert h.run_until(lambda x: x.cell.state == "picking", 30.0)
    retries = FaultConfig().grasp_retries
    h.plant.miss_grasps = retries + 1
    assert h.run_until(lambda x: x.cell.state == "grasp_fault", h.t + 20.0)
    sup = h.cell.faults
    (t_on, on), = _alarm_times(h, "grasp_failed")
    assert on and sup.retries_total == retries
    last_close = max(t for t, n, v in h.image.changes if n == "r1.gA.close" and v is True)
    assert last_close + FaultConfig().grasp_timeout_s <= t_on <= (
        last_close + FaultConfig().grasp_timeout_s + TOL_S)
    if with_reset_button:  # no automatic recovery: it waits until reset is pressed
        h.run_for(FaultConfig().auto_recover_s + 2.0)
        assert h.cell.state == "grasp_fault"
        t_reset = h.t
        h.forcer.forces.append(Force("safety.reset", True, t_reset, t_reset + 0.2))
        assert h.run_until(lambda x: x.cell.state != "grasp_fault", t_reset + 0.1)
    else:
        assert h.run_until(lambda x: x.cell.state != "grasp_fault", t_on + 6.0)
        assert h.t - t_on == pytest.approx(FaultConfig().auto_recover_s, abs=TOL_S)
    assert not sup.alarms.active("grasp_failed")
    assert h.run_until(lambda x: x.cell.places >= 1, h.t + 60.0)
    assert h.plant.violations == []


# (variant, state in which the part is lost, gripper, the retract the recovery runs first)
DROPS = [
    ("single", "pick_retracting", "gA", None),
    ("single", "loading", "gA", "load_retract.mc1"),
    ("single", "unload_retracting", "gA", None),
    ("single", "placing", "gA", "place_retract.0"),
    ("double", "to_machine", "gA", None),
    ("double", "placing", "gB", "place_retract.0"),
]


@pytest.mark.parametrize(("variant", "state", "gripper", "retract"), DROPS,
                         ids=lambda v: str(v))
def test_a_part_dropped_in_transfer_stops_the_robot_and_the_cell_recovers(
        variant: str, state: str, gripper: str, retract: str | None) -> None:
    h = Harness(variant)
    assert h.run_until(lambda x: x.cell.state == state, 80.0), f"never reached {state}"
    h.step()  # the job of the state has started
    t_drop = h.t
    lost = h.plant.drop(gripper)
    assert lost is not None
    h.step()
    sup = h.cell.faults
    assert h.cell.state == "drop_stopped"
    assert h.image["r1.stop"] is True and h.image["alarm.part_dropped"] is True
    (t_on, _), = _alarm_times(h, "part_dropped")
    assert t_drop <= t_on <= t_drop + TOL_S
    # protective stop: the robot holds its job until the reset (automatic here)
    busy_at_stop = h.plant.busy
    assert h.run_until(lambda x: x.cell.state != "drop_stopped", t_on + 10.0)
    assert h.t - t_on == pytest.approx(FaultConfig().auto_recover_s, abs=TOL_S)
    if busy_at_stop:
        assert h.plant.stopped_s == pytest.approx(FaultConfig().auto_recover_s, abs=TOL_S)
    assert h.image["r1.stop"] is False
    places = h.cell.places
    assert h.run_until(lambda x: x.cell.places >= places + 2, h.t + 90.0)
    jobs = [v for t, n, v in h.image.changes if n == "r1.job" and t >= t_on]
    expected = ([retract] if retract else []) + ["home"]
    assert jobs[:len(expected)] == expected
    assert h.plant.violations == []
    assert sup.drops == 1 and [p.pid for p in h.plant.dropped] == [lost.pid]
    _accounted(h)
    (t0, t1, _), = sup.episodes
    assert t0 == pytest.approx(t_on) and t1 is not None and t1 > t0 + FaultConfig().auto_recover_s


@pytest.mark.parametrize("when", ["machining", "empty"])
def test_a_machine_fault_makes_the_cell_wait_then_continue(when: str) -> None:
    h = Harness(machining_time_s=8.0)
    assert h.run_until(lambda x: x.machine.state == when and x.t > 1.0, 60.0)
    t_on, hold = h.t + 0.5, 6.0
    h.forcer.forces.append(Force("mc1.fault", True, t_on, t_on + hold))
    jobs_before = h.cell.jobs.jobs_started
    h.run_for(0.5 + 2 * SCAN_S)
    assert h.machine.state == "fault" and h.image["mc1.lamp"] == 3
    h.run_for(hold - 1.0)
    assert h.machine.state == "fault"
    t_raise, _ = _alarm_times(h, "machine_fault")[0]
    assert t_on <= t_raise <= t_on + TOL_S
    # the robot may finish what it was doing, but starts nothing that needs the machine
    started = [v for t, n, v in h.image.changes if n == "r1.job" and t > t_on + 3.0]
    assert all(v not in ("load.mc1", "unload.mc1") for v in started)
    assert h.cell.jobs.jobs_started - jobs_before <= 3
    assert h.run_until(lambda x: not x.cell.faults.alarms.active("machine_fault"), t_on + hold + 1)
    (_, on), (t_clear, off) = _alarm_times(h, "machine_fault")
    assert on and not off and t_on + hold <= t_clear <= t_on + hold + TOL_S
    places = h.cell.places
    assert h.run_until(lambda x: x.cell.places >= places + 2, h.t + 80.0)
    assert h.plant.violations == []
    lost = sum((t1 or h.t) - t0 for t0, t1, _ in h.cell.faults.halted)
    assert 0.0 < lost <= hold + TOL_S


def test_stuck_photo_eye_blocks_the_pick_and_alarms() -> None:
    h = Harness(arrivals=[0.0 + 3.0 * i for i in range(60)])
    assert h.run_until(lambda x: x.cell.state == "grasping", 30.0)
    t_on, hold = h.t, 40.0
    h.forcer.forces.append(Force("cv1.part_present", True, t_on, t_on + hold))
    assert h.run_until(lambda x: x.cell.picks == 1, t_on + 2.0)
    h.run_for(2.0)
    t_retract = _first_change(h, "r1.job", "pick_retract")
    t_lifted = _first_change(h, "r1.done", True, after=t_retract + 2 * SCAN_S)
    (t_raise, on), = _alarm_times(h, "pick_eye_stuck")
    assert on and t_lifted + FaultConfig().debounce_s - SCAN_S <= t_raise <= (
        t_lifted + FaultConfig().debounce_s + TOL_S)
    # back at the pick the cell waits at the plausibility interlock: no grasp at a phantom part
    assert h.run_until(lambda x: x.cell.sm.waiting_for == "pick_plausible", t_on + hold)
    t_wait = h.t
    h.run_for(t_on + hold - t_wait - 2 * SCAN_S)
    closes = [t for t, n, v in h.image.changes if n == "r1.gA.close" and v is True and t > t_wait]
    assert closes == [] and h.cell.picks == 1
    assert h.cell.interlock_waits_s()["pick_plausible"] >= t_on + hold - t_wait - 4 * SCAN_S
    assert h.run_until(lambda x: x.cell.picks == 2, t_on + hold + 10.0)
    assert not h.cell.faults.alarms.active("pick_eye_stuck")
    assert h.run_until(lambda x: x.cell.places >= 2, h.t + 60.0)
    assert h.plant.violations == []


# (signal forced, value, state to reach first, alarm)
PLAUSIBILITY = [
    ("mc1.part_present", True, "placing", "fixture_part_after_unload"),
    ("mc1.clamp_closed", True, "homing", "clamp_switches_both_on"),
    ("mc1.clamp_closed", True, "homing", "clamp_closed_without_part"),
    ("mc1.part_present", False, "to_machine", "clamp_closed_without_part"),
]


@pytest.mark.parametrize(("signal", "value", "state", "alarm"), PLAUSIBILITY,
                         ids=lambda v: str(v))
def test_implausible_sensors_raise_their_alarm(signal: str, value: bool, state: str,
                                               alarm: str) -> None:
    h = Harness()
    assert h.run_until(lambda x: x.cell.state == state, 60.0)
    t_on, hold = h.t, 2.0
    h.forcer.forces.append(Force(signal, value, t_on, t_on + hold))
    h.run_for(hold + 3 * SCAN_S)
    (t_raise, on), (t_clear, off) = _alarm_times(h, alarm)
    debounce = FaultConfig().debounce_s
    assert on and t_on + debounce - SCAN_S <= t_raise <= t_on + debounce + TOL_S
    assert not off and t_on + hold - SCAN_S <= t_clear <= t_on + hold + TOL_S
    places = h.cell.places
    assert h.run_until(lambda x: x.cell.places >= places + 1, h.t + 60.0)


def test_a_conveyor_jam_raises_the_part_present_timeout() -> None:
    h = Harness()
    h.plant.jammed = True
    timeout = FaultConfig().timeout_s("raw_part_present")
    assert timeout is not None
    h.run_for(timeout + 5.0)
    (t_raise, on), = _alarm_times(h, "raw_part_present_timeout")
    t_wait = _first_change(h, "cell.waiting_for", "raw_part_present")
    assert t_wait + timeout <= t_raise <= t_wait + timeout + TOL_S
    assert h.image["cv1.run"] is True  # the belt is commanded on: it is the jam
    h.plant.jammed = False
    assert h.run_until(lambda x: x.cell.picks == 1, h.t + FakeTimes().travel_s + 5.0)
    assert not h.cell.faults.alarms.active("raw_part_present_timeout")


def test_the_belt_restarts_when_the_eye_stays_clear_without_a_pick() -> None:
    h = Harness()
    assert h.run_until(lambda x: x.image["cv1.state"] == "holding", 30.0)
    h.plant.at_pick = None  # the part is taken off by hand
    t0 = h.t
    assert h.run_until(lambda x: x.image["cv1.run"] is True, t0 + 5.0)
    assert h.t - t0 == pytest.approx(EYE_CLEAR_RESTART_S, abs=TOL_S)


def test_the_machine_follows_its_fault_input() -> None:
    h = Harness()
    assert h.run_until(lambda x: x.machine.state == "machining", 60.0)
    h.forcer.forces.append(Force("mc1.fault", True, h.t, h.t + 1.0))
    h.step()
    assert h.machine.state == "fault" and h.image["mc1.alarm"] is True
    assert h.image["mc1.spindle_cmd"] is False
    h.run_for(1.0 + 2 * SCAN_S)
    assert h.machine.state != "fault" and h.image["mc1.alarm"] is False
    assert h.machine.faults_seen == 1
    assert h.run_until(lambda x: x.machine.cycles_completed == 1, h.t + 20.0)


def test_fault_figures_against_a_hand_count() -> None:
    alarms = [{"name": "a", "t_on": 0.0, "duration_s": 10.0},
              {"name": "b", "t_on": 5.0, "duration_s": 10.0},
              {"name": "a", "t_on": 30.0, "duration_s": 10.0}]
    halted = [{"t_start": 2.0, "duration_s": 4.0}, {"t_start": 32.0, "duration_s": 1.0}]
    f = faults_figures(alarms, [], halted, 100.0, 10)
    assert f["failures"] == 2 and f["time_to_restore_s"] == 25.0
    assert f["mtbf_s"] == (100.0 - 25.0) / 2 and f["mttr_s"] == 12.5
    assert f["time_lost_s"] == 5.0
    assert f["throughput_without_fault_losses_per_hour"] == pytest.approx(10 / 95.0 * 3600.0)
    assert f["alarm_time_by_name_s"] == {"a": 20.0, "b": 10.0}
    assert faults_figures([], [], [], 100.0, 10)["mtbf_s"] is None
    assert merge([(3.0, 4.0), (0.0, 1.0), (0.5, 2.0)]) == [(0.0, 2.0), (3.0, 4.0)]


def test_a_failed_door_switch_raises_the_machine_timeout() -> None:
    h = Harness()
    assert h.run_until(lambda x: x.machine.state == "door_closing", 60.0)
    t_on, hold = h.t, 12.0
    h.forcer.forces.append(Force("mc1.door_closed", False, t_on, t_on + hold))
    assert h.run_until(lambda x: x.cell.faults.alarms.active("machine_timeout"), t_on + hold)
    t_door = t_on + FakeTimes().door_s  # the door is physically closed from here on
    assert t_on + MACHINE_TIMEOUTS_S["door_closed"] - SCAN_S <= h.t <= (
        t_on + MACHINE_TIMEOUTS_S["door_closed"] + TOL_S)
    assert h.image["mc1.wait_alarm"] == "door_closed" and h.image["mc1.spindle_cmd"] is False
    assert h.t > t_door
    # the cell does not pile a timeout of its own on the machine's alarm
    h.run_for(t_on + hold - h.t - SCAN_S)
    assert [r.name for r in h.cell.faults.alarms.records] == ["machine_timeout"]
    assert h.run_until(lambda x: not x.cell.faults.alarms.active("machine_timeout"),
                       t_on + hold + TOL_S)
    places = h.cell.places
    assert h.run_until(lambda x: x.cell.places >= places + 1, h.t + 60.0)
    assert h.plant.violations == []

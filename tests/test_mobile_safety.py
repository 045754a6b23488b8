"""Safety of the mobile cell around its whole track (scenarios/mobile_rail_safety.toml).

References: MuJoCo's own state at every physics step (the carriage's slide joint qvel, the TCP
site's velocity from mj_objectVelocity, the operator's pelvis site), the compiled model's geoms
(fence posts, mats, the curtain's beam sites) against the track's end sites and arm6's reach
added up by hand from models/arm6/dh.toml, ISO 13855's S = K T + C worked by hand, ISO 10218-1's
250 mm/s, and the part ledger's accounting.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from cli_helpers import check_edited_scenario
from cell.runner import build_cell, run_cell
from cell.scenario import load
from cell.scenario.events import EventSpec

NAME = "mobile_rail_safety"
RUN_S = 34.0             # the walk, the stop, the reset and the carriage's travel after it
STANDSTILL_MPS = 0.001   # stopped: below 1 mm/s (ISO 10218-1 Annex B practice)
REDUCED_MPS = 0.25       # ISO 10218-1 5.6 reduced speed
RAMP_S = 0.3             # the path rate's ramp to the reduced rate (at most 0.25 s) and a scan
# arm6's reach from J1's axis (models/arm6/dh.toml): a1 + a2 + |(a3, d4)| + d6, m.
ARM_REACH_M = 0.05 + 0.45 + math.hypot(0.04, 0.42) + 0.08


def _record(scenario, run_s: float) -> dict:
    """Run `scenario` for `run_s`, recording MuJoCo's carriage, TCP and operator every step."""
    cell = build_cell(scenario)
    m, d = cell.plant.m, cell.plant.d
    track = cell.cmap.rails[0]
    dof = int(m.jnt_dofadr[m.actuator_trnid[track.act, 0]])
    tcp, pelvis = m.site("r1/tcp").id, m.site("op1/pelvis").id
    rows: list[tuple[float, ...]] = []
    states: list[str] = []
    v6 = np.zeros(6)

    def step(model, data, nstep=1):   # one physics step at a time, each one recorded
        for _ in range(nstep):
            mujoco.mj_step(model, data)
            mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, tcp, v6, 0)
            rows.append((data.time, data.qpos[track.qpos_adr], data.qvel[dof],
                         float(np.linalg.norm(v6[3:])), *data.site_xpos[pelvis][:2],
                         float(cell.image["safety.curtain_clear"])))
            states.append(str(cell.image["safety.state"]))

    cell.sim.step_fn = step
    report = run_cell(cell, 0, run_s)
    return {"cell": cell, "scenario": scenario, "report": report,
            "rows": np.array(rows), "states": np.array(states)}


@pytest.fixture(scope="module")
def run() -> dict:
    return _record(load(NAME), RUN_S)


def _still_after(rows: np.ndarray, k: int, until: int) -> int:
    """The first step after `k` from which carriage and TCP stay below 1 mm/s up to `until`."""
    moving = (np.abs(rows[k:until, 2]) >= STANDSTILL_MPS) | (rows[k:until, 3] >= STANDSTILL_MPS)
    return k + int(np.nonzero(moving)[0].max()) + 1


def _trip(run) -> int:
    """Index of the first step with the light curtain broken."""
    return int(np.argmax(run["rows"][:, 6] == 0.0))


def test_the_intrusion_is_at_the_far_end_and_trips_the_curtain(run):
    rows, sc = run["rows"], run["scenario"]
    k = _trip(run)
    assert rows[k, 6] == 0.0
    end_x = sc.rail.start_xy[0] + sc.rail.length_m
    assert rows[k, 4] > end_x + ARM_REACH_M        # beyond the far end's reach, not at the entry
    assert sc.safety.gate_side == "-x" and sc.safety.curtain_side == "+x"
    assert run["states"][k + 5 * 2] == "protective_stop"   # within a scan (5 steps of 2 ms) or two


def test_robot_and_carriage_stop_within_the_stopping_time(run):
    rows, states = run["rows"], run["states"]
    k = _trip(run)
    assert abs(rows[k, 2]) > 0.05          # the carriage was travelling when the curtain broke
    t_trip = rows[k, 0]
    reset = k + int(np.argmax(states[k:] == "normal"))
    last = _still_after(rows, k, reset) - 1
    stop_s = rows[last + 1, 0] - t_trip
    t_iso = run["report"]["safety"]["iso13855"]["stopping_time_s"]
    # The stop measured in MuJoCo is within the stopping time the ISO 13855 check counts on, and
    # that time is the controller's 0.25 s ramp (1 / 4 per s) plus curtain 10 ms, controller
    # 10 ms, a scan 10 ms, a path update 4 ms and at most 0.1 s of servo lag (hand-worked).
    assert 0.0 < stop_s <= t_iso <= 0.25 + 0.010 + 0.010 + 0.010 + 0.004 + 0.1
    assert reset - last > 500               # it stays stopped (over a second) until the reset


def test_reduced_speed_caps_the_carriage_and_the_tcp(run):
    rows, states = run["rows"], run["states"]
    reduced = states == "reduced_speed"
    start = np.nonzero(reduced & ~np.roll(reduced, 1))[0]
    settled = reduced.copy()
    for k in start:       # the path rate ramps down after the mat is pressed
        settled[k:k + int(RAMP_S / 0.002)] = False
    assert settled.sum() * 0.002 > 4.0       # seconds of reduced speed with the carriage out
    carriage = np.abs(rows[settled, 2])
    assert carriage.max() > 0.05             # the carriage travelled at reduced speed
    assert carriage.max() <= REDUCED_MPS
    assert rows[settled, 3].max() <= REDUCED_MPS * 1.05   # the TCP, servo overshoot allowed


def test_the_mats_slow_it_anywhere_along_the_track_side(run):
    rows, states, sc = run["rows"], run["states"], run["scenario"]
    x = rows[:, 4]
    slowed = np.isin(states, ("reduced_speed", "protective_stop"))
    walk = (rows[:, 0] > 18.0) & (rows[:, 0] < rows[_trip(run), 0])   # on the mats, to the curtain
    assert slowed[walk].all()
    start_x, end_x = sc.rail.start_xy[0], sc.rail.start_xy[0] + sc.rail.length_m
    assert x[walk].min() < start_x and x[walk].max() > end_x   # from before the start to the end


def test_every_part_accounted_for_and_no_contact(run):
    r = run["report"]
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    assert r["parts_scrapped"] == 0
    assert not [e for e in r["events"] if e["kind"] == "collision"]
    assert r["safety"]["stops"] == 1 and r["safety"]["power_cuts"] == 0


def _geom_boxes(m: mujoco.MjModel, d: mujoco.MjData, prefix: str) -> np.ndarray:
    """World (x_lo, y_lo, x_hi, y_hi) of the box geoms of bodies named `prefix`..."""
    out = []
    for g in range(m.ngeom):
        if m.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
            continue
        if not m.body(int(m.geom_bodyid[g])).name.startswith(prefix):
            continue
        R, h = d.geom_xmat[g].reshape(3, 3), m.geom_size[g]
        ext = np.abs(R[:2, :2]) @ h[:2]
        out.append([*(d.geom_xpos[g][:2] - ext), *(d.geom_xpos[g][:2] + ext)])
    return np.array(out)


def test_the_guard_covers_both_ends_of_the_track_plus_reach(run):
    m, sc = run["cell"].cmap.model, run["scenario"]
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    ends = [d.site_xpos[m.site(f"tr1/{s}").id][:2] for s in ("start", "end")]
    tool = np.linalg.norm(d.site_xpos[m.site("r1/g/tcp").id] - d.site_xpos[m.site("r1/flange").id])
    reach = ARM_REACH_M + tool + 0.5 * math.sqrt(3 * 0.05 ** 2)   # with a 50 mm cube held
    fence = _geom_boxes(m, d, "fence1/")
    inner_lo = fence[:, :2].min(axis=0) + 0.06          # a post's side in from the outer line
    inner_hi = fence[:, 2:].max(axis=0) - 0.06
    for p in ends:
        assert np.all(p - reach > inner_lo) and np.all(p + reach < inner_hi)
    # The light curtain at the far end stands S = K T + C from the far end's reach (ISO 13855
    # with d = 30 mm: 2000 T + 8 (30 - 14) is above 500 mm, so 1600 T + 128, not below 500).
    t = run["report"]["safety"]["iso13855"]["stopping_time_s"]
    s_m = max(500.0, 1600.0 * t + 8.0 * (30.0 - 14.0)) / 1000.0
    beams = np.array([d.site_xpos[i] for i in range(m.nsite)
                      if m.site(i).name.startswith("lc1/beam")])   # where the field starts
    assert len(beams) > 40 and np.ptp(beams[:, 0]) < 1e-9    # across the far end's opening
    assert beams[:, 0].min() - (ends[1][0] + reach) >= s_m
    # The mats along the pallet's side (+y) run from the start end's reach to the far end's.
    mats = _geom_boxes(m, d, "mat")
    side = mats[mats[:, 1] > inner_hi[1]]
    assert side[:, 0].min() <= ends[0][0] - reach and side[:, 2].max() >= ends[1][0] + reach
    row = np.unique(side.round(9), axis=0)            # a plate and its visual twin: one mat
    row = row[np.argsort(row[:, 0])]
    assert np.allclose(row[1:, 0], row[:-1, 2])          # one row, mat against mat, no gap


BAD_SAFETY = [
    ("a fixed cell's fence side", (("enabled = true\n", "enabled = true\nfence_side_m = 5.0\n"),),
     ("safety.fence_side_m", "sized from the track's travel")),
    ("a fixed cell's mat", (("enabled = true\n", "enabled = true\nmat_xy = [0.0, 2.5]\n"),),
     ("safety.mat_xy", "layout = \"mobile\"")),
    ("the curtain on the gate's side", (('curtain_side = "+x"', 'curtain_side = "-x"'),),
     ("safety.curtain_side", "another side")),
    ("an opening past its side", (("curtain_offset_m = 0.0", "curtain_offset_m = 3.0"),),
     ("safety.curtain_offset_m", "expected within")),
    ("a track off the world axes", (("yaw_deg = 0.0           # travel", "yaw_deg = 30.0  # t"),),
     ("rail.yaw_deg", "multiple of 90")),
    ("a hazard too close", (("enabled = true\n", "enabled = true\nhazard_distance_m = 0.3\n"),),
     ("ISO 13855", "too close")),
    ("an unknown safety key", (("enabled = true\n", "enabled = true\nfence_depth_m = 2\n"),),
     ("safety.fence_depth_m", "unknown key")),
]


@pytest.mark.parametrize("case,edits,words", BAD_SAFETY, ids=[c[0] for c in BAD_SAFETY])
def test_bad_safety_input_on_a_track_is_one_line_and_exit_2(case, edits, words, tmp_path, capsys):
    check_edited_scenario(NAME, edits, words, tmp_path, capsys)


# Stops from full speed, the carriage at 1 m/s on its way to mc3 (about t = 22-24 s): the gate at
# the entry opened (protective stop, category 2: along the path, power kept), and the emergency
# stop in category 0 (drive power off at once: the track's servo off and its brake on).
FULL_SPEED_STOPS = [
    ("gate", 1, (EventSpec(t_s=22.5, kind="gate_open", duration_s=3.0),
                 EventSpec(t_s=27.0, kind="reset")), 0),
    ("estop category 0", 0, (EventSpec(t_s=22.5, kind="estop_press"),
                             EventSpec(t_s=25.0, kind="estop_release"),
                             EventSpec(t_s=26.0, kind="reset")), 1),
]


@pytest.mark.parametrize("case,category,events,cuts", FULL_SPEED_STOPS,
                         ids=[c[0] for c in FULL_SPEED_STOPS])
def test_a_stop_at_full_speed_takes_the_carriage_within_the_stopping_time(case, category, events,
                                                                          cuts):
    base = load(NAME)
    scenario = dataclasses.replace(base, events=events, safety=dataclasses.replace(
        base.safety, estop_category=category))
    got = _record(scenario, 28.0)
    rows, states = got["rows"], got["states"]
    k = int(np.argmax(np.isin(states, ("protective_stop", "emergency_stop"))))
    assert abs(rows[k, 2]) > 0.9                      # the carriage near its 1 m/s
    back = k + int(np.argmax(states[k:] == "normal"))
    still = _still_after(rows, k, back)
    t_iso = got["report"]["safety"]["iso13855"]["stopping_time_s"]
    assert rows[still, 0] - rows[k, 0] <= t_iso        # measured in MuJoCo, within ISO's T
    assert got["report"]["safety"]["power_cuts"] == cuts
    r = got["report"]
    assert r["parts_released"] == (r["parts_completed"] + r["parts_in_process"]
                                   + r["parts_waiting"] + r["parts_scrapped"])
    assert not [e for e in r["events"] if e["kind"] == "collision"]

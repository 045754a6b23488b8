"""A cell with two robots (scenarios/robot_centred_2r.toml): each serves its own machining centre
and pallet from one conveyor, whose pick position is a zone they share by request and grant.

References: MuJoCo's own state (both robots' `tcp` sites and their bodies' contacts, every scan),
the scenario's layout (which machine and pallet is whose), the part ledger's accounting, and the
recording read back with Rerun's reader.
"""

from __future__ import annotations

import numpy as np
import pytest

from cell.recording.readback import read_recording
from cell.recording.session import attach_recorder, finish_recording, make_recorder
from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load
from cli_helpers import check_edited_scenario

NAME = "robot_centred_2r"
PARTS = 6
# The pick position of the scenario (conveyor.pick_xyz) and the robots' bases 0.62 m either side
# of it (robots[k].base_xyz): a TCP within this of the pick, in plan, is at the pick.
PICK_XY_M = np.array([0.0, 0.0])
AT_PICK_M = 0.15


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> dict:
    scenario = scenario_with(load(NAME), PARTS, None, None)
    path = tmp_path_factory.mktemp("two_robots") / "run.rrd"
    recorder = make_recorder(scenario, path)
    cell = build_cell(scenario, recorder=recorder)
    attach_recorder(cell, recorder)
    m, d = cell.plant.m, cell.plant.d
    tcp = [m.site(f"{r}/tcp").id for r in ("r1", "r2")]
    seen: list[tuple[float, np.ndarray, np.ndarray, str]] = []

    def on_scan(t: float) -> None:
        waiting = cell.image[f"{NAME}.r2.waiting_for"]
        seen.append((t, d.site_xpos[tcp[0]].copy(), d.site_xpos[tcp[1]].copy(), waiting))

    cell.sim.on_scan = on_scan
    report = run_cell(cell, scenario.run.parts, scenario.run.duration_s)
    finish_recording(cell, recorder, report, path)
    return {"cell": cell, "report": report, "seen": seen, "rec": read_recording(path)}


def test_both_robots_produce_on_their_own_stations(run):
    report = run["report"]
    assert report["parts_completed"] >= PARTS
    robots = report["robots"]
    assert set(robots) == {"r1", "r2"}
    assert robots["r1"]["machines"] == ["mc1"] and robots["r1"]["pallet"] == "pal1"
    assert robots["r2"]["machines"] == ["mc2"] and robots["r2"]["pallet"] == "pal2"
    for r in ("r1", "r2"):
        assert robots[r]["places"] >= PARTS // 2 - 1
        assert report["utilization"][r]["busy"] > 0.2
    assert robots["r1"]["places"] + robots["r2"]["places"] == report["parts_completed"]
    done = [e["detail"] for e in report["events"] if e["kind"] == "part_completed"]
    assert sum(" on pal1 " in x for x in done) == robots["r1"]["places"]
    assert sum(" on pal2 " in x for x in done) == robots["r2"]["places"]


def test_every_part_accounted_for_and_no_contact(run):
    report = run["report"]
    assert report["parts_released"] == (report["parts_completed"] + report["parts_in_process"]
                                        + report["parts_waiting"] + report["parts_scrapped"])
    assert report["parts_scrapped"] == 0
    assert report["contacts"] == []


def test_never_both_robots_at_the_pick(run):
    """From MuJoCo's own TCP positions: never two at the shared pick in the same scan."""
    both = [t for t, p1, p2, _ in run["seen"]
            if np.linalg.norm(p1[:2] - PICK_XY_M) < AT_PICK_M
            and np.linalg.norm(p2[:2] - PICK_XY_M) < AT_PICK_M]
    assert both == []
    near = min(float(np.linalg.norm(p1 - p2)) for _, p1, p2, _ in run["seen"])
    assert near > 2 * AT_PICK_M


def test_one_waits_while_the_other_picks(run):
    """r2 waits at its zone interlock at scans when r1's TCP is at the pick (MuJoCo's state)."""
    waits = [t for t, p1, _, waiting in run["seen"]
             if waiting == "zone_granted" and np.linalg.norm(p1[:2] - PICK_XY_M) < AT_PICK_M]
    assert waits
    robots = run["report"]["robots"]
    assert robots["r2"]["zone_wait_s"] > 0.0
    assert run["report"]["interlock_waits_s"]["r2.zone_granted"] == robots["r2"]["zone_wait_s"]
    assert robots["r1"]["zone_grants"] >= robots["r1"]["picks"]
    assert robots["r2"]["zone_grants"] >= robots["r2"]["picks"]


def test_both_robots_in_the_timeline(run):
    lanes = {(x["lane"], x["role"]) for x in run["report"]["timeline"]}
    assert {("r1", "robot"), ("r2", "robot"), ("mc1", "machine"), ("mc2", "machine")} <= lanes


def test_both_robots_in_the_recording(run):
    rec, cell = run["rec"], run["cell"]
    for k, r in enumerate(("r1", "r2")):
        t, q = rec.series(f"/robot/{r}/joint/q/0", "Scalars:scalars")
        assert len(t) > 100
        # The last recorded J1 of each robot is its MuJoCo joint position at that frame: the
        # run's final state is at most one frame later, and the robot is then at rest or slow.
        j1 = cell.cmap.robots[k].qpos[0]
        assert abs(float(np.ravel(q[-1])[0]) - float(cell.plant.d.qpos[j1])) < 0.2


# (case, edits of robot_centred_2r.toml, words the one error line must contain)
BAD_CELLS = [
    ("a robot without its machines", (('machines = ["mc2"]\n', ''),),
     ("robots[1].machines", "which robot serves which machine")),
    ("a machine served twice", (('machines = ["mc2"]', 'machines = ["mc1"]'),),
     ("robots[1].machines", "already served by r1")),
    ("an unknown machine", (('machines = ["mc2"]', 'machines = ["mc7"]'),),
     ("robots[1].machines[0]", "mc7")),
    ("a shared pallet", (('pallet = "pal2"', 'pallet = "pal1"'),),
     ("robots[1].pallet", "already r1's")),
    ("an unknown pallet", (('pallet = "pal2"', 'pallet = "pal9"'),),
     ("robots[1].pallet", "pal9")),
    ("the same robot name twice", (('name = "r2"', 'name = "r1"'),), ("robots[1].name", "r1")),
    ("robot and robots", (("[gripper]", '[robot]\nname = "r9"\n\n[gripper]'),),
     ("robot, robots", "not both")),
    ("safety with two robots", (("[gripper]", "[safety]\nenabled = true\n\n[gripper]"),),
     ("safety.enabled", "one robot")),
    ("pedestals on each other", (("base_xyz = [0.0, 0.62, 0.45]", "base_xyz = [0.0, -0.5, 0.45]"),),
     ("robots[1].base_xyz", "overlaps robot r1's pedestal")),
    ("a pallet out of its robot's reach", (('xyz = [0.62, 0.62, 0.0]', 'xyz = [1.6, 0.62, 0.0]'),),
     ("pallets[1].xyz", "out of reach of r2")),
]


@pytest.mark.parametrize("case,edits,words", BAD_CELLS, ids=[c[0] for c in BAD_CELLS])
def test_a_bad_two_robot_cell_is_one_line_and_exit_2(case, edits, words, tmp_path, capsys):
    check_edited_scenario(NAME, edits, words, tmp_path, capsys)


def test_a_drop_at_one_robot_stops_that_robot_only(tmp_path):
    """Air lost at r2's gripper while it carries a part to its machine (r2 holds it from 12.5 s to
    15.3 s in this cell): r2 drops it, stops on its own alarm and recovers by itself after
    faults.auto_recover_s; r1 goes on producing meanwhile, and its alarms stay quiet."""
    from cell.runner import run_scenario
    from cell.scenario.loader import SCENARIOS_DIR
    text = (SCENARIOS_DIR / f"{NAME}.toml").read_text()
    text += '\n[[events]]\nt_s = 13.5\nkind = "air_loss"\ntarget = "r2.gA"\nduration_s = 1.0\n'
    path = tmp_path / "drop.toml"
    path.write_text(text)
    report = run_scenario(str(path), parts=0, duration_s=70.0)
    alarms = [(e["t"], e["detail"]) for e in report["events"] if e["kind"] == "alarm"]
    assert any(d == "r2.part_dropped raised" for _, d in alarms), alarms
    assert not any(d.startswith("r1.") for _, d in alarms), alarms
    t_drop = next(t for t, d in alarms if d == "r2.part_dropped raised")
    assert 13.5 <= t_drop < 15.3
    scrapped = report["scrapped"]
    assert len(scrapped) == 1 and "dropped" in scrapped[0]["reason"]
    done = [(e["t"], e["detail"]) for e in report["events"] if e["kind"] == "part_completed"]
    assert sum(" on pal1 " in d and t > t_drop for t, d in done) >= 2   # r1 went on
    assert any(" on pal2 " in d and t > t_drop for t, d in done)         # r2 recovered
    assert report["parts_released"] == (report["parts_completed"] + report["parts_in_process"]
                                        + report["parts_waiting"] + report["parts_scrapped"])

"""Neighbouring in-line stations whose robots' working paths come close share a zone
(controllers.zone): on a hand-built signal image, and in MuJoCo on a line with a 0.4 m pitch
where st1's lid seam (x up to +0.085 m on its part) and st2's bead (from -0.08 m) come within
0.4 - 0.085 - 0.08 = 0.235 m of each other, less than the two robots' clearances (2 x 0.15 m).
Both get their part at the same index and ask at once; one waits, and the robots are never in
the zone together.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load
from cell.scenario.loader import SCENARIOS_DIR
from cell.signals import SignalImage
from controllers.inline_station import StationConfig, StationController
from controllers.zone import ZoneArbiter, ZoneConfig

ZONE = "zone_st1_st2"
SCAN_S = 0.01


def _image() -> tuple[SignalImage, ZoneArbiter, StationController, StationController]:
    img = SignalImage()
    img.declare("tf1.in_position", "INT", True)
    arbiter = ZoneArbiter(ZoneConfig(ZONE, ("r1", "r2")))
    arbiter.declare(img)
    stations = []
    for st, r in (("st1", "r1"), ("st2", "r2")):
        for sig in ("busy", "done", "fault", "start"):
            img.declare(f"{r}.{sig}", "DI", False)
        img.declare(f"{r}.in_zone.{ZONE}", "DI", False)
        img.declare(f"{st}.part_in_position", "DI", True)
        img.declare(f"{st}.part_rejected", "DI", False)
        ctrl = StationController(StationConfig(st, r, "tf1.in_position", (ZONE,)))
        ctrl.declare(img)
        img.require(ctrl.signals(), st)
        stations.append(ctrl)
    img.require(arbiter.signals(), "arbiter")
    return img, arbiter, stations[0], stations[1]


def _scan(t: float, img: SignalImage, arbiter: ZoneArbiter, *stations) -> None:
    img.set_time(t)
    arbiter.scan(t, img)
    for s in stations:
        s.scan(t, img)


def test_two_neighbours_wanting_the_zone_at_once_one_waits():
    img, arbiter, st1, st2 = _image()
    _scan(0.00, img, arbiter, st1, st2)        # both have a part: both ask
    assert img[f"{ZONE}.req.r1"] and img[f"{ZONE}.req.r2"]
    _scan(0.01, img, arbiter, st1, st2)        # the arbiter grants r1 (first in order)
    assert (st1.sm.state, st2.sm.state) == ("working", "zone_wait")
    assert img["r1.start"] and not img["r2.start"]
    img["r1.busy"] = img[f"r1.in_zone.{ZONE}"] = True
    for k in range(2, 50):                     # r1 works 0.48 s; st2 keeps waiting
        _scan(k * SCAN_S, img, arbiter, st1, st2)
        assert st2.sm.state == "zone_wait" and not img["r2.start"]
    img["r1.busy"], img["r1.done"] = False, True
    _scan(0.50, img, arbiter, st1, st2)        # st1 done, drops its request; r1 still inside
    assert st1.sm.state == "done" and not img[f"{ZONE}.req.r1"]
    _scan(0.51, img, arbiter, st1, st2)
    assert st2.sm.state == "zone_wait"         # the grant stays while r1 is in the zone
    img[f"r1.in_zone.{ZONE}"] = False          # r1 back home, out of the zone
    _scan(0.52, img, arbiter, st1, st2)
    _scan(0.53, img, arbiter, st1, st2)
    assert st2.sm.state == "working" and img["r2.start"]
    # Waited from its first scan in zone_wait (0.01 s) to the grant (0.52 s).
    assert st2.sm.interlock_waits_s()["zone_granted"] == pytest.approx(0.51, abs=1e-9)
    assert arbiter.grants == {"r1": 1, "r2": 1}


@pytest.fixture(scope="module")
def close_line(tmp_path_factory):
    text = (SCENARIOS_DIR / "in_line_intermittent.toml").read_text()
    for old, new in (("length_m = 2.4", "length_m = 1.6"), ("pitch_m = 0.6", "pitch_m = 0.4"),
                     ("x_m = 0.6", "x_m = 0.4"), ("x_m = 1.8", "x_m = 0.8"),
                     ("base_xyz = [-0.6, -0.60, 0.45]", "base_xyz = [-0.8, -0.60, 0.45]"),
                     ("base_xyz = [0.6, -0.60, 0.45]", "base_xyz = [-0.4, -0.60, 0.45]")):
        assert old in text
        text = text.replace(old, new, 1)
    path = Path(tmp_path_factory.mktemp("zone")) / "close.toml"
    path.write_text(text)
    scenario = scenario_with(load(path), 3, None, None)
    cell = build_cell(scenario)
    return cell, run_cell(cell, 3, scenario.run.duration_s)


def test_close_neighbours_share_a_zone_and_take_turns_in_it(close_line):
    cell, report = close_line
    assert [z.name for z in cell.zones] == [ZONE]
    st1, st2 = report["stations"]["st1"], report["stations"]["st2"]
    assert st1["zones"] == st2["zones"] == [ZONE]
    assert st2["zone_wait_s"] > 0.0 and report["parts_completed"] == 3
    assert report["robots"]["r1"]["zone_grants"] >= 3 and report["robots"]["r2"]["zone_grants"] >= 3
    inside = {"r1": False, "r2": False}
    for _, name, value in cell.image.changes:
        for r in inside:
            if name == f"{r}.in_zone.{ZONE}":
                inside[r] = bool(value)
        assert not (inside["r1"] and inside["r2"])
    assert not cell.sim.contacts.pairs


def test_taking_turns_the_cycle_holds_both_stations(close_line):
    cell, report = close_line
    tf = report["transfer"]
    times = tf["station_times_s"]
    # st2 works only after st1 (its wait ends when r1 is home): the cycle holds both.
    assert tf["cycle_s"] >= times["st1"] + times["st2"] + tf["index_time_s"] - 0.05

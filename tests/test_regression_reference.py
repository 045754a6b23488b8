"""Every ready scenario against its reference run, recorded before the device blocks.

tests/regression/reference.json.gz holds, per scenario, the events, part counts, cycle times and
the whole signal log of a capped run (tests/regression/record.py) made with the code as it was
before the plant was split into device blocks. The cell must reproduce it: the same signal
changes at the same times, the same events, the same counts and cycle times.

Two changes are by design. A cell with one machining centre names its machine jobs as a cell with
several does (`load` became `load.mc1`), so the reference's job names are renamed before the
comparison (`_renamed`); an air-loss event names its gripper as the signals do (`r1.gA`, where it
said `gA`: a cell may have several robots). The vacuum cup's grasp now waits for its vacuum switch
(cell.sim.blocks.gripper): there every grasp comes later by the build-up time, -tau ln(1 - f)
rounded up to the PLC scan (tau and f read from the model file), the cycle by two of those, and
nothing else changes in kind or count. Nothing else changes.
"""

from __future__ import annotations

import gzip
import json
import math
import re
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent / "regression"
sys.path.insert(0, str(HERE))
from record import record  # noqa: E402

with gzip.open(HERE / "reference.json.gz", "rt") as _f:
    REFERENCE: dict = json.load(_f)
# Scenarios whose grasps the vacuum switch delays, with their gripper (`<robot>.<tool>`).
VACUUM_SWITCH = {"robot_centred_vacuum": "r1.gA"}
MODELS_DIR = Path(__file__).resolve().parents[1] / "models"

# The machine jobs that took their machine's name in one-machine cells.
MACHINE_JOBS = ("wait_machine", "load", "load_retract", "unload", "unload_retract")


def _renamed(ref: dict) -> dict:
    """The reference run with one-machine job names as they are now (`load` -> `load.mc1`) and
    grippers named with their robot in the events (`air_loss gA` -> `air_loss r1.gA`)."""
    changes = [[t, n, f"{v}.mc1" if n == "r1.job" and v in MACHINE_JOBS else v]
               for t, n, v in ref["changes"]]
    events = [[t, kind, re.sub(r"^air_loss (g[AB]) ", r"air_loss r1.\1 ", detail)
               if kind == "fault.air_loss" else detail] for t, kind, detail in ref["events"]]
    return {**ref, "changes": changes, "events": events}


def _same_number(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(a, b, rel_tol=0.0, abs_tol=1e-9)
    return a == b


@pytest.fixture(scope="module", params=sorted(set(REFERENCE) - set(VACUUM_SWITCH)))
def pair(request):
    name = request.param
    return name, _renamed(REFERENCE[name]), json.loads(json.dumps(record(name)))


def test_same_counts_and_cycle_times(pair):
    name, ref, now = pair
    for key, value in ref["report"].items():
        if isinstance(value, dict):
            for k, v in value.items():
                assert _same_number(now["report"][key][k], v), (name, key, k)
        else:
            assert _same_number(now["report"][key], value), (name, key)


def _events(run: dict) -> list:
    """Events with the scenario file's folder dropped (the reference was made in another checkout)."""
    return [[t, kind, re.sub(r"\S*/scenarios/", "scenarios/", detail)] for t, kind, detail in run["events"]]


def test_same_events(pair):
    name, ref, now = pair
    assert _events(now) == _events(ref), name


def test_same_signal_log(pair):
    name, ref, now = pair
    assert len(now["changes"]) == len(ref["changes"]), name
    for i, (a, b) in enumerate(zip(now["changes"], ref["changes"])):
        assert a == b, (name, i, a, b)


def _grasp_delays(run: dict, gripper: str) -> list[float]:
    """Seconds from each rising edge of `<gripper>.close` to the next of `<gripper>.grasp_ok`."""
    delays, t_close = [], None
    for t, name, value in run["changes"]:
        if name == f"{gripper}.close" and value:
            t_close = t
        elif name == f"{gripper}.grasp_ok" and value and t_close is not None:
            delays.append(t - t_close)
            t_close = None
    return delays


@pytest.mark.parametrize("name", sorted(VACUUM_SWITCH))
def test_the_vacuum_switch_delays_each_grasp_by_the_build_up_and_changes_nothing_else(
        name: str) -> None:
    import mujoco

    from cell.scenario import load

    ref, now = _renamed(REFERENCE[name]), json.loads(json.dumps(record(name)))
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / "gripper_vacuum" / "gripper_vacuum.xml"))
    tau = float(model.numeric("vacuum_tau_s").data[0])
    fraction = float(model.numeric("vacuum_switch_fraction").data[0])
    scan_s = load(name).run.scan_s
    build_up_s = math.ceil(-tau * math.log(1.0 - fraction) / scan_s - 1e-9) * scan_s   # 0.20 s
    gripper = VACUUM_SWITCH[name]
    before, after = _grasp_delays(ref, gripper), _grasp_delays(now, gripper)
    assert len(after) == len(before) >= 4
    for b, a in zip(before, after):
        assert a - b == pytest.approx(build_up_s, abs=1e-6)
    assert [e[1] for e in now["events"]] == [e[1] for e in ref["events"]]
    for key, value in ref["report"].items():
        if key.startswith("parts_"):
            assert now["report"][key] == value, key
    shift = now["report"]["cycle_time_s"]["mean"] - ref["report"]["cycle_time_s"]["mean"]
    assert shift == pytest.approx(2 * build_up_s, abs=scan_s)   # two grasps a cycle

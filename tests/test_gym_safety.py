"""A seeded random policy that respects the mask, through the Gymnasium env on the MuJoCo cell.

It must never break an interlock (read from the signal image's change log: the robot in a
machine whose door is not open or whose spindle runs, a spindle running with its door not
closed), touch anything (the run's contact log of the robot against the other devices, no
ERROR event) or lose a part (every released part on the conveyor, in a gripper or a fixture, or
finished on the pallet). tests/test_cell_tasks.py runs many more seeds against the fake plant.
"""

from __future__ import annotations

import gymnasium
import pytest

import cell  # noqa: F401  (registers workcell/WorkCell-v0)
from cell.gym import MaskedRandomPolicy
from cell.sim.parts import FINISHED, IN_PROCESS, WAITING

RANDOM_S = 30.0


def _interlock_violations(changes, start: dict, machines: tuple[str, ...],
                          robot: str) -> list[str]:
    """Replay the change log from the `start` values; check after each scan's changes."""
    values, out = dict(start), []
    i, n = 0, len(changes)
    while i < n:
        t = changes[i][0]
        while i < n and changes[i][0] == t:
            values[changes[i][1]] = changes[i][2]
            i += 1
        for m in machines:
            inside = values[f"{robot}.in_zone.{m}"]
            if inside and not values[f"{m}.door_open"]:
                out.append(f"t={t:.2f}: {robot} in {m} with the door not open")
            if inside and values[f"{m}.spindle_running"]:
                out.append(f"t={t:.2f}: {robot} in {m} with the spindle running")
            if values[f"{m}.spindle_running"] and not values[f"{m}.door_closed"]:
                out.append(f"t={t:.2f}: {m} spindle running with the door not closed")
    return out


@pytest.mark.parametrize("scenario,seed", [("robot_centred", 1), ("robot_centred_2mc", 2),
                                           ("robot_centred_double", 3)])
def test_a_random_masked_policy_breaks_no_interlock_touches_nothing_loses_no_part(
        scenario: str, seed: int) -> None:
    env = gymnasium.make("workcell/WorkCell-v0", scenario=scenario, duration_s=RANDOM_S)
    policy = MaskedRandomPolicy(seed)
    obs, info = env.reset(seed=seed)
    c = env.unwrapped.cell
    start = {name: c.image[name] for name in c.image}
    mark = len(c.image.changes)
    moves = 0
    done = False
    while not done:
        action = policy(obs, info)
        assert info["action_mask"][action]
        moves += env.unwrapped.action_names[action] != "wait"
        obs, reward, terminated, truncated, info = env.step(action)
        assert not info["action_refused"]
        done = terminated or truncated
    assert truncated and info["end"] == "duration"
    assert moves >= 3
    robot = c.scenario.robot.name
    machines = tuple(m.name for m in c.scenario.all_machines)
    assert _interlock_violations(c.image.changes[mark:], start, machines, robot) == []
    assert c.sim.contacts.pairs == {}
    assert [e for e in c.events if e["level"] == "ERROR"] == []
    parts = c.plant.ledger.parts
    assert parts
    for p in parts:
        if p.state == WAITING:
            assert p.where == "conveyor", p
        elif p.state == IN_PROCESS:
            assert p.where.startswith(("robot:", "fixture")), p
        else:
            assert p.state == FINISHED and p.where.startswith(("pallet", "out")), p
    env.close()


def test_the_interlock_replay_sees_a_robot_in_a_closing_machine() -> None:
    start = {"r1.in_zone.mc1": False, "mc1.door_open": True, "mc1.door_closed": False,
             "mc1.spindle_running": False}
    log = [(1.0, "r1.in_zone.mc1", True), (2.0, "mc1.door_open", False),
           (3.0, "r1.in_zone.mc1", False), (3.0, "mc1.door_closed", True),
           (4.0, "mc1.spindle_running", True), (5.0, "mc1.door_closed", False)]
    assert _interlock_violations(log, start, ("mc1",), "r1") == [
        "t=2.00: r1 in mc1 with the door not open",
        "t=5.00: mc1 spindle running with the door not closed"]

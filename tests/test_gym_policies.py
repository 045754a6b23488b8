"""The built-in sequencer as a policy through the Gymnasium env, against `workcell run`.

On each robot-centred cell it must finish the same parts at the same times as `workcell run`
(the same report figures, the same robot jobs started at the same scans), the rewards adding up
to the parts finished and the steps' durations to the simulated time.
"""

from __future__ import annotations

import gymnasium
import pytest

import cell  # noqa: F401  (registers workcell/WorkCell-v0)
from cell.gym import SequencerPolicy
from cell.report import make_report
from cell.runner import build_cell, run_cell, scenario_with
from cell.scenario import load

# Each cell's run, s: just past its second finished part (23.51 and 42.47 s in robot_centred).
SEQUENCER_S = {"robot_centred": 43.0, "robot_centred_2mc": 36.0, "robot_centred_double": 42.0}


def _job_starts(changes, robot: str = "r1") -> list[tuple[float, object]]:
    return [(round(t, 6), v) for t, n, v in changes if n == f"{robot}.job" and v]


def _builtin(scenario: str) -> tuple[dict, list[tuple[float, object]]]:
    """What `workcell run SCENARIO --parts 0 --duration S` reports, and the robot's jobs."""
    duration_s = SEQUENCER_S[scenario]
    c = build_cell(scenario_with(load(scenario), 0, duration_s, None))
    report = run_cell(c, 0, duration_s)
    return report, _job_starts(c.image.changes)


@pytest.mark.parametrize("scenario", sorted(SEQUENCER_S))
def test_the_sequencer_policy_gets_the_throughput_of_workcell_run(scenario: str) -> None:
    report, report_jobs = _builtin(scenario)
    duration_s = SEQUENCER_S[scenario]
    env = gymnasium.make("workcell/WorkCell-v0", scenario=scenario, duration_s=duration_s)
    policy = SequencerPolicy.for_env(env)
    obs, info = env.reset()
    t_reset = info["t_s"]
    total, sim_s, done = 0.0, 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        assert reward == pytest.approx(sum(info["reward_parts"].values()))
        assert not info["action_refused"]
        total += reward
        sim_s += info["duration_s"]
        done = terminated or truncated
    assert truncated and not terminated and info["end"] == "duration"
    c = env.unwrapped.cell
    through_env = make_report(c, 1.0)
    env.close()
    assert report["parts_completed"] >= 2
    for key in ("parts_completed", "parts_released", "throughput_per_hour", "cycle_time_s",
                "first_part_s"):
        assert through_env[key] == report[key], key
    finished = [e["t"] for e in report["events"] if e["kind"] == "part_completed"]
    assert [e["t"] for e in through_env["events"] if e["kind"] == "part_completed"] == finished
    assert total == report["parts_completed"]
    assert sim_s == pytest.approx(c.sim.t - t_reset) and c.sim.t == pytest.approx(duration_s)
    assert _job_starts(c.image.changes) == report_jobs

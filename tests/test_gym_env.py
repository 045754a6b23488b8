"""The Gymnasium contract of workcell/WorkCell-v0: check_env, seeding, vector envs, masks, frames.

`check_env` is Gymnasium's own checker; the same seed must give the same observations, rewards
and infos; `make_vec` must run the env in one process (sync) and in subprocesses (async) with
the same results; a masked choice starts nothing and costs its penalty; a robot fault ends the
episode; a frame rendered offscreen with no display and no MUJOCO_GL must be an image of the
cell in which MuJoCo's segmentation finds the robot's geoms, moved between two decisions.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env, data_equivalence

import cell  # noqa: F401  (registers workcell/WorkCell-v0)
from cell.errors import ScenarioError
from cell.gym import ENV_ID, MaskedRandomPolicy, SequencerPolicy, WorkCellEnv

ROOT = Path(__file__).resolve().parents[1]


def test_check_env_passes() -> None:
    env = gymnasium.make(ENV_ID, scenario="robot_centred_2mc", duration_s=15.0)
    check_env(env.unwrapped)   # with an rgb_array twin made from its spec, rendered
    env.close()


def _episode(env: gymnasium.Env, seed: int, policy_seed: int) -> list:
    policy = MaskedRandomPolicy(policy_seed)
    obs, info = env.reset(seed=seed)
    out = [(obs, info)]
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        assert env.observation_space.contains(obs)
        assert np.array_equal(info["action_mask"], env.unwrapped.action_masks())
        out.append((obs, reward, terminated, truncated, info))
        done = terminated or truncated
    return out


def test_the_same_seed_gives_the_same_episode() -> None:
    """Random arrivals (seeded by the reset seed) and a random masked policy, run twice."""
    env = gymnasium.make(ENV_ID, scenario="robot_centred_double", duration_s=25.0,
                         overrides={"arrivals.kind": "random", "arrivals.mean_s": 6.0})
    first = _episode(env, seed=7, policy_seed=3)
    again = _episode(env, seed=7, policy_seed=3)
    other = _episode(env, seed=8, policy_seed=3)
    env.close()
    assert len(first) > 5
    assert data_equivalence(first, again)
    assert not data_equivalence(first, other)


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_make_vec_runs_the_env(mode: str) -> None:
    kwargs = {"scenario": "robot_centred", "duration_s": 12.0}
    vec = gymnasium.make_vec(ENV_ID, num_envs=2, vectorization_mode=mode, **kwargs)
    single = gymnasium.make(ENV_ID, **kwargs)
    obs, info = vec.reset(seed=[1, 2])
    obs1, info1 = single.reset(seed=2)
    for _ in range(4):
        actions = [int(np.flatnonzero(m)[-1]) for m in info["action_mask"]]
        obs, reward, terminated, truncated, info = vec.step(actions)
        obs1, reward1, _, _, info1 = single.step(actions[1])
        assert vec.observation_space.contains(obs)
        assert np.array_equal(info["action_mask"][1], info1["action_mask"])
        assert data_equivalence({k: v[1] for k, v in obs.items()}, obs1)
        assert reward[1] == reward1
    vec.close()
    single.close()


def test_masked_and_bad_actions() -> None:
    env = WorkCellEnv("robot_centred", duration_s=10.0)
    obs, info = env.reset(seed=1)
    place = env.action_names.index("place")
    assert info["decision_cause"] == "start" and not info["action_mask"][place]
    obs, reward, terminated, truncated, info = env.step(place)
    assert info["action_refused"] and info["counts"]["masked_actions"] == 1
    assert reward == pytest.approx(-0.1) and info["reward_parts"]["masked"] == pytest.approx(-0.1)
    assert env.cell.image["r1.job"] == ""        # nothing was started
    with pytest.raises(ScenarioError):
        env.step(len(env.action_names))
    env.close()
    with pytest.raises(ScenarioError):
        WorkCellEnv("robot_centred", render_mode="human")


_RENDER = """
import json, sys
import gymnasium, numpy as np
import cell
from cell.gym import SequencerPolicy
env = gymnasium.make("workcell/WorkCell-v0", scenario="robot_centred", duration_s=20.0,
                     render_mode="rgb_array")
u = env.unwrapped
obs, info = env.reset(seed=1)
policy = SequencerPolicy.for_env(env)
frames, segs, times = [], [], []
for _ in range(2):
    frames.append(env.render())
    segs.append(u._renderer.segment(u.cell.plant.m, u.cell.plant.d))
    times.append(u.cell.sim.t)
    for _ in range(3):
        obs, r, te, tr, info = env.step(policy(obs, info))
m = u.cell.plant.m
robot = [g for g in range(m.ngeom) if int(m.geom_bodyid[g]) in u.cell.cmap.robot_bodies]
np.savez(sys.argv[1], frames=np.stack(frames), segs=np.stack(segs), robot=np.array(robot),
         times=np.array(times))
env.close()
"""


def test_a_rendered_frame_shows_the_robot_moving(tmp_path: Path) -> None:
    out = tmp_path / "frames.npz"
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY")}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    subprocess.run([sys.executable, "-c", _RENDER, str(out)], check=True, env=env, timeout=300)
    data = np.load(out)
    frames, segs, robot = data["frames"], data["segs"], data["robot"]
    assert frames.shape == (2, 240, 320, 3) and frames.dtype == np.uint8
    assert data["times"][1] > data["times"][0]
    for frame, seg in zip(frames, segs):
        assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 100     # shaded, not a flat fill
        assert (seg >= 0).mean() > 0.5                                # the cell fills the view
    on_robot = np.isin(segs, robot)
    assert on_robot[0].sum() > 500 and on_robot[1].sum() > 500
    moved = on_robot[0] != on_robot[1]
    assert moved.sum() > 200
    # where the robot moved the picture changed; elsewhere (the static cell) hardly
    changed = np.abs(frames[0].astype(int) - frames[1].astype(int)).sum(axis=2) > 30
    assert changed[moved].mean() > 0.5
    assert json.dumps(int(changed.sum()))


def test_a_robot_fault_ends_the_episode() -> None:
    """A 1 s job timeout stops the robot on its first long move (to the pallet): terminated,
    with the robot_fault alarm's penalty in the last step."""
    env = WorkCellEnv("robot_centred", duration_s=40.0, overrides={"robot.job_timeout_s": 1.0})
    policy = SequencerPolicy.for_env(env)
    obs, info = env.reset()
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        done = terminated or truncated
    assert terminated and not truncated and info["end"] == "robot_fault"
    assert env.cell.image["r1.fault"] is True and info["t_s"] < 40.0
    assert info["counts"]["faults"] >= 1 and reward <= -1.0
    assert not info["action_mask"].any()
    with pytest.raises(RuntimeError):
        env.step(0)
    env.close()

"""Train a masked tabular Q-learning policy on the WorkCell env, then evaluate it greedily.

    python examples/train_tabular_q.py [SCENARIO] [--episodes N] [--duration S] [--seed N]
                                       [--eval-episodes N] [--eval-duration S] [--json PATH]

The state is what a cell engineer would look at when choosing the next task: the task that just
ended, what each gripper holds, the mask, and per machine whether a part is in its fixture and
whether its cycle is complete. Q(s, a) is learned by one-step Q-learning over decisions (a
semi-Markov step: its reward is the env's, its discount `GAMMA` per decision), with epsilon-greedy
exploration over the allowed tasks only and epsilon falling linearly to `EPSILON_END`. The
evaluation runs the greedy policy (ties broken at random; Q starts optimistic at `Q_INITIAL`).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import defaultdict
from typing import Any

import gymnasium
import numpy as np

import cell  # noqa: F401  (registers workcell/WorkCell-v0)
from cell.gym import ENV_ID, run_episode

GAMMA = 0.98            # discount per decision
ALPHA = 0.2             # learning rate
Q_INITIAL = 1.0         # optimistic: a task not yet tried looks worth a part
EPSILON_START, EPSILON_END = 0.5, 0.05
SECONDS_PER_HOUR = 3600.0


class TabularQ:
    """Q table over the state key of `key`, greedy or epsilon-greedy over the mask."""

    def __init__(self, env: gymnasium.Env, seed: int) -> None:
        u = env.unwrapped
        self.n = u.action_space.n
        sig = {n: i for i, n in enumerate(u.observation_names["signals"])}
        machines = u.observation_names["machine_time_left_s"]
        self._watch = [sig[f"{m}.{s}"] for m in machines
                       for s in ("part_present", "cycle_complete")]
        self.q: dict[tuple, np.ndarray] = defaultdict(lambda: np.full(self.n, Q_INITIAL))
        self.rng = np.random.default_rng(seed)
        self.epsilon = 0.0
        self._ended = ""

    def key(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> tuple:
        if info["task_ended"]:
            self._ended = str(info["task_ended"])
        return (self._ended, tuple(int(h) for h in obs["holding"]),
                tuple(bool(x) for x in info["action_mask"]),
                tuple(int(obs["signals"][i]) for i in self._watch))

    def reset(self) -> None:
        self._ended = ""

    def __call__(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        allowed = np.flatnonzero(info["action_mask"])
        if self.rng.random() < self.epsilon:
            return int(self.rng.choice(allowed))
        q = self.q[self.key(obs, info)][allowed]
        return int(self.rng.choice(allowed[q == q.max()]))   # ties at random

    def learn(self, s: tuple, a: int, r: float, s2: tuple, mask2: np.ndarray, done: bool) -> None:
        best = 0.0 if done else float(np.max(self.q[s2][np.flatnonzero(mask2)]))
        self.q[s][a] += ALPHA * (r + GAMMA * best - self.q[s][a])


def train(scenario: str, episodes: int, duration_s: float, seed: int) -> tuple[TabularQ, dict]:
    """Q-learning over `episodes` episodes; the learner and the training figures."""
    env = gymnasium.make(ENV_ID, scenario=scenario, duration_s=duration_s)
    agent = TabularQ(env, seed)
    wall0 = time.perf_counter()
    parts = []
    for k in range(episodes):
        agent.epsilon = EPSILON_START + (EPSILON_END - EPSILON_START) * k / max(1, episodes - 1)
        agent.reset()
        obs, info = env.reset(seed=seed + k)
        s, done = agent.key(obs, info), False
        while not done:
            a = agent(obs, info)
            obs, r, terminated, truncated, info = env.step(a)
            done = terminated or truncated
            s2 = agent.key(obs, info)
            agent.learn(s, a, r, s2, info["action_mask"], done)
            s = s2
        parts.append(env.unwrapped.cell.plant.ledger.counts()["parts_completed"])
    env.close()
    return agent, {"episodes": episodes, "episode_s": duration_s,
                   "simulated_h": episodes * duration_s / SECONDS_PER_HOUR,
                   "wall_s": time.perf_counter() - wall0, "states": len(agent.q),
                   "parts_per_episode": parts}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="robot_centred_2mc")
    ap.add_argument("--episodes", type=int, default=30)
    ap.add_argument("--duration", type=float, default=300.0, help="simulated s per episode")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--eval-episodes", type=int, default=2)
    ap.add_argument("--eval-duration", type=float, default=300.0, help="simulated s per episode")
    ap.add_argument("--json", help="write the training and evaluation figures to this path")
    args = ap.parse_args(argv)
    agent, training = train(args.scenario, args.episodes, args.duration, args.seed)
    agent.epsilon = 0.0
    env = gymnasium.make(ENV_ID, scenario=args.scenario, duration_s=args.eval_duration)
    runs = [run_episode(env, agent, seed=args.seed + 1000 + k) for k in range(args.eval_episodes)]
    env.close()
    done = sum(r["parts_completed"] for r in runs)
    result = {"scenario": args.scenario, "training": training,
              "eval_parts_per_episode": done / len(runs),
              "eval_throughput_per_hour": done / sum(r["sim_time_s"] for r in runs)
              * SECONDS_PER_HOUR}
    print(f"{args.scenario}: trained {training['episodes']} episodes of {args.duration:g} s "
          f"({training['simulated_h']:.2f} simulated h, {training['wall_s'] / 60:.1f} wall min, "
          f"{training['states']} states); greedy: {result['eval_parts_per_episode']:.1f} parts "
          f"per episode, {result['eval_throughput_per_hour']:.1f} parts/h")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())

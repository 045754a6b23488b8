"""Policies over the env's tasks: the built-in sequencer as a policy, and a random masked one.

`SequencerPolicy` makes, at each decision, the choice the built-in sequence table
(controllers.sequences) makes in the state where the task just ended: pick -> load -> wait at
the door -> unload -> place -> pick for the single gripper; pick -> wait at the door -> swap
(or load, the first time) -> place -> pick for the double one; with several machines the next
machine in turn after each cycle start. When the task it wants is masked it waits, as the
table waits at the interlock, and takes it at the decision where its mask comes on: the mask
changing is a decision. Through the env it finishes the same parts at the same times as
`workcell run` (tests/test_gym_env.py).

A policy is called as `policy(observation, info) -> action`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from controllers.cell_tasks import (FETCH, HOME, LOAD, PLACE, RECOVER, SWAP, UNLOAD, WAIT,
                                    WAIT_AT)


class SequencerPolicy:
    """The built-in sequencer, deciding over the env's tasks from the observation and info."""

    def __init__(self, action_names: Sequence[str], signal_names: Sequence[str],
                 robot: str = "r1") -> None:
        self.index = {name: i for i, name in enumerate(action_names)}
        self.machines = tuple(n.split(".", 1)[1] for n in action_names if n.startswith(LOAD + "."))
        self.double = any(n.startswith(SWAP + ".") for n in action_names)
        self._signal = {name: i for i, name in enumerate(signal_names)}
        self._robot = robot
        self.reset()

    @classmethod
    def for_env(cls, env: Any) -> SequencerPolicy:
        """The policy for a WorkCell env (or a wrapper of one)."""
        env = env.unwrapped
        return cls(env.action_names, env.observation_names["signals"], env.scenario.robot.name)

    def reset(self) -> None:
        """Back to power on: the next decision is the first of an episode."""
        self.phase = "start"
        self.k = 0

    def __call__(self, obs: Mapping[str, np.ndarray], info: Mapping[str, Any]) -> int:
        mask = info["action_mask"]
        ended = str(info["task_ended"])
        if ended:
            self.phase = ended.split(".", 1)[0]
            if self.phase in (LOAD, SWAP):   # the built-in `next_machine` after a cycle start
                self.k = (self.k + 1) % len(self.machines)
        want = self._want(obs, mask)
        i = self.index[want]
        return i if mask[i] else self.index[WAIT]

    def _on(self, obs: Mapping[str, np.ndarray], name: str) -> bool:
        return bool(obs["signals"][self._signal[name]])

    def _want(self, obs: Mapping[str, np.ndarray], mask: np.ndarray) -> str:
        m = self.machines[self.k]
        phase = self.phase
        if phase == "start":
            return HOME
        if phase in (HOME, PLACE):
            return FETCH
        if not self.double:
            return {FETCH: f"{LOAD}.{m}", WAIT_AT: f"{UNLOAD}.{m}", UNLOAD: PLACE,
                    RECOVER: FETCH}.get(phase) or self._after_load(obs, m)
        g = f"{self._robot}.gB"
        if phase == FETCH:
            return f"{WAIT_AT}.{m}"
        if phase == WAIT_AT:   # the table tries the swap (unload first), then the first load
            return f"{SWAP}.{m}" if mask[self.index[f"{SWAP}.{m}"]] else f"{LOAD}.{m}"
        if phase in (LOAD, SWAP):
            return PLACE if self._on(obs, f"{g}.grasp_ok") else FETCH
        # after a dropped part: where what the grippers still hold belongs
        a_open = self._on(obs, f"{self._robot}.gA.open")
        if self._on(obs, f"{g}.grasp_ok"):
            return PLACE
        return FETCH if a_open else f"{WAIT_AT}.{m}"

    def _after_load(self, obs: Mapping[str, np.ndarray], m: str) -> str:
        """Single gripper after a cycle start: at the door of this machine (one machine), or
        of the next: a raw part for it first when its fixture is empty."""
        if len(self.machines) == 1:
            return f"{WAIT_AT}.{m}"
        return FETCH if not self._on(obs, f"{m}.part_present") else f"{WAIT_AT}.{m}"


class MaskedRandomPolicy:
    """Uniform over the tasks the mask allows (`wait` included), from a seeded generator."""

    def __init__(self, seed: int = 0) -> None:
        self.rng = np.random.default_rng(seed)

    def __call__(self, obs: Mapping[str, np.ndarray], info: Mapping[str, Any]) -> int:
        allowed = np.flatnonzero(info["action_mask"])
        return int(self.rng.choice(allowed))


def run_episode(env: Any, policy: Any, seed: int | None = None) -> dict[str, Any]:
    """Run `policy` for one episode of `env`; the parts finished, the return, the decisions,
    the simulated time and how the episode ended."""
    if hasattr(policy, "reset"):
        policy.reset()
    obs, info = env.reset(seed=seed)
    total, steps, done = 0.0, 0, False
    terminated = truncated = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        total += reward
        steps += 1
        done = terminated or truncated
    cell = env.unwrapped.cell
    return {"parts_completed": cell.plant.ledger.counts()["parts_completed"], "return": total,
            "decisions": steps, "sim_time_s": cell.sim.t, "terminated": terminated,
            "truncated": truncated, "end": info["end"]}

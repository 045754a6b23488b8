"""`workcell/WorkCell-v0`: the cell's decisions as a Gymnasium environment, interlocks as a shield.

## Description
The robot-centred cell of a scenario (the same physics, controllers and interlocks as `workcell
run`), with its cell controller's choice of the next task left to the agent: which machine the
robot serves next, whether to fetch a raw part now or wait at a door, what to do after a fault.
Each task (controllers.cell_tasks) runs the built-in sequence's own transitions; the agent only
decides where the built-in sequencer would. `cell.gym.SequencerPolicy` is that sequencer as a
policy and finishes the same parts at the same times as `workcell run`.

## Action Space
`Discrete(n)` over the cell's tasks, in the order of `action_names`: `wait`, `home`, `fetch`,
then per machine m `wait_at.m`, `load.m`, `unload.m` (and `swap.m` with the double gripper),
then `place`. `info["action_mask"]` and `action_masks()` mark the tasks whose interlocks hold
now; a masked task is never started: it costs `penalty_masked` and the cell waits until the
next decision, as on `wait`.

## Observation Space
A `Dict` (cell.gym.spaces): `signals` (every bool signal), `values` (int and float signals),
`states` (every controller's state, the robot's job, the running task), `holding` (per gripper:
nothing, raw, finished), `counts` (parts by state, on the pallet, next slot),
`machine_time_left_s` and `time_s` (since the last event, simulated time, time left);
`observation_names` names every element. Units: the README table.

## Rewards
`reward_part` per part finished in the step, minus `penalty_masked` for a masked choice,
`penalty_safety_stop` per protective stop of the robot (its stop signal rising) and
`penalty_fault` per alarm raised. `info["reward_parts"]` holds the weighted terms (they add up to
the reward), `info["counts"]` the raw counts, `info["duration_s"]` the step's simulated seconds.

## Starting State
The cell at power on, as composed from the scenario; the first decision comes in the first scan
(the robot ready). `reset(seed=s)` runs the cell with `run.seed = s`; `reset()` without a seed
uses the scenario's seed the first time and seeds drawn from `np_random` after that.

## Episode End
Truncated when the simulated time reaches `duration_s` (default the scenario's `run.duration_s`).
Terminated when the robot controller stops on a fault (a job timeout or an unplannable move:
nothing in the cell starts a job again) or, with `parts` > 0, when that many parts are finished.

## Arguments
`scenario` (a name in scenarios/, a path, or a `Scenario`), `render_mode` (None or
"rgb_array"), `duration_s`, `parts` (default 0: no part limit), `overrides` (dotted scenario
keys to values, as `workcell sweep --set`), `max_wait_s` (a decision is due at least this often
while the cell waits), `reward_part`, `penalty_masked`, `penalty_safety_stop`, `penalty_fault`,
`width`, `height` (pixels of a rendered frame).
"""

from __future__ import annotations

import dataclasses
import weakref
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from cell.compose.cell import Cell, build_cell
from cell.errors import ScenarioError
from cell.gym.driver import CellDriver
from cell.gym.spaces import ObservationLayout, task_controller
from cell.scenario import Scenario, load
from controllers.task_controller import DEFAULT_MAX_WAIT_S, TaskCellController


class WorkCellEnv(gym.Env):
    """The cell's task decisions as a Gymnasium environment (see the module docstring)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario: str | Path | Scenario = "robot_centred",
                 render_mode: str | None = None, *, duration_s: float | None = None,
                 parts: int = 0, overrides: dict[str, Any] | None = None,
                 max_wait_s: float = DEFAULT_MAX_WAIT_S, reward_part: float = 1.0,
                 penalty_masked: float = 0.1, penalty_safety_stop: float = 1.0,
                 penalty_fault: float = 1.0, width: int = 320, height: int = 240) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ScenarioError(f"WorkCell-v0: render_mode {render_mode!r} is not one of "
                                f"{[None, *self.metadata['render_modes']]}")
        base = scenario if isinstance(scenario, Scenario) else load(scenario, overrides)
        run = base.run
        if duration_s is not None:
            run = dataclasses.replace(run, duration_s=float(duration_s))
        self.scenario = dataclasses.replace(base, run=run)
        if not self.scenario.run.duration_s > 0.0:
            raise ScenarioError(f"WorkCell-v0: duration_s must be > 0, got {duration_s!r}")
        if not isinstance(parts, int) or parts < 0:
            raise ScenarioError(f"WorkCell-v0: parts must be an int >= 0, got {parts!r}")
        self.parts = parts
        self.max_wait_s = max_wait_s
        self.weights = {"parts": float(reward_part), "masked": float(penalty_masked),
                        "safety_stops": float(penalty_safety_stop), "faults": float(penalty_fault)}
        self.render_mode = render_mode
        self.width, self.height = int(width), int(height)
        self._seed = self.scenario.run.seed
        self._seeded = False
        self._driver: CellDriver | None = None
        self._finalizer: weakref.finalize | None = None
        self._renderer: Any = None
        self.cell, _ = self._build(self._seed)
        self.layout = ObservationLayout(self.cell)
        self.action_names: tuple[str, ...] = self.layout.task_names
        self.observation_names = self.layout.element_names()
        self.action_space = spaces.Discrete(len(self.action_names))
        self.observation_space = self.layout.space()
        self._mask = np.zeros(len(self.action_names), dtype=bool)
        self._done = True

    # --- composition -------------------------------------------------------------------------
    def _build(self, seed: int) -> tuple[Cell, CellDriver]:
        """The cell composed with a task controller whose chooser is a new episode's driver."""
        scenario = dataclasses.replace(self.scenario,
                                       run=dataclasses.replace(self.scenario.run, seed=seed))
        drivers: list[CellDriver] = []

        def make_cell(cfg):
            return TaskCellController(cfg, lambda decision: drivers[0].choose(decision),
                                      self.max_wait_s)

        cell = build_cell(scenario, make_cell=make_cell)
        drivers.append(CellDriver(cell, scenario.run.duration_s, self.parts))
        return cell, drivers[0]

    # --- the Gymnasium API -------------------------------------------------------------------
    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict[str, np.ndarray], dict]:
        super().reset(seed=seed)
        self._stop()
        if seed is not None:
            cell_seed = int(seed)
        elif not self._seeded:
            cell_seed = self._seed
        else:
            cell_seed = int(self.np_random.integers(0, 2**31 - 1))
        self._seeded = True
        self.cell, self._driver = self._build(cell_seed)
        self._finalizer = weakref.finalize(self, self._driver.stop)
        self._marks = self._tally()
        self._done = False
        message = self._driver.start()
        obs, info, _, _ = self._after(message, refused=False, chosen="")
        return obs, info

    def step(self, action: Any) -> tuple[dict[str, np.ndarray], float, bool, bool, dict]:
        if self._done or self._driver is None:
            raise RuntimeError("WorkCell-v0: step() called on an ended episode; call reset()")
        a = int(action)
        if not self.action_space.contains(a):
            raise ScenarioError(f"WorkCell-v0: action {action!r} is not in "
                                f"0..{self.action_space.n - 1}")
        t0 = self.cell.sim.t
        message = self._driver.send(a)
        ctrl = task_controller(self.cell)
        refused = ctrl.last_refused
        obs, info, terminated, truncated = self._after(message, refused, self.action_names[a])
        counts = self._counts(refused)
        terms = {"parts": self.weights["parts"] * counts["parts_finished"],
                 "masked": -self.weights["masked"] * counts["masked_actions"],
                 "safety_stops": -self.weights["safety_stops"] * counts["safety_stops"],
                 "faults": -self.weights["faults"] * counts["faults"]}
        info.update(reward_parts=terms, counts=counts, duration_s=self.cell.sim.t - t0)
        return obs, float(sum(terms.values())), terminated, truncated, info

    def action_masks(self) -> np.ndarray:
        """The tasks that may start now (sb3-contrib's MaskablePPO calls this)."""
        return self._mask.copy()

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            from cell.gym.render import CellRenderer
            self._renderer = CellRenderer(self.cell.plant.m, self.width, self.height)
        quiet = self.cell.sim.quiet
        if quiet is not None and quiet.pending:
            quiet.flush()   # the coasted bodies, to where the clock has taken them
        return self._renderer.render(self.cell.plant.m, self.cell.plant.d)

    def close(self) -> None:
        self._stop()
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # --- steps -------------------------------------------------------------------------------
    def _stop(self) -> None:
        if self._driver is not None:
            self._driver.stop()
        if self._finalizer is not None:
            self._finalizer.detach()
            self._finalizer = None

    def _after(self, message: tuple[str, Any], refused: bool,
               chosen: str) -> tuple[dict[str, np.ndarray], dict, bool, bool]:
        kind, body = message
        if kind == "error":
            self._done = True
            raise body
        ctrl = task_controller(self.cell)
        robot_fault = self.cell.image[f"{self.cell.scenario.robot.name}.fault"] is True
        if kind == "decision":
            self._mask = np.array(body.mask, dtype=bool)
            since, ended, cause = body.since_event_s, body.ended, body.cause
            terminated, truncated = robot_fault, False
            end = "robot_fault" if robot_fault else ""
        else:
            self._mask = np.zeros(len(self.action_names), dtype=bool)
            since, ended, cause, end = 0.0, "", "end", body
            terminated, truncated = body in ("robot_fault", "parts"), body == "duration"
        self._done = terminated or truncated
        obs = self.layout.observe(self.cell, since, self.scenario.run.duration_s)
        info = {"action_mask": self._mask.copy(), "task_ended": ended, "decision_cause": cause,
                "action": chosen, "action_refused": refused, "end": end,
                "t_s": self.cell.sim.t, "holding": dict(ctrl.holding)}
        return obs, info, terminated, truncated

    def _tally(self) -> tuple[int, int, int]:
        """(parts finished, alarms raised, robot stop edges) so far."""
        ctrl = task_controller(self.cell)
        done = self.cell.plant.ledger.counts()["parts_completed"]
        return done, len(ctrl.faults.alarms.records), len(self.cell.image.changes)

    def _counts(self, refused: bool) -> dict[str, int]:
        done0, alarms0, change0 = self._marks
        self._marks = self._tally()
        done1, alarms1, _ = self._marks
        stop = f"{self.cell.scenario.robot.name}.stop"
        stops = sum(1 for _, name, value in self.cell.image.changes[change0:]
                    if name == stop and value is True)
        return {"parts_finished": done1 - done0, "masked_actions": int(refused),
                "safety_stops": stops, "faults": alarms1 - alarms0}

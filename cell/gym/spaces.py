"""The env's observation: what it holds, in which order and unit, read from a composed cell.

Keys of the `Dict` observation (README, "Gymnasium environment", has the table):
- `signals`: every bool signal of the signal image (inputs, outputs, handshakes, alarms), in the
  order the cell declares them, 1 = on;
- `values`: every int and float signal (counters, lamp codes, the speed override);
- `states`: the state of every controller's state table (the cell's task table, the conveyor,
  each machine, the pallet handling, the safety monitor when there is one) as an index into its
  table's states, then the robot's current job (0: none yet) and the running task (0: none);
- `holding`: per gripper, what it holds: 0 nothing, 1 a raw part, 2 a finished part;
- `counts`: parts released, completed, in process, waiting (queued on the conveyor), scrapped,
  on the pallet, and the next pallet slot;
- `machine_time_left_s`: per machine, the NC machining time still to run (0 when not machining);
- `time_s`: seconds since the last event (a task's end or a change of the mask), the simulated
  time, and the time left to the episode's duration.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from cell.errors import ScenarioError
from cell.sim.parts import FINISHED, IN_PROCESS, SCRAPPED, WAITING
from controllers.conveyor import ConveyorController
from controllers.machine import MachineController
from controllers.safety import SafetyController
from controllers.statemachine import StateMachine
from controllers.task_controller import TaskCellController

COUNTS: tuple[str, ...] = ("parts_released", "parts_completed", "parts_in_process",
                           "parts_waiting", "parts_scrapped", "parts_on_pallet", "next_slot")
TIMES: tuple[str, ...] = ("since_event_s", "sim_time_s", "time_left_s")
_BIG = np.float32(1e9)


def _machines(cell: Any) -> list[tuple[str, StateMachine]]:
    """(name, state machine) of every controller's table, in a fixed order."""
    ctrls = cell.controllers
    task = task_controller(cell)
    out = [(f"{task.config.name}.state", task.sm), (f"{task.config.name}.pallet_state",
                                                    task.pallet.sm)]
    out += [(c.state_sig, c.sm) for c in ctrls.of_type(ConveyorController)]
    out += [(c.sig["state"], c.sm) for c in ctrls.of_type(MachineController)]
    out += [("safety.state", c.machine) for c in ctrls.of_type(SafetyController)]
    return out


def task_controller(cell: Any) -> TaskCellController:
    """The cell's task controller (the env composes the cell with one; one robot only)."""
    ctrls = cell.controllers.of_type(TaskCellController)
    if len(ctrls) != 1:
        raise ScenarioError(f"{cell.scenario.source or cell.scenario.name}: robots: the "
                            f"WorkCell env drives a cell of one robot, this one has {len(ctrls)}")
    return ctrls[0]


class ObservationLayout:
    """The names behind every element of the observation of one cell, and how to read them."""

    def __init__(self, cell: Any) -> None:
        img = cell.image
        self.signal_names = tuple(n for n in img if img.type_of(n) is bool)
        self.value_names = tuple(n for n in img if img.type_of(n) in (int, float))
        ctrl = task_controller(cell)
        self.grippers = ctrl.config.grippers
        self.machines = ctrl.config.all_machines
        self.tables = tuple((name, sm.table.state_names()) for name, sm in _machines(cell))
        self.jobs = ("", *sorted(cell.program.jobs))
        self.task_names = tuple(t.name for t in ctrl.tasks)
        self.state_names = tuple(n for n, _ in self.tables) + (
            f"{cell.scenario.robot.name}.job", "task")
        self._state_index = tuple({s: i for i, s in enumerate(states)} for _, states in self.tables)
        self._job_index = {j: i for i, j in enumerate(self.jobs)}
        self._task_index = {t: i for i, t in enumerate(self.task_names)}

    def space(self) -> spaces.Dict:
        """The observation space."""
        f32 = np.float32
        nvec = [len(s) for _, s in self.tables] + [len(self.jobs), len(self.task_names)]
        return spaces.Dict({
            "signals": spaces.MultiBinary(len(self.signal_names)),
            "values": spaces.Box(-_BIG, _BIG, (len(self.value_names),), f32),
            "states": spaces.MultiDiscrete(nvec),
            "holding": spaces.MultiDiscrete([3] * len(self.grippers)),
            "counts": spaces.Box(0.0, _BIG, (len(COUNTS),), f32),
            "machine_time_left_s": spaces.Box(0.0, _BIG, (len(self.machines),), f32),
            "time_s": spaces.Box(0.0, _BIG, (len(TIMES),), f32),
        })

    def element_names(self) -> dict[str, tuple[str, ...]]:
        """Every key's element names, in order."""
        return {"signals": self.signal_names, "values": self.value_names,
                "states": self.state_names, "holding": self.grippers, "counts": COUNTS,
                "machine_time_left_s": self.machines, "time_s": TIMES}

    def observe(self, cell: Any, since_event_s: float, duration_s: float) -> dict[str, np.ndarray]:
        """The observation of `cell` now."""
        img, t = cell.image, cell.sim.t
        ctrl = task_controller(cell)
        states = [index[sm.state] for index, (_, sm) in zip(self._state_index, _machines(cell))]
        states.append(self._job_index.get(ctrl.jobs.job, 0))
        states.append(self._task_index[ctrl.task.name] if ctrl.task is not None
                      and ctrl.task.name in self._task_index else 0)
        parts = cell.plant.ledger.parts
        by_state = [p.state for p in parts]
        on_pallet = sum(1 for p in parts if p.state == FINISHED and p.where.startswith("pallet"))
        counts = (len(parts), by_state.count(FINISHED), by_state.count(IN_PROCESS),
                  by_state.count(WAITING), by_state.count(SCRAPPED), on_pallet,
                  ctrl.pallet.next_slot)
        left = [max(0.0, mc.next_timer_s() - t) if mc.sm.state == "machining" else 0.0
                for mc in cell.controllers.of_type(MachineController)]
        return {
            "signals": np.array([img[n] for n in self.signal_names], dtype=np.int8),
            "values": np.array([img[n] for n in self.value_names], dtype=np.float32),
            "states": np.array(states, dtype=np.int64),
            "holding": np.array([ctrl.holding[g] for g in self.grippers], dtype=np.int64),
            "counts": np.array(counts, dtype=np.float32),
            "machine_time_left_s": np.array(left, dtype=np.float32),
            "time_s": np.array([since_event_s, t, max(0.0, duration_s - t)], dtype=np.float32),
        }

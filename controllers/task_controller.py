"""The cell controller with an outside chooser: runs the task table of `controllers.cell_tasks`.

Inputs and outputs: those of `controllers.cell_controller.CellController`, whose conditions,
actions, fault supervision and pallet handling it runs unchanged.

When a task has run to its end the sequence is in the state `ready`, and in that same scan, at
the point of the sequence step where the built-in sequencer would fire its decision, the
chooser is called with a `Decision` (the time, the mask, the task that ended) and returns the
index of the next task in `tasks`. A decision is also due in `ready` whenever the mask changes
(a raw part arrives, a machine completes its cycle, a fault clears) and at the latest
`max_wait_s` after the last one. The mask of a task is its entry transition's guards, the
interlocks of the built-in sequence: a task whose mask is off is never started (counted in
`refused`), and the cell stays in `ready` until the next decision, as it does on `wait`.

States: those of the built-in table, and `ready`. Alarms: those of the cell controller.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from cell.errors import ScenarioError
from cell.signals import SignalImage
from controllers.cell_controller import CellConfig, CellController
from controllers.cell_tasks import (EMPTY, FETCH, FINISHED, HOLDING_NAMES, LOAD, PLACE, RAW,
                                    READY, RECOVER, SWAP, UNLOAD, WAIT, Task, cell_tasks,
                                    task_table)
from controllers.statemachine import Action, Condition, StateMachine
from controllers.table import Table

# A decision is due at least this often while the cell waits in `ready`, s (simulated).
DEFAULT_MAX_WAIT_S = 5.0

CAUSES: tuple[str, ...] = ("start", "task_done", "mask_changed", "wait_limit")


@dataclass(frozen=True)
class Decision:
    """What the chooser is told: the time (s), the mask (one bool per task), the task that
    ended at this scan ("" if none did), why the decision is due (`CAUSES`), and the seconds
    since the last event (a task's end or a change of the mask)."""

    t: float
    mask: tuple[bool, ...]
    ended: str
    cause: str
    since_event_s: float


Chooser = Callable[[Decision], int]


class TaskMachine(StateMachine):
    """A `StateMachine` that calls `on_ready(image, entered)` after its step while in `ready`
    (`entered`: the state was entered in this scan)."""

    def __init__(self, table: Table, conditions: Mapping[str, Condition],
                 actions: Mapping[str, Action], state_signal: str | None,
                 on_ready: Callable[[SignalImage, bool], None]) -> None:
        super().__init__(table, conditions, actions, state_signal)
        self.on_ready = on_ready

    def scan(self, image: SignalImage) -> bool:
        fired = super().scan(image)
        if self.state == READY:
            self.on_ready(image, fired)
        return fired

    def allowed(self, event: str, image: SignalImage) -> bool:
        """Whether `send(event)` would fire now (every guard of an entry transition holds)."""
        comps = self._events[self.state].get(event, ()) if self.state == READY else ()
        return any(all(test(image) for test in c.tests) for c in comps)


class TaskCellController(CellController):
    """Runs the cell's tasks as `chooser` picks them (see the module docstring)."""

    def __init__(self, config: CellConfig, chooser: Chooser,
                 max_wait_s: float = DEFAULT_MAX_WAIT_S) -> None:
        super().__init__(config)
        if not max_wait_s > 0.0:
            raise ScenarioError(f"task controller: max_wait_s must be > 0, got {max_wait_s!r}")
        self.tasks: tuple[Task, ...] = cell_tasks(config)
        self.chooser = chooser
        self.max_wait_s = float(max_wait_s)
        self.holding: dict[str, int] = {g: EMPTY for g in config.grippers}
        conds = dict(self.sm.conditions)
        for g in config.grippers:
            for code, what in enumerate(HOLDING_NAMES):
                conds[f"holds_{what}.{g}"] = Condition(
                    f"holds_{what}.{g}", self._holds(g, code),
                    f"gripper {g} holds {what} (from the tasks run)", interlock=False)
        self.sm = TaskMachine(task_table(config), conds, dict(self.sm.actions),
                              self.state_signal, on_ready=self._ready)
        self.faults.sm = self.sm
        self._index = {m: k for k, m in enumerate(config.all_machines)}
        self.task: Task | None = None       # the task running; None in ready
        self.decisions = 0
        self.refused = 0                    # chosen with the mask off: not started
        self.last_choice = ""
        self.last_refused = False
        self._mask: tuple[bool, ...] | None = None
        self._decided_t = 0.0
        self._event_t = 0.0
        self._drops = 0

    def _holds(self, g: str, code: int) -> Callable[[SignalImage], bool]:
        return lambda img: self.holding[g] == code

    # --- scan --------------------------------------------------------------------------------
    def scan(self, t: float, image: SignalImage) -> None:
        """The cell controller's scan; a part lost in it empties its gripper's holding."""
        super().scan(t, image)
        if self.faults.drops != self._drops:
            self._drops = self.faults.drops
            for g in self.faults.lost:
                self.holding[g] = EMPTY
            self.task = Task(RECOVER, RECOVER)

    def mask(self, image: SignalImage) -> tuple[bool, ...]:
        """One bool per task: may it start now? (`wait` always; all off outside `ready`)."""
        keep = self.target
        out = []
        for task in self.tasks:
            if task.kind == WAIT:
                out.append(True)
                continue
            if task.machine:
                self.serve(self._index[task.machine])
            out.append(self.sm.allowed(task.event, image))
        self.serve(keep)
        return tuple(out)

    def _ready(self, image: SignalImage, entered: bool) -> None:
        t = image.t
        ended = ""
        if entered:
            if self.task is not None:
                ended = self.task.name
                self._finish(self.task)
            self.task = None
        mask = self.mask(image)
        if entered:
            cause = "task_done" if ended else "start"
        elif mask != self._mask:
            cause = "mask_changed"
        elif t - self._decided_t >= self.max_wait_s - 1e-9:
            cause = "wait_limit"
        else:
            return
        if cause != "wait_limit":
            self._event_t = t
        self._mask, self._decided_t = mask, t
        self.decisions += 1
        choice = self.chooser(Decision(t, mask, ended, cause, t - self._event_t))
        self._start(choice, mask, image)

    def _start(self, choice: int, mask: tuple[bool, ...], image: SignalImage) -> None:
        if not 0 <= choice < len(self.tasks):
            raise ScenarioError(f"task controller: choice {choice!r} is not a task index "
                                f"0..{len(self.tasks) - 1}")
        task = self.tasks[choice]
        self.last_choice, self.last_refused = task.name, False
        if task.kind == WAIT:
            return
        if not mask[choice]:       # the shield: a masked task is never started
            self.refused += 1
            self.last_refused = True
            return
        if task.machine:
            self.serve(self._index[task.machine], image)
        if self.sm.send(task.event, image):
            self.task = task

    def _finish(self, task: Task) -> None:
        """What the grippers hold after `task` has run to its end."""
        ug = self.config.unload_gripper
        if task.kind == FETCH:
            self.holding["gA"] = RAW
        elif task.kind == LOAD:
            self.holding["gA"] = EMPTY
        elif task.kind == UNLOAD:
            self.holding[ug] = FINISHED
        elif task.kind == SWAP:
            self.holding["gA"], self.holding["gB"] = EMPTY, FINISHED
        elif task.kind == PLACE:
            self.holding[ug] = EMPTY

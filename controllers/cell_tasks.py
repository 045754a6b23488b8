"""The cell controller's high-level tasks, as units an outside chooser can start.

A task is the stretch of the sequence table (`controllers.sequences`) between two decisions of
the built-in sequencer: `home`, `fetch` (the next raw part from the conveyor), `wait_at.<m>` (to
machine m's door, to wait there), `load.<m>`, `unload.<m>`, `swap.<m>` (double gripper: unload
with B, load with A, in one visit), `place` (on the pallet's next slot). `wait` starts nothing.
The set follows the cell: one `wait_at`, `load` and `unload` (and `swap`) per machine, by name.

The task table is the built-in table cut at its decisions: every transition that leaves a
*decision state* (where the built-in sequencer picks what comes next, `decision_states`) is
replaced by one end transition into the state `ready` (on the trigger that ends the task there,
`END_OF`), and `ready` has one entry transition per task, on the event `task.<name>`, with the
task's guards; the entry's action is the job action that starts the task in the built-in table,
with that action's own output interlocks. Every other transition (inside a task, fault
recovery) is the built-in table's own. So a task runs the same conditions and actions, and its
mask (may it start now?) is the same guards the built-in sequencer waits for. Guards on what the
grippers hold (`holds_raw.gA`, `holds_finished.gB`, `holds_nothing.gA`) keep a raw part off the
pallet and a finished one out of a load: the single gripper's signals cannot tell them apart.
"""

from __future__ import annotations

from dataclasses import dataclass

from controllers.cell_controller import CellConfig
from controllers.sequences import DROP_EVENT, table_for
from controllers.table import State, Table, Transition

READY = "ready"
EVENT_PREFIX = "task."

WAIT, HOME, FETCH, WAIT_AT, LOAD, UNLOAD, SWAP, PLACE = (
    "wait", "home", "fetch", "wait_at", "load", "unload", "swap", "place")
RECOVER = "recover"   # after a dropped part: entered by the fault, never chosen

# What a gripper holds (the task controller tracks it from the tasks it ran).
EMPTY, RAW, FINISHED = 0, 1, 2
HOLDING_NAMES: tuple[str, ...] = ("nothing", "raw", "finished")

# First state and starting job action of each kind of task, as in the built-in tables.
_ENTRY: dict[str, tuple[str, str]] = {
    HOME: ("homing", "job.home"), FETCH: ("picking", "job.pick"),
    WAIT_AT: ("to_machine", "job.wait_machine"), LOAD: ("loading", "job.load"),
    UNLOAD: ("unloading", "job.unload"), SWAP: ("unloading", "job.unload"),
    PLACE: ("placing", "job.place"),
}


@dataclass(frozen=True)
class TaskEnd:
    """Where a task hands the cell back: from `state` on `on` [guards] / actions -> ready."""

    state: str
    on: str
    guards: tuple[str, ...] = ()
    actions: tuple[str, ...] = ()


@dataclass(frozen=True)
class Task:
    """One choice of the chooser: `kind` at `machine` ("" for none), with its entry guards."""

    name: str
    kind: str
    machine: str = ""
    guards: tuple[str, ...] = ()

    @property
    def event(self) -> str:
        """The event of the task table that starts this task."""
        return EVENT_PREFIX + self.name


def decision_states(variant: str, table: Table) -> tuple[str, ...]:
    """The states of the built-in `table` where its sequencer decides what to do next."""
    names = set(table.state_names())
    # One machine, single gripper: the load ends at the cycle start's acknowledgement; with a
    # `cycle_started` state (several machines, or the double gripper) one scan later, there.
    after_load = "cycle_started" if "cycle_started" in names else "cycle_starting"
    common = ("start", "homing", "pick_retracting", "to_machine", "place_retracting",
              "drop_homing", after_load)
    return common + (("unload_retracting",) if variant == "single" else ())


def task_ends(config: CellConfig, table: Table) -> tuple[TaskEnd, ...]:
    """The end transitions into `ready`, one per decision state (plus the double gripper's
    unload on its own, which the built-in sequencer never makes: B full, A empty)."""
    ug = config.unload_gripper
    end_of = {
        "start": TaskEnd("start", "robot_ready"),
        "homing": TaskEnd("homing", "robot_done"),
        "pick_retracting": TaskEnd("pick_retracting", "robot_done", ("grasp_sensed.gA",)),
        "to_machine": TaskEnd("to_machine", "robot_done"),
        "place_retracting": TaskEnd("place_retracting", "robot_done"),
        "drop_homing": TaskEnd("drop_homing", "robot_done"),
        "cycle_started": TaskEnd("cycle_started", "robot_ready"),
        "cycle_starting": TaskEnd("cycle_starting", "cycle_acknowledged", (),
                                  ("cycle_start_off",)),
        "unload_retracting": TaskEnd("unload_retracting", "robot_done", (f"grasp_sensed.{ug}",)),
    }
    ends = tuple(end_of[s] for s in decision_states(config.variant, table))
    if config.variant == "double":
        ends += (TaskEnd("unload_retracting", "robot_done",
                         ("grasp_sensed.gB", "gripper_open.gA")),)
    return ends


def cell_tasks(config: CellConfig) -> tuple[Task, ...]:
    """The chooser's action set for the cell of `config`: wait, home, fetch, per machine
    wait_at / load / unload (/ swap), place; in this order (the action index)."""
    double = config.variant == "double"
    ug = config.unload_gripper
    holds_raw = ("holds_raw.gA", "grasp_sensed.gA")
    a_empty = ("holds_nothing.gA",)
    b_empty = ("holds_nothing.gB", "gripper_open.gB") if double else ()
    tasks = [Task(WAIT, WAIT), Task(HOME, HOME), Task(FETCH, FETCH, guards=a_empty + b_empty)]
    for m in config.all_machines:
        tasks += [Task(f"{WAIT_AT}.{m}", WAIT_AT, m),
                  Task(f"{LOAD}.{m}", LOAD, m, holds_raw),
                  Task(f"{UNLOAD}.{m}", UNLOAD, m,
                       (f"holds_nothing.{ug}", f"gripper_open.{ug}")
                       + (("holds_nothing.gA", "gripper_open.gA") if double else ()))]
        if double:
            tasks.append(Task(f"{SWAP}.{m}", SWAP, m, holds_raw + b_empty))
    tasks.append(Task(PLACE, PLACE, guards=(f"holds_finished.{ug}", f"grasp_sensed.{ug}")))
    return tuple(tasks)


def entry_of(task: Task) -> tuple[str, str]:
    """(first state, starting job action) of `task` (not `wait`)."""
    return _ENTRY[task.kind]


def task_table(config: CellConfig) -> Table:
    """The built-in table of `config` cut at its decisions (see the module docstring).

    The built-in `next_machine` action is left out: the chooser names the machine of each task.
    """
    base = table_for(config.variant, len(config.all_machines))
    decide = set(decision_states(config.variant, base))
    kept = tuple(Transition(tr.source, tr.target, tr.on, tr.guards,
                            tuple(a for a in tr.actions if a != "next_machine"))
                 for tr in base.transitions if tr.source not in decide)
    ends = tuple(Transition(e.state, READY, e.on, e.guards, e.actions)
                 for e in task_ends(config, base))
    tasks = [t for t in cell_tasks(config) if t.kind != WAIT]
    entries = tuple(Transition(READY, entry_of(t)[0], t.event, t.guards, (entry_of(t)[1],))
                    for t in tasks)
    ready = State(READY, "idle", "task done: waiting for the chooser's next task")
    kind = base.name[base.name.index("(") + 1:-1]
    return Table(name=f"cell tasks ({kind})", initial=base.initial,
                 states=base.states + (ready,), transitions=kept + ends + entries,
                 events=(DROP_EVENT, *(t.event for t in tasks)),
                 doc="the built-in sequence cut at its decisions: each task ends in ready, "
                     "where the chooser starts the next one (event task.<name>)")

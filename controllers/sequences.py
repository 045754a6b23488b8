"""The cell controller's sequences as tables: single gripper and double gripper.

Single gripper (lecture notes, "Sequence control"): (1) pick the raw part at the pick position
(machine idle); (2) load it into the fixture (machine idle); (3) machine cycle (robot idle, waiting
at the approach point in front of the door); (4) unload the finished part and place it on the
pallet (machine idle); (5) back to the pick position.

Double gripper (gripper A carries the raw part, gripper B the finished one): pick a raw part with A
and wait in front of the machine while it runs; at cycle complete unload the finished part with B
and load the raw part with A; while the machine runs again place the finished part on the pallet
and fetch the next raw part. The first cycle finds the machine empty and loads directly.

Jobs: every `job.<name>` action starts the robot job `<name>`; `job.place` and
`job.place_retract` start `place.<k>` and `place_retract.<k>` for the pallet slot k in use.

Fault handling, in both tables (conditions and actions in `controllers.cell_faults`):
- missed grasp at the pick (nothing sensed `grasp_timeout_s` after closing): open, close again, up
  to `grasp_retries` times; then alarm `grasp_failed` and wait for a reset;
- part dropped in transfer (event `part_dropped`: grasp lost while carrying): protective stop
  (`r1.stop`), alarm `part_dropped`; after the reset the robot finishes its interrupted move,
  opens the gripper that lost its part, backs out of the station it is at, goes home (the safe
  point) and re-enters the sequence at pick (double gripper: where what it still holds belongs).
"""

from __future__ import annotations

from controllers.table import State, Table, Transition

VARIANTS: tuple[str, ...] = ("single", "double")

_HOME_AND_PICK_JOBS: tuple[str, ...] = ("home", "pick", "pick_retract")

# The states in which the robot is at the pick position or on its way in or out (the pick, the
# grasp and its retries, the retract): a robot sharing the pick holds the zone through them.
PICK_STATES: tuple[str, ...] = ("picking", "grasping", "regrasp_opening", "grasp_fault",
                                "pick_retracting")


# Robot jobs that go to one machine: with several machines each has its own, `<job>.<machine>`.
MACHINE_JOBS: tuple[str, ...] = ("wait_machine", "load", "load_retract", "unload", "unload_retract")


def machine_job(base: str, machine: str, n_machines: int = 1) -> str:
    """`base.<machine>`: one naming rule for a cell with one machining centre or several
    (`load.mc1`, `mc_fixture.mc2`); `n_machines` is kept for callers that pass it."""
    return f"{base}.{machine}"


def required_jobs(variant: str, n_slots: int, machines: tuple[str, ...] = ("mc1",)) -> tuple[str, ...]:
    """Names of the robot jobs the cell controller starts for `variant` with `n_slots` slots
    (with several `machines`, each machine's own `MACHINE_JOBS`, see `machine_job`)."""
    if variant not in VARIANTS:
        raise ValueError(f"variant {variant!r} is not one of {VARIANTS}")
    slots = tuple(f"place.{k}" for k in range(n_slots))
    retracts = tuple(f"place_retract.{k}" for k in range(n_slots))
    per_machine = tuple(machine_job(j, m, len(machines)) for m in machines for j in MACHINE_JOBS)
    return _HOME_AND_PICK_JOBS + per_machine + slots + retracts


def _states(names_docs: tuple[tuple[str, str], ...]) -> tuple[State, ...]:
    # The robot works in every state of the sequence; waits at an interlock are re-categorised
    # by the interlock's own category (starved at the conveyor, idle at the machine, ...).
    return tuple(State(n, "idle" if n == "start" else "busy", d) for n, d in names_docs)


# States of fault recovery; a robot stopped by a fault counts as blocked.
FAULT_STATES: tuple[State, ...] = (
    State("regrasp_opening", "busy", "missed grasp: gripper A opening to grasp again"),
    State("grasp_fault", "blocked", "missed grasp after every retry: alarm, waiting for reset"),
    State("drop_stopped", "blocked", "part dropped in transfer: protective stop, alarm, waiting "
          "for reset"),
    State("drop_resuming", "busy", "reset given: the robot finishes its interrupted move"),
    State("drop_opening", "busy", "opening the gripper that lost its part"),
    State("drop_retracting", "busy", "robot backing out of the station it stopped at"),
    State("drop_homing", "busy", "robot to home, the safe point, before the next part"),
)
FAULT_STATE_NAMES: frozenset[str] = frozenset(s.name for s in FAULT_STATES)
DROP_EVENT = "part_dropped"

_FAULT_TRANSITIONS: tuple[Transition, ...] = (
    Transition("grasping", "regrasp_opening", "grasp_missed.gA", ("grasp_retry_left",),
               ("open.gA", "count.retry")),
    Transition("grasping", "grasp_fault", "grasp_missed.gA", ("no_grasp_retry_left",),
               ("open.gA", "alarm_on.grasp_failed")),
    Transition("regrasp_opening", "grasping", "gripper_open.gA", (), ("close.gA",)),
    Transition("grasp_fault", "picking", "fault_reset", ("gripper_open.gA",),
               ("alarm_off.grasp_failed", "job.pick")),
    Transition("*", "drop_stopped", DROP_EVENT, (), ("stop_on", "alarm_on.part_dropped")),
    Transition("drop_stopped", "drop_resuming", "fault_reset", (),
               ("stop_off", "alarm_off.part_dropped")),
    Transition("drop_resuming", "drop_opening", "robot_done", (), ("open.lost",)),
    Transition("drop_opening", "drop_retracting", "lost_gripper_open", ("station_retract_needed",),
               ("job.drop_retract",)),
    Transition("drop_opening", "drop_homing", "lost_gripper_open", ("no_station_retract",),
               ("job.home",)),
    Transition("drop_retracting", "drop_homing", "robot_done", (), ("job.home",)),
)


_SINGLE_STATES = _states((
    ("start", "power on: wait until the robot takes jobs"),
    ("homing", "robot moving to home"),
    ("picking", "robot moving to the raw part at the pick position"),
    ("grasping", "gripper A closing on the raw part"),
    ("pick_retracting", "robot lifting the raw part off the conveyor"),
    ("loading", "robot putting the raw part into the fixture"),
    ("clamping", "fixture clamping the raw part (gripper still holds it)"),
    ("releasing_in_fixture", "gripper A opening in the fixture"),
    ("load_retracting", "robot leaving the machine"),
    ("cycle_starting", "cycle start requested, waiting for the machine to take it"),
    ("to_machine", "robot to the approach point; waits there for cycle complete"),
    ("unloading", "robot reaching the finished part in the fixture"),
    ("grasping_finished", "gripper A closing on the finished part"),
    ("unclamping", "fixture unclamping the finished part"),
    ("unload_retracting", "robot taking the finished part out of the machine"),
    ("placing", "robot putting the finished part on the pallet slot"),
    ("releasing_on_pallet", "gripper A opening on the pallet slot"),
    ("place_retracting", "robot leaving the pallet"),
)) + FAULT_STATES

SINGLE = Table(
    name="cell (single gripper)",
    initial="start",
    states=_SINGLE_STATES,
    events=(DROP_EVENT,),
    doc="pick -> load -> machine cycle (robot waits) -> unload -> place -> pick",
    transitions=(
        Transition("start", "homing", "robot_ready", (), ("job.home",)),
        Transition("homing", "picking", "robot_done", (), ("job.pick",)),
        Transition("picking", "grasping", "robot_done", ("raw_part_present",), ("close.gA",)),
        Transition("grasping", "pick_retracting", "grasp_sensed.gA", (),
                   ("job.pick_retract", "count.pick")),
        Transition("pick_retracting", "loading", "robot_done", ("grasp_sensed.gA",),
                   ("job.load",)),
        Transition("loading", "clamping", "robot_done", (), ("clamp_req",)),
        Transition("clamping", "releasing_in_fixture", "part_clamped", (),
                   ("clamp_req_off", "open.gA", "count.load")),
        Transition("releasing_in_fixture", "load_retracting", "gripper_open.gA", (),
                   ("job.load_retract",)),
        Transition("load_retracting", "cycle_starting", "robot_done", ("robot_clear",),
                   ("cycle_start",)),
        Transition("cycle_starting", "to_machine", "cycle_acknowledged", (),
                   ("cycle_start_off", "job.wait_machine")),
        Transition("to_machine", "unloading", "robot_done", ("machine_ready", "cycle_complete"),
                   ("job.unload",)),
        Transition("unloading", "grasping_finished", "robot_done", ("part_in_fixture",),
                   ("close.gA",)),
        Transition("grasping_finished", "unclamping", "grasp_sensed.gA", (), ("unclamp_req",)),
        Transition("unclamping", "unload_retracting", "part_unclamped", ("grasp_sensed.gA",),
                   ("unclamp_req_off", "job.unload_retract", "count.unload")),
        Transition("unload_retracting", "placing", "robot_done", ("grasp_sensed.gA",),
                   ("job.place",)),
        Transition("placing", "releasing_on_pallet", "robot_done", (), ("open.gA",)),
        Transition("releasing_on_pallet", "place_retracting", "gripper_open.gA", (),
                   ("job.place_retract", "count.place")),
        Transition("place_retracting", "picking", "robot_done", (), ("job.pick",)),
        *_FAULT_TRANSITIONS,
        Transition("drop_homing", "picking", "robot_done", (), ("job.pick",)),
    ),
)

_DOUBLE_STATES = _states((
    ("start", "power on: wait until the robot takes jobs"),
    ("homing", "robot moving to home"),
    ("picking", "robot moving gripper A to the raw part at the pick position"),
    ("grasping", "gripper A closing on the raw part"),
    ("pick_retracting", "robot lifting the raw part off the conveyor"),
    ("to_machine", "robot to the approach point; waits there while the machine runs"),
    ("unloading", "robot reaching the finished part with gripper B"),
    ("grasping_finished", "gripper B closing on the finished part"),
    ("unclamping", "fixture unclamping the finished part"),
    ("unload_retracting", "robot taking the finished part out with gripper B"),
    ("loading", "robot putting the raw part into the fixture with gripper A"),
    ("clamping", "fixture clamping the raw part (gripper A still holds it)"),
    ("releasing_in_fixture", "gripper A opening in the fixture"),
    ("load_retracting", "robot leaving the machine"),
    ("cycle_starting", "cycle start requested, waiting for the machine to take it"),
    ("cycle_started", "machine running: to the pallet if B holds a part, else to the conveyor"),
    ("placing", "robot putting the finished part (gripper B) on the pallet slot"),
    ("releasing_on_pallet", "gripper B opening on the pallet slot"),
    ("place_retracting", "robot leaving the pallet"),
)) + FAULT_STATES

DOUBLE = Table(
    name="cell (double gripper)",
    initial="start",
    states=_DOUBLE_STATES,
    events=(DROP_EVENT,),
    doc="pick (A) -> wait at machine -> unload (B) -> load (A) -> cycle start -> place (B) -> pick",
    transitions=(
        Transition("start", "homing", "robot_ready", (), ("job.home",)),
        Transition("homing", "picking", "robot_done", ("gripper_open.gB",), ("job.pick",)),
        Transition("picking", "grasping", "robot_done", ("raw_part_present",), ("close.gA",)),
        Transition("grasping", "pick_retracting", "grasp_sensed.gA", (),
                   ("job.pick_retract", "count.pick")),
        Transition("pick_retracting", "to_machine", "robot_done", ("grasp_sensed.gA",),
                   ("job.wait_machine",)),
        Transition("to_machine", "unloading", "robot_done", ("machine_ready", "cycle_complete"),
                   ("job.unload",)),
        Transition("to_machine", "loading", "robot_done", ("machine_ready", "fixture_empty"),
                   ("job.load",)),
        Transition("unloading", "grasping_finished", "robot_done", ("part_in_fixture",),
                   ("close.gB",)),
        Transition("grasping_finished", "unclamping", "grasp_sensed.gB", (), ("unclamp_req",)),
        Transition("unclamping", "unload_retracting", "part_unclamped", ("grasp_sensed.gB",),
                   ("unclamp_req_off", "job.unload_retract", "count.unload")),
        Transition("unload_retracting", "loading", "robot_done",
                   ("grasp_sensed.gB", "grasp_sensed.gA"), ("job.load",)),
        Transition("loading", "clamping", "robot_done", (), ("clamp_req",)),
        Transition("clamping", "releasing_in_fixture", "part_clamped", (),
                   ("clamp_req_off", "open.gA", "count.load")),
        Transition("releasing_in_fixture", "load_retracting", "gripper_open.gA", (),
                   ("job.load_retract",)),
        Transition("load_retracting", "cycle_starting", "robot_done", ("robot_clear",),
                   ("cycle_start",)),
        Transition("cycle_starting", "cycle_started", "cycle_acknowledged", (),
                   ("cycle_start_off",)),
        Transition("cycle_started", "placing", "grasp_sensed.gB", (), ("job.place",)),
        Transition("cycle_started", "picking", "gripper_open.gB", (), ("job.pick",)),
        Transition("placing", "releasing_on_pallet", "robot_done", (), ("open.gB",)),
        Transition("releasing_on_pallet", "place_retracting", "gripper_open.gB", (),
                   ("job.place_retract", "count.place")),
        Transition("place_retracting", "picking", "robot_done", (), ("job.pick",)),
        *_FAULT_TRANSITIONS,
        # re-enter where what the grippers still hold belongs
        Transition("drop_homing", "picking", "robot_done", ("gripper_open.gA", "gripper_open.gB"),
                   ("job.pick",)),
        Transition("drop_homing", "to_machine", "robot_done", ("grasp_sensed.gA",
                                                               "gripper_open.gB"),
                   ("job.wait_machine",)),
        Transition("drop_homing", "placing", "robot_done", ("grasp_sensed.gB",), ("job.place",)),
    ),
)


# --- several machines ------------------------------------------------------------------------
# One robot serving several machining centres (lecture notes, "Robot-centred work cell: single
# robot servicing 1 or more production machines") serves them in turn, round robin: the machine
# being served is the cell controller's *target*; every machine-side condition and action of the
# tables reads and writes the target's signals. The target moves on to the next machine as soon
# as the machine just loaded has taken its cycle start (`next_machine`), so the robot works at
# the other machines while this one machines. With one machine the tables above are used as they
# are.
_NEXT_SINGLE = Transition("cycle_starting", "to_machine", "cycle_acknowledged", (),
                          ("cycle_start_off", "job.wait_machine"))
_NEXT_DOUBLE = Transition("cycle_starting", "cycle_started", "cycle_acknowledged", (),
                          ("cycle_start_off",))


def _several(table: Table, replaced: Transition, added: tuple[Transition, ...],
             states: tuple[State, ...], n: int, doc: str) -> Table:
    i = table.transitions.index(replaced)
    kind = table.name[table.name.index("(") + 1:-1]
    return Table(name=f"cell ({kind}, {n} machines)", initial=table.initial,
                 states=table.states + states, events=table.events, doc=doc,
                 transitions=table.transitions[:i] + added + table.transitions[i + 1:])


def _single_several(n: int) -> Table:
    # Single gripper: once the machine just loaded runs, the robot (empty) turns to the next
    # machine: a raw part for it when its fixture is empty, else to its door to wait for its cycle
    # to complete, unload it, place the part, and fetch it a raw part.
    added = (
        Transition("cycle_starting", "cycle_started", "cycle_acknowledged", (),
                   ("cycle_start_off", "next_machine")),
        Transition("cycle_started", "picking", "fixture_empty", (), ("job.pick",)),
        Transition("cycle_started", "to_machine", "part_in_fixture", (), ("job.wait_machine",)),
    )
    state = _states((("cycle_started", "machine running: to the next machine, or to the conveyor "
                                       "for its raw part when its fixture is empty"),))
    return _several(SINGLE, _NEXT_SINGLE, added, state, n,
                    "pick -> load machine k -> cycle start k -> next machine k+1: pick for it when "
                    "empty, else wait, unload, place, pick -> load k+1 ...")


def _double_several(n: int) -> Table:
    # Double gripper: the same swap at each machine in turn; after a cycle start the raw part
    # fetched next goes to the next machine.
    added = (Transition("cycle_starting", "cycle_started", "cycle_acknowledged", (),
                        ("cycle_start_off", "next_machine")),)
    return _several(DOUBLE, _NEXT_DOUBLE, added, (), n,
                    "pick (A) -> wait at machine k -> unload (B) -> load (A) -> cycle start k -> "
                    "place (B) -> pick -> machine k+1 ...")


def table_for(variant: str, n_machines: int = 1) -> Table:
    """The sequence table of `variant` ("single" or "double") for a cell of `n_machines`."""
    if variant not in VARIANTS:
        raise ValueError(f"variant {variant!r} is not one of {VARIANTS}")
    if n_machines < 1:
        raise ValueError(f"a cell has at least one machine, got {n_machines}")
    if n_machines == 1:
        return SINGLE if variant == "single" else DOUBLE
    return _single_several(n_machines) if variant == "single" else _double_several(n_machines)


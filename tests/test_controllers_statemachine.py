"""The table-driven state machine: soundness checks, printing, forbidden events, time accounting."""

from __future__ import annotations

import pytest

from cell.errors import SequenceError
from cell.signals import SignalImage
from controllers.cell_controller import CellConfig, CellController
from controllers.conveyor import CONVEYOR_TABLE, ConveyorConfig, ConveyorController
from controllers.machine import MACHINE_TABLE, MachineConfig, MachineController
from controllers.pallet import PALLET_TABLE
from controllers.scan import build_controllers
from controllers.sequences import DOUBLE, SINGLE, required_jobs
from controllers.statemachine import Action, Condition, StateMachine
from controllers.table import State, Table, Transition, check, format_table


def _bindings(sm: StateMachine) -> tuple[list[str], dict[str, tuple[str, ...]]]:
    return list(sm.conditions), {a: x.guards for a, x in sm.actions.items()}


@pytest.mark.parametrize("variant", ["single", "double"])
def test_shipped_cell_tables_are_sound(variant: str) -> None:
    cell = CellController(CellConfig(variant=variant))
    assert check(cell.sm.table, *_bindings(cell.sm)) == []
    assert check(cell.pallet.sm.table, *_bindings(cell.pallet.sm)) == []


@pytest.mark.parametrize("table", [SINGLE, DOUBLE, MACHINE_TABLE, CONVEYOR_TABLE, PALLET_TABLE],
                         ids=lambda t: t.name)
def test_shipped_tables_have_no_unreachable_states_or_dead_ends(table: Table) -> None:
    assert check(table) == []


def test_machine_and_conveyor_bindings_are_complete() -> None:
    m = MachineController(MachineConfig())
    c = ConveyorController(ConveyorConfig())
    assert check(m.sm.table, *_bindings(m.sm)) == []
    assert check(c.sm.table, *_bindings(c.sm)) == []


def test_check_finds_unreachable_states_dead_ends_and_unknown_names() -> None:
    t = Table("toy", "a", (State("a"), State("b"), State("c"), State("d", final=True)),
              (Transition("a", "b", "go"), Transition("c", "a", "go"),
               Transition("b", "x", "go", ("nope",), ("act",))))
    problems = check(t, ["go"], {"act": ("missing",)})
    text = "\n".join(problems)
    assert "'x'" in text and "unknown state" in text
    assert "'c' is unreachable" in text and "'d' is unreachable" in text
    assert "'b' is a dead end" not in text  # b has a transition (to the unknown x)
    assert "guard 'nope'" in text and "action 'act' guard 'missing'" in text
    dead = Table("dead", "a", (State("a"), State("b")), (Transition("a", "b", "go"),))
    assert check(dead) == ["dead: state 'b' is a dead end (no transition leaves it)"]


def test_unsound_table_is_refused_at_construction() -> None:
    t = Table("toy", "a", (State("a"), State("b")), (Transition("a", "b", "go"),))
    with pytest.raises(SequenceError, match="dead end"):
        StateMachine(t, {"go": Condition("go", lambda img: True)}, {})


@pytest.mark.parametrize("variant", ["single", "double"])
def test_describe_prints_every_transition_as_a_row(variant: str) -> None:
    ctl = build_controllers(CellConfig(variant=variant), MachineConfig())
    text = ctl.describe()
    assert "state" in text and "guards" in text and "actions" in text and "next" in text
    table = SINGLE if variant == "single" else DOUBLE
    cell_text = format_table(table)
    assert len(cell_text.splitlines()) == len(table.transitions) + 4 + bool(table.doc)
    for tr in table.transitions:
        assert any(line.startswith(tr.source) and line.rstrip().endswith(tr.target)
                   for line in cell_text.splitlines())
    # output interlocks show with the action they guard
    assert "part_clamped (cycle_start)" in text
    assert "robot_clear (accept_cycle, close_door)" in text


@pytest.mark.parametrize("variant,n", [("single", 3), ("double", 5)])
def test_required_jobs_names(variant: str, n: int) -> None:
    jobs = required_jobs(variant, n)
    assert len(jobs) == len(set(jobs)) == 8 + 2 * n
    assert {"home", "pick", "wait_machine.mc1", "place.0", f"place_retract.{n - 1}"} <= set(jobs)


def _machine_image() -> tuple[MachineController, SignalImage]:
    m = MachineController(MachineConfig())
    img = SignalImage()
    for name in ("door_open", "door_closed", "clamp_closed", "clamp_open", "part_present",
                 "spindle_running"):
        img.declare(f"mc1.{name}", "DI", name in ("door_open", "clamp_open"))
    for name in ("door_cmd", "clamp_cmd", "spindle_cmd"):
        img.declare(f"mc1.{name}", "DO", False)
    img.declare("mc1.lamp", "DO", 0)
    img.declare("r1.in_zone.mc1", "DI", False)
    m.declare(img)
    img.require(m.signals(), "machine")
    return m, img


def test_forbidden_event_raises_and_leaves_the_state() -> None:
    m, img = _machine_image()
    for k in range(1, 4):
        img.set_time(0.01 * k)
        m.scan(img.t, img)
    assert m.state == "empty"
    with pytest.raises(SequenceError, match="'reset' is forbidden in state 'empty'"):
        m.send("reset", img)
    assert m.state == "empty"
    assert m.send("fault", img) is True
    assert m.state == "fault" and img["mc1.lamp"] == 3 and img["mc1.ready"] is False
    with pytest.raises(SequenceError, match="forbidden in state 'fault'"):
        m.send("fault", img)
    assert m.state == "fault"
    with pytest.raises(SequenceError, match="unknown event 'explode'"):
        m.send("explode", img)
    assert m.send("reset", img) is True
    assert m.state == "door_opening"


def test_event_with_unmet_guard_is_refused_without_changing_state() -> None:
    m, img = _machine_image()
    m.send("fault", img)
    img["mc1.spindle_running"] = True  # reset needs the spindle to stand
    assert m.send("reset", img) is False
    assert m.state == "fault"


def _toy() -> tuple[StateMachine, SignalImage]:
    img = SignalImage()
    img.declare("x", "DI", False)
    img.declare("y", "DI", False)
    img.declare("out", "DO", False)
    t = Table("toy", "a", (State("a", "idle"), State("b", "busy")),
              (Transition("a", "b", "x_on", ("y_on",), ("set_out",)),
               Transition("b", "a", "x_off", (), ("clear_out",))))
    conds = {"x_on": Condition("x_on", lambda i: i["x"] is True, category="starved"),
             "y_on": Condition("y_on", lambda i: i["y"] is True, category="blocked"),
             "x_off": Condition("x_off", lambda i: i["x"] is False)}
    acts = {"set_out": Action("set_out", lambda i: i.__setitem__("out", True)),
            "clear_out": Action("clear_out", lambda i: i.__setitem__("out", False))}
    return StateMachine(t, conds, acts), img


def test_wait_time_is_attributed_to_the_first_unmet_condition() -> None:
    sm, img = _toy()
    dt = 0.01
    schedule = {100: ("x", True), 250: ("y", True), 400: ("x", False)}  # scan index -> write
    for k in range(1, 501):
        img.set_time(k * dt)
        if k in schedule:
            img[schedule[k][0]] = schedule[k][1]
        sm.scan(img)
    # Scan k accounts the interval ending at k*dt to what scan k-1 found blocking. The first
    # scan in a state knows no blocking yet (state category). Back in a after 400, x_on again.
    assert sm.wait_time_s["x_on"] == pytest.approx((99 + 99) * dt)
    assert sm.wait_time_s["y_on"] == pytest.approx(150 * dt)
    assert sm.state_time_s["a"] == pytest.approx(250 * dt + 100 * dt)
    assert sm.state_time_s["b"] == pytest.approx(150 * dt)
    cats = sm.time_by_category()
    assert cats["starved"] == pytest.approx(198 * dt)
    assert cats["blocked"] == pytest.approx(150 * dt)
    assert cats["idle"] == pytest.approx(2 * dt)
    assert cats["busy"] == pytest.approx(150 * dt)
    assert sum(cats.values()) == pytest.approx(500 * dt)
    assert img["out"] is False and sm.transitions_fired == 2


def test_output_interlock_of_an_action_holds_the_transition() -> None:
    img = SignalImage()
    img.declare("go", "DI", True)
    img.declare("safe", "DI", False)
    t = Table("t", "a", (State("a"), State("b")),
              (Transition("a", "b", "go", (), ("act",)), Transition("b", "a", "go")))
    sm = StateMachine(t, {"go": Condition("go", lambda i: i["go"] is True),
                          "safe": Condition("safe", lambda i: i["safe"] is True)},
                      {"act": Action("act", lambda i: None, ("safe",))})
    img.set_time(0.01)
    assert sm.scan(img) is False and sm.waiting_for == "safe"
    img["safe"] = True
    assert sm.scan(img) is True and sm.state == "b"


def test_time_waiting_counts_from_the_scan_that_found_the_block() -> None:
    sm, img = _toy()
    img.set_time(0.5)
    sm.scan(img)
    assert sm.waiting_for == "x_on" and sm.time_waiting(2.0) == pytest.approx(1.5)
    img["x"] = True
    img.set_time(0.6)
    sm.scan(img)
    assert sm.waiting_for == "y_on" and sm.time_waiting(0.7) == pytest.approx(0.1)
    img["y"] = True
    img.set_time(0.7)
    sm.scan(img)
    assert sm.state == "b" and sm.waiting_for is None and sm.time_waiting(5.0) == 0.0

"""The cell controller's tasks for an outside chooser, against the built-in tables and fake plant.

The task table must be the built-in sequence cut at its decisions (nothing else changed), its
station tasks guarded at least as the built-in sequence guards the same moves, the built-in
sequencer as a policy must start the same robot jobs at the same scans as the built-in cell
controller, and a random chooser that respects the mask must never make the fake plant report
a violation (its own checks: door, spindle, clamp, raw parts on the pallet, drops).
"""

from __future__ import annotations

import numpy as np
import pytest

from cell.gym.policy import MaskedRandomPolicy, SequencerPolicy
from controllers.cell_controller import CellConfig, CellController
from controllers.cell_tasks import (FETCH, LOAD, PLACE, READY, SWAP, UNLOAD, cell_tasks,
                                    decision_states, entry_of, task_table)
from controllers.sequences import table_for
from controllers.task_controller import Decision, TaskCellController
from harness import Harness

CONFIGS = [CellConfig(variant=v, machines=ms, machine=ms[0] if ms else "mc1")
           for v in ("single", "double") for ms in ((), ("mc1", "mc2"), ("mc1", "mc2", "mc3"))]
IDS = [f"{c.variant}-{len(c.all_machines)}mc" for c in CONFIGS]


def _chooser_never_called(decision: Decision) -> int:
    raise AssertionError("no decision in a table test")


@pytest.mark.parametrize("config", CONFIGS, ids=IDS)
def test_the_task_table_is_the_builtin_table_cut_at_its_decisions(config: CellConfig) -> None:
    base = table_for(config.variant, len(config.all_machines))
    table = task_table(config)
    TaskCellController(config, _chooser_never_called)   # the state machine checks soundness
    decide = set(decision_states(config.variant, base))
    kept = [tr for tr in base.transitions if tr.source not in decide]
    # every other built-in transition is there as it was (the chooser names the machine)
    for tr in kept:
        assert any(t.source == tr.source and t.target == tr.target and t.on == tr.on
                   and t.guards == tr.guards
                   and t.actions == tuple(a for a in tr.actions if a != "next_machine")
                   for t in table.transitions), tr
    # every decision state hands over to ready, and only ready starts a task
    for s in decide:
        assert [t.target for t in table.transitions if t.source == s] == [READY]
    entries = [t for t in table.transitions if t.source == READY]
    assert len(entries) == len(cell_tasks(config)) - 1    # all but wait
    assert all(table.is_event(t.on) for t in entries)


@pytest.mark.parametrize("config", CONFIGS, ids=IDS)
def test_station_tasks_are_guarded_as_the_builtin_sequence_guards_them(config: CellConfig) -> None:
    """A built-in decision into a station (pick, fixture, slot) holds guards that the task
    into the same state, by the same job action, holds too (its own or its action's)."""
    ctrl = TaskCellController(config, _chooser_never_called)
    base = table_for(config.variant, len(config.all_machines))
    decide = set(decision_states(config.variant, base))
    tasks = [t for t in ctrl.tasks if t.kind in (FETCH, LOAD, UNLOAD, SWAP, PLACE)]
    checked = 0
    for tr in base.transitions:
        if tr.source not in decide:
            continue
        matching = [t for t in tasks if entry_of(t) == (tr.target, tr.actions[-1])]
        for task in matching:
            held = set(task.guards) | set(ctrl.sm.actions[entry_of(task)[1]].guards)
            needed = set(tr.guards) - {"robot_done"}
            # the double gripper's swap and its lone unload split one built-in move by what A holds
            assert needed <= held | {"grasp_sensed.gA"}, (tr, task)
            checked += 1
    assert checked >= 4


def _sequencer_chooser(h: Harness, policy: SequencerPolicy):
    names = [n for n in h.image if h.image.type_of(n) is bool]

    def choose(decision: Decision) -> int:
        obs = {"signals": np.array([h.image[n] for n in names], dtype=np.int8)}
        return policy(obs, {"action_mask": np.array(decision.mask), "task_ended": decision.ended})
    return choose, names


def _task_harness(variant: str, make_chooser) -> Harness:
    holder: list = []

    def make_cell(cfg: CellConfig) -> CellController:
        return TaskCellController(cfg, lambda d: holder[0](d))

    h = Harness(variant, n_slots=4, machining_time_s=8.0, make_cell=make_cell)
    holder.append(make_chooser(h))
    return h


def _job_starts(h: Harness) -> list[tuple[float, object]]:
    return [(round(t, 6), v) for t, n, v in h.image.changes if n == "r1.job"]


@pytest.mark.parametrize("variant", ["single", "double"])
def test_sequencer_policy_starts_the_same_jobs_at_the_same_scans(variant: str) -> None:
    builtin = Harness(variant, n_slots=4, machining_time_s=8.0)
    builtin.run_for(120.0)

    def make(h: Harness):
        names = [n for n in h.image if h.image.type_of(n) is bool]
        tasks = [t.name for t in cell_tasks(h.cfg)]
        return _sequencer_chooser(h, SequencerPolicy(tasks, names))[0]

    tasks = _task_harness(variant, make)
    tasks.run_for(120.0)
    assert len(_job_starts(builtin)) > 30
    assert _job_starts(tasks) == _job_starts(builtin)
    assert tasks.place_times() == builtin.place_times()
    assert tasks.plant.violations == builtin.plant.violations == []


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("variant", ["single", "double"])
def test_a_random_masked_chooser_never_violates_an_interlock(variant: str, seed: int) -> None:
    policy = MaskedRandomPolicy(seed)

    def make(h: Harness):
        return lambda d: policy({}, {"action_mask": np.array(d.mask)})

    h = _task_harness(variant, make)
    h.run_for(150.0)
    ctrl = h.cell
    p = h.plant
    assert ctrl.decisions > 20
    assert p.violations == []
    assert p.dropped == []
    in_cell = {g.holding.pid for g in p.grippers.values() if g.holding is not None}
    in_cell |= {p.fixture.pid} if p.fixture is not None else set()
    conveyor = [q.pid for q in p.queue] + ([p.at_pick.pid] if p.at_pick is not None else [])
    done = [q.pid for q in p.slots if q is not None] + [q.pid for x in p.pallets_done for q in x]
    assert sorted([*in_cell, *conveyor, *done]) == list(range(p.parts_released()))


def test_a_masked_choice_is_never_started_and_the_cell_waits() -> None:
    """At power on only wait, home, wait_at (and fetch, once a part is there) are allowed:
    choosing place starts nothing, is counted, and the next decision comes from ready."""
    choices = iter(["place", "place"])
    seen: list[Decision] = []

    def make(h: Harness):
        names = [t.name for t in cell_tasks(h.cfg)]

        def choose(d: Decision) -> int:
            seen.append(d)
            return names.index(next(choices, "wait"))
        return choose

    h = _task_harness("single", make)
    h.run_for(12.0)
    ctrl = h.cell
    names = [t.name for t in ctrl.tasks]
    assert seen[0].cause == "start" and not seen[0].mask[names.index("place")]
    assert ctrl.refused == 2 and ctrl.state == READY
    assert [v for _, n, v in h.image.changes if n == "r1.job"] == []
    assert len(seen) >= 3 and {d.cause for d in seen[1:]} <= {"mask_changed", "wait_limit"}

"""The plant side's per-scan shortcuts of issue 6 give the same answers as the direct computation.

References: MuJoCo's own `mj_ray` per slot and `data.xpos` rows; numpy's `array_equal`, `max` and
boolean indexing as the quiescence test wrote them before; per-signal writes to the image; the
contact watch's full computation on every call. Seeded randomness, never on wall time.
"""

from __future__ import annotations

import types

import mujoco
import numpy as np
import pytest

from cell.errors import ScenarioError
from cell.runner import build_cell, scenario_with
from cell.scenario import load
from cell.signals import SignalImage
from cell.sim.loop import Contacts, Simulation
from cell.sim.slot_eyes import BEAM_START_BELOW_M, BLOCKED_WITHIN_M


@pytest.fixture(scope="module")
def cell():
    c = build_cell(scenario_with(load("robot_centred"), 0, 5.0, 1))
    c.sim.advance(1.0)
    return c


def _rays(plant) -> list[bool]:
    """Every slot's beam cast directly with mj_ray."""
    m, d, eyes = plant.m, plant.d, plant.pallet.eyes
    up, geom = np.array([0.0, 0.0, 1.0]), np.zeros(1, dtype=np.int32)
    out = []
    for site, board in zip(eyes.sites, eyes._board):
        start = d.site_xpos[site] - BEAM_START_BELOW_M * up
        dist = mujoco.mj_ray(m, d, start, up, None, 0, board, geom)
        out.append(0.0 <= dist <= BLOCKED_WITHIN_M + BEAM_START_BELOW_M)
    return out


@pytest.mark.parametrize("on_slots, lift_m", [((), 0.0), ((0, 3), 0.0), ((1, 2, 4, 5), 0.0),
                                              ((0, 5), 0.05)])
def test_slot_eyes_equal_mj_ray(on_slots: tuple[int, ...], lift_m: float) -> None:
    c = build_cell(scenario_with(load("robot_centred"), 0, 1.0, 1))
    plant = c.plant
    m, d, cmap = plant.m, plant.d, plant.cmap
    for k, pool in zip(on_slots, range(len(cmap.part_bodies))):
        adr = cmap.part_qpos[pool]
        d.qpos[adr:adr + 3] = d.site_xpos[cmap.slot_sites[k]] + (0.0, 0.0, plant.half[2] + lift_m)
        d.qpos[adr + 3:adr + 7] = (1, 0, 0, 0)
    mujoco.mj_forward(m, d)
    seen = plant.pallet.eyes.read()
    assert seen == _rays(plant)
    expected = [k in on_slots and lift_m == 0.0 for k in range(len(cmap.slot_sites))]
    assert seen == expected


def test_part_positions_equal_xpos_rows(cell) -> None:
    plant = cell.plant
    ref = [plant.d.xpos[b].tolist() for b in plant.cmap.part_bodies]
    assert plant._part_positions() == ref
    assert plant._part_rows is not None   # the pool's bodies are consecutive as built


def test_assign_equals_item_writes() -> None:
    rng = np.random.default_rng(6)
    decl = [("a", "DI", False), ("b", "AI", 0.0), ("c", "INT", 0), ("d", "DO", True)]
    fast, ref = SignalImage(), SignalImage()
    for img in (fast, ref):
        for name, kind, initial in decl:
            img.declare(name, kind, initial)
    names = [n for n, _, _ in decl]
    for i in range(50):
        values = [np.bool_(rng.random() < 0.5), float(rng.integers(3)), int(rng.integers(2)),
                  bool(rng.random() < 0.5)]
        for img in (fast, ref):
            img.set_time(i * 0.01)
        fast.assign(names, values)
        for name, value in zip(names, values):
            ref[name] = value
    assert fast.changes == ref.changes and fast.snapshot() == ref.snapshot()
    assert all(type(v) is type(w) for (_, _, v), (_, _, w) in zip(fast.changes, ref.changes))
    with pytest.raises(ScenarioError, match="unknown signal"):
        fast.assign(["nope"], [True])


def _ref_unchanged(quiet, before: list[np.ndarray]) -> bool:
    return all(np.array_equal(a, b) for a, b in zip(quiet._watched, before))


def _ref_still(quiet) -> bool:
    d, m = quiet.d, quiet.m
    others = np.ones(m.nv, dtype=bool)
    others[quiet._sp_dof] = False
    if float(np.max(np.abs(d.qvel[others]))) >= quiet.vel_tol:
        return False
    awake = d.tree_awake[quiet._dof_tree] != 0
    return not awake.any() or float(np.max(np.abs(d.qacc[awake]))) < quiet.acc_tol


@pytest.mark.parametrize("change", ["none", "value", "negative_zero", "nan", "nan_changed"])
def test_unchanged_equals_array_equal(cell, change: str) -> None:
    quiet = cell.sim.quiet
    d = cell.plant.d
    keep = [a.copy() for a in quiet._watched]
    try:
        d.qvel[3] = 0.0
        d.ctrl[0] = 0.25
        before_arrays = [a.copy() for a in quiet._watched]
        before = [a.tobytes() for a in quiet._watched]
        if change == "value":
            d.qpos[5] += 1e-12
        elif change == "negative_zero":
            d.qvel[3] = -0.0   # new bits, the same value
        elif change == "nan":
            d.ctrl[0] = np.nan
            before_arrays = [a.copy() for a in quiet._watched]
            before = [a.tobytes() for a in quiet._watched]   # NaN in both: not array_equal
        elif change == "nan_changed":
            d.ctrl[0] = np.nan
        assert quiet._unchanged(before) == _ref_unchanged(quiet, before_arrays)
    finally:
        for a, b in zip(quiet._watched, keep):
            a[...] = b


@pytest.mark.parametrize("seed", range(8))
def test_still_equals_reference(cell, seed: int) -> None:
    rng = np.random.default_rng(seed)
    quiet, d = cell.sim.quiet, cell.plant.d
    keep = (d.qvel.copy(), d.qacc.copy(), d.tree_awake.copy())
    try:
        for _ in range(20):
            d.qvel[:] = rng.normal(0.0, 1e-4, d.qvel.shape) * (rng.random(d.qvel.shape) < 0.3)
            d.qvel[quiet._sp_dof] = rng.choice([0.0, 80.0])
            d.qacc[:] = rng.normal(0.0, 2e-3, d.qacc.shape) * (rng.random(d.qacc.shape) < 0.5)
            d.tree_awake[:] = rng.random(d.tree_awake.shape) < rng.random()
            if rng.random() < 0.1:
                d.qvel[rng.integers(d.qvel.size)] = np.nan
            assert quiet.still() == _ref_still(quiet)
    finally:
        d.qvel[:], d.qacc[:], d.tree_awake[:] = keep


_BOXES = """
<mujoco><worldbody>
  <body name="arm"><freejoint/><geom name="arm" type="box" size=".1 .1 .1"/></body>
  <body name="fence"><freejoint/><geom name="fence" type="box" size=".1 .1 .1" pos=".15 0 0"/></body>
  <body name="belt"><freejoint/><geom name="belt" type="box" size=".1 .1 .1" pos="0 .15 0"/></body>
</worldbody></mujoco>"""


def _ref_noted(d, mask, names, m) -> set[tuple[str, str]]:
    """The robot pairs among d's contacts, computed in full."""
    out = set()
    for g1, g2 in d.contact.geom[:d.ncon]:
        a, b = names[int(mask[g1])], names[int(mask[g2])]
        if a != b and "robot" in (a, b):
            out.add((m.geom(int(g1)).name, m.geom(int(g2)).name))
    return out


def test_contact_watch_equals_full_check() -> None:
    """Repeated checks of unchanged contacts note nothing new; changed ones are seen in full."""
    m = mujoco.MjModel.from_xml_string(_BOXES)
    d = mujoco.MjData(m)
    mask = np.array([1, 5, 3])
    names = {1: "robot", 3: "conveyor", 5: "fence"}
    log = []
    plant = types.SimpleNamespace(d=d, m=m, log=lambda t, level, kind, detail: log.append(detail))
    sim = types.SimpleNamespace(plant=plant, _watch_mask=mask, _watch_names=names,
                                contacts=Contacts(), _contacts_checked=None,
                                _robot_pair=np.array([[a != b and 0 not in (a, b) and
                                                       "robot" in (names.get(a), names.get(b))
                                                       for b in range(6)] for a in range(6)]))
    ref: set[tuple[str, str]] = set()
    rng = np.random.default_rng(1)
    for i in range(30):
        if i % 3 == 0:   # move the fence and the belt box in or out of touch
            d.qpos[7:10] = (rng.choice([0.0, 0.3]), 0.0, 0.0)
            d.qpos[14:17] = (0.0, rng.choice([0.0, 0.3]), 0.0)
        mujoco.mj_forward(m, d)
        Simulation._check_contacts(sim, i * 0.01)
        ref |= _ref_noted(d, mask, names, m)
        assert set(sim.contacts.pairs) == ref
    assert ref and len(log) == len(ref)

"""The power-and-free carrier loop in MuJoCo: accumulation, lift-and-locate, tags, buffers,
the closed loop. Figures are worked by hand from the layout below, checked on MuJoCo's bodies.

Layout (m): line 4.0 long at 0.80, carriers 0.24 long (the pitch) at 0.20 m/s, load station at
x 0.90, stations st1 at 1.90 and st2 at 2.90, buffers of 2, 8 carriers. A station holds its
carrier's centre at its x; carriers queued behind it stand at x - k * 0.24 (k = 1, 2, ...).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from carrier_rig import LoopRig, TimedWork, loop_controllers
from cell.devices import carrier_geometry as G
from cell.devices.carrier_geometry import LoopGeometry
from cell.sim.blocks.carrier_loop import PartLook

GEO = LoopGeometry(length_m=4.0, height_m=0.8, pitch_m=0.24, speed_mps=0.2, load_x_m=0.9,
                   station_names=("st1", "st2"), station_x_m=(1.9, 2.9), buffer_capacity=2,
                   carriers=8)
PROGRAMS = {"st1": {"A": "a1", "B": "b1"}, "st2": {"A": "a2", "B": "b2"}}
MIX = (("A", 0.5), ("B", 0.5))
LOOKS = {"A": PartLook((0.12, 0.10, 0.04), (0.8, 0.3, 0.2, 1.0)),
         "B": PartLook((0.16, 0.12, 0.05), (0.2, 0.4, 0.8, 1.0))}
QUEUE_TOL_M = 0.002     # bumper contact penetration and the pin's play


def _rig(st1_s: dict[str, float], st2_s: dict[str, float]) -> LoopRig:
    work = [TimedWork("tf1", "st1", st1_s), TimedWork("tf1", "st2", st2_s)]
    return LoopRig(GEO, loop_controllers(GEO, PROGRAMS, MIX), work, LOOKS)


@pytest.fixture(scope="module")
def blocked() -> tuple[LoopRig, list[list[int]], list[tuple[str, str, int]]]:
    """st1 never finishes: the line fills up behind it. Buffer counts and the tag reads at st1
    are sampled every scan."""
    rig = _rig({"a1": 1e6, "b1": 1e6}, {"a2": 1.0, "b2": 1.0})
    counts: list[list[int]] = []
    reads: list[tuple[str, str, int]] = []

    def each(r: LoopRig) -> None:
        counts.append(r.block.buffer_counts())
        if r.image["tf1.st1.work_start"] is True and not reads:
            k = int(r.image["tf1.st1.carrier"])
            reads.append((str(r.image["tf1.st1.tag"]), str(r.image["tf1.st1.program"]), k))
    rig.run(30.0, each)
    return rig, counts, reads


def test_carriers_accumulate_at_the_pitch_behind_a_closed_stop(blocked) -> None:  # type: ignore[no-untyped-def]
    rig, _, _ = blocked
    xyz = rig.block.carrier_xz()
    fwd = np.sort(xyz[(xyz[:, 2] > 0.7) & (xyz[:, 0] < 1.95), 0])[::-1]
    # st1 (1.90), its buffer (1.66, 1.42), the load station (0.90) and its queue (0.66, 0.42...)
    assert fwd[0] == pytest.approx(1.90, abs=QUEUE_TOL_M)
    assert fwd[1:3] == pytest.approx([1.66, 1.42], abs=QUEUE_TOL_M)
    at_load = fwd[fwd < 0.95]
    assert at_load[0] == pytest.approx(0.90, abs=QUEUE_TOL_M)
    assert np.diff(at_load) == pytest.approx([-0.24] * (len(at_load) - 1), abs=QUEUE_TOL_M)
    # no two carriers overlap: along a lane their centres are at least a pitch apart
    for level in (0.8, 0.5):
        lane = np.sort(xyz[np.abs(xyz[:, 2] - level) < 0.02, 0])
        assert np.all(np.diff(lane) > 0.24 - QUEUE_TOL_M)


def test_buffer_never_exceeds_capacity_and_full_sensor_holds_the_release(blocked) -> None:  # type: ignore[no-untyped-def]
    rig, counts, _ = blocked
    assert max(c[0] for c in counts) == GEO.buffer_capacity
    assert counts[-1][0] == GEO.buffer_capacity
    # the lug of the buffer's last carrier is over the buffer-full beam (x 2.01 - 2 * 0.24)
    assert GEO.full_sensor_x("st1") == pytest.approx(1.53)
    assert rig.image["tf1.st1.buffer_full"] is True
    load = rig.controllers[0]
    assert load.state == "loaded" and load.sm.waiting_for == "downstream_room"
    # released from the load station: st1's carrier and its buffer of 2, no more
    assert rig.image["tf1.load.released"] == 1 + GEO.buffer_capacity


def test_located_carrier_is_off_the_belt_on_its_pin(blocked) -> None:  # type: ignore[no-untyped-def]
    rig, _, _ = blocked
    m, d = rig.m, rig.d
    xyz = rig.block.carrier_xz()
    k = int(np.argmin(np.abs(xyz[:, 0] - 1.9) + np.abs(xyz[:, 2] - 0.8)))
    assert xyz[k, 2] == pytest.approx(0.8 + G.LIFT_CLEAR_M, abs=0.0015)
    pin = d.geom_xpos[m.geom("tf1/pin_st1").id]
    hole = d.xpos[m.body(f"tf1/carrier{k}").id]
    assert abs(hole[0] - pin[0]) <= G.HOLE_HALF_X_M - G.PIN_RADIUS_M + 1e-4
    strands = {m.geom("tf1/fwd_l").id, m.geom("tf1/fwd_r").id}
    body = m.body(f"tf1/carrier{k}").id
    touching = [c for c in d.contact[:d.ncon]
                if {c.geom1, c.geom2} & strands and body in (m.geom_bodyid[c.geom1],
                                                            m.geom_bodyid[c.geom2])]
    assert touching == []


def test_tag_read_at_the_station_is_the_carriers_part_type(blocked) -> None:  # type: ignore[no-untyped-def]
    rig, _, reads = blocked
    tag, program, k = reads[0]
    assert k >= 0 and tag == rig.block.tag_type[k] and tag in ("A", "B")
    assert program == PROGRAMS["st1"][tag]
    # the part on the carrier looks like its type (the visual box was sized at the load station)
    g = rig.m.geom(f"tf1/part{k}").id
    assert rig.m.geom_size[g] * 2 == pytest.approx(LOOKS[tag].size_m)


@pytest.fixture(scope="module")
def flowing() -> LoopRig:
    """Both stations work, with times by part type; 60 s of the closed loop."""
    rig = _rig({"a1": 3.0, "b1": 6.0}, {"a2": 6.0, "b2": 3.0})
    rig.run(60.0)
    return rig


def test_carriers_go_round_the_closed_loop(flowing: LoopRig) -> None:
    rig = flowing
    load, units = rig.controllers[0], rig.controllers[-2:]
    assert load.parts_released > GEO.carriers          # some carriers came round again
    assert all(u.carried >= 4 for u in units)
    xyz = rig.block.carrier_xz()
    assert np.all((xyz[:, 0] > -0.3) & (xyz[:, 0] < 4.3))
    assert np.all(np.abs(xyz[:, 1]) < 0.01)
    for u in units:                                     # every lap went through both elevators
        assert abs(u.carried - units[0].carried) <= GEO.carriers


def test_programs_follow_the_mix_by_type(flowing: LoopRig) -> None:
    rig = flowing
    st1 = rig.controllers[1]
    done = st1.work_s
    assert set(done) == {"A", "B"}
    assert np.mean(done["A"]) == pytest.approx(3.0, abs=0.02)
    assert np.mean(done["B"]) == pytest.approx(6.0, abs=0.02)
    log = rig.work[1].log
    assert {p for _, p in log} <= {"a2", "b2"}


def test_loop_model_steps_without_warnings() -> None:
    rig = LoopRig(GEO, [], [], LOOKS)
    mujoco.mj_step(rig.m, rig.d, nstep=500)
    assert all(w.number == 0 for w in rig.d.warning)


@pytest.mark.parametrize("capacity", [0, 1])
def test_a_small_buffer_never_holds_more_than_its_capacity(capacity: int) -> None:
    """st1 slow for B, st2 slow for A: carriers back up before both; counted every scan."""
    import dataclasses
    geo = dataclasses.replace(GEO, buffer_capacity=capacity)
    work = [TimedWork("tf1", "st1", {"a1": 1.0, "b1": 5.0}),
            TimedWork("tf1", "st2", {"a2": 5.0, "b2": 1.0})]
    rig = LoopRig(geo, loop_controllers(geo, PROGRAMS, MIX), work, LOOKS)
    worst = [0, 0]

    def each(r: LoopRig) -> None:
        worst[:] = [max(a, b) for a, b in zip(worst, r.block.buffer_counts())]
    rig.run(40.0, each)
    assert worst[0] == capacity and worst[1] <= capacity
    assert rig.image["tf1.st2.released"] >= 3

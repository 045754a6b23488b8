"""The plant-side fault injector (cell.sim.faults) against a stand-in plant, without MuJoCo.

The stand-in records what the injector asks of the plant (air on/off, belt jam) and its log; the
arrival schedule is the real one (cell.sim.parts), so a misfeed is checked against the periodic
schedule's closed form t_k = start + k * period.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from cell.errors import ScenarioError
from cell.scenario import ArrivalSpec
from cell.scenario.events import EVENT_KINDS, EventSpec
from cell.signals import SignalImage
from cell.sim.faults import FAULT_KINDS, FaultInjector
from cell.sim.parts import ArrivalSchedule
from cell.sim.plant import Names
from cell.sim.safety_events import HANDLED_KINDS

SCAN_S = 0.01
PERIOD_S = 8.0


@dataclass
class StandIn:
    n: Names = field(default_factory=lambda: Names("r1", "cv1", "pal1", ("mc1",)))
    grippers: dict = field(default_factory=lambda: {"r1.gA": None})
    arrivals: ArrivalSchedule = field(default_factory=lambda: ArrivalSchedule(
        ArrivalSpec(kind="periodic", period_s=PERIOD_S, start_s=0.0), seed=1))
    logged: list[tuple[float, str, str, str]] = field(default_factory=list)
    air: list[tuple[str, bool]] = field(default_factory=list)
    jam: list[bool] = field(default_factory=list)

    def log(self, t: float, level: str, kind: str, detail: str) -> None:
        self.logged.append((t, level, kind, detail))

    def set_air(self, tool: str, ok: bool) -> None:
        if not self.air or self.air[-1] != (tool, ok):
            self.air.append((tool, ok))

    def set_belt_jam(self, jammed: bool) -> None:
        if not self.jam or self.jam[-1] != jammed:
            self.jam.append(jammed)


def _image() -> SignalImage:
    img = SignalImage()
    img.declare("cv1.part_present", "DI", False)
    img.declare("cv1.run", "DO", False)
    img.declare("mc1.fault", "DI", False)
    img.declare("mc1.door_pos_m", "AI", 0.0)
    img.declare("alarm.part_dropped", "INT", False)
    img.declare("alarm.active", "INT", "")
    return img


def _run(inj: FaultInjector, img: SignalImage, plant: StandIn, t_end: float,
         sample: dict[str, object] | None = None) -> list[tuple[float, dict[str, object]]]:
    """Scan to `t_end`; the plant samples `sample` first each scan (as read_inputs would)."""
    seen = []
    for k in range(round(t_end / SCAN_S) + 1):
        t = k * SCAN_S
        img.set_time(t)
        for name, value in (sample or {}).items():
            img[name] = value
        inj.read(t, img)
        if plant.arrivals.next_s <= t:
            plant.arrivals.pop()  # the plant's release
            plant.log(t, "INFO", "part_released", "")
        seen.append((t, img.snapshot()))
        inj.write(t, img)
    return seen


def test_every_event_kind_has_a_handler() -> None:
    assert set(FAULT_KINDS) | set(HANDLED_KINDS) == set(EVENT_KINDS)
    assert not set(FAULT_KINDS) & set(HANDLED_KINDS)


def test_a_misfeed_skips_the_first_release_due_at_or_after_its_time() -> None:
    plant, img = StandIn(), _image()
    inj = FaultInjector(plant, [EventSpec(t_s=10.0, kind="part_misfeed")], img)
    _run(inj, img, plant, 40.0)
    released = [t for t, _, kind, _ in plant.logged if kind == "part_released"]
    missed = [t for t, _, kind, _ in plant.logged if kind == "fault.part_misfeed"]
    k = int(-(-10.0 // PERIOD_S))  # first k with t_k >= 10 s
    assert missed == [pytest.approx(k * PERIOD_S)]
    assert released == pytest.approx([i * PERIOD_S for i in range(6) if i != k])


def test_a_forced_sensor_overrides_the_sampled_value_for_its_duration() -> None:
    plant, img = StandIn(), _image()
    ev = EventSpec(t_s=1.0, kind="sensor_force", target="cv1.part_present", value=True,
                   duration_s=2.0)
    seen = _run(FaultInjector(plant, [ev], img), img, plant, 4.0, {"cv1.part_present": False})
    on = [t for t, v in seen if v["cv1.part_present"]]
    assert on[0] == pytest.approx(1.0) and on[-1] == pytest.approx(3.0 - SCAN_S)
    assert len(on) == round(2.0 / SCAN_S)


def test_machine_fault_air_loss_and_jam_follow_their_windows() -> None:
    plant, img = StandIn(), _image()
    events = [EventSpec(t_s=1.0, kind="machine_fault", target="mc1", duration_s=1.0),
              EventSpec(t_s=1.5, kind="machine_fault", target="mc1", duration_s=1.0),
              EventSpec(t_s=2.0, kind="air_loss", target="r1.gA", duration_s=0.5),
              EventSpec(t_s=3.0, kind="conveyor_jam", target="cv1", duration_s=0.0)]
    seen = _run(FaultInjector(plant, events, img), img, plant, 4.0)
    fault = [t for t, v in seen if v["mc1.fault"]]
    assert fault[0] == pytest.approx(1.0) and fault[-1] == pytest.approx(2.5 - SCAN_S)
    assert len(fault) == round(1.5 / SCAN_S)  # two overlapping windows: one fault, 1.0-2.5 s
    assert plant.air == [("r1.gA", True), ("r1.gA", False), ("r1.gA", True)]
    assert plant.jam == [False, True]  # duration 0: until the end
    kinds = [(round(t, 2), kind) for t, _, kind, _ in plant.logged if kind.startswith("fault.")]
    assert (2.0, "fault.air_loss") in kinds and (2.5, "fault.air_loss") in kinds


def test_alarms_raised_and_cleared_are_logged() -> None:
    plant, img = StandIn(), _image()
    inj = FaultInjector(plant, [], img)
    img.set_time(1.0)
    img["alarm.part_dropped"] = True
    img["alarm.active"] = "part_dropped"
    inj.write(1.0, img)
    img.set_time(2.0)
    img["alarm.part_dropped"] = False
    inj.write(2.0, img)
    assert [(t, lvl, d) for t, lvl, k, d in plant.logged if k == "alarm"] == [
        (1.0, "ERROR", "part_dropped raised"), (2.0, "INFO", "part_dropped cleared")]


@pytest.mark.parametrize(("event", "match"), [
    (EventSpec(kind="sensor_force", target="cv1.part_presnt"), "did you mean"),
    (EventSpec(kind="sensor_force", target="cv1.run"), "expected an input"),
    (EventSpec(kind="sensor_force", target="mc1.door_pos_m"), "not a boolean"),
    (EventSpec(kind="machine_fault", target="mc9"), "machines: mc1"),
    (EventSpec(kind="air_loss", target="r1.gB"), "expected one of r1.gA"),
    (EventSpec(kind="conveyor_jam", target="cv2"), "expected 'cv1'"),
])
def test_a_bad_target_is_a_scenario_error_naming_the_choices(event: EventSpec,
                                                             match: str) -> None:
    with pytest.raises(ScenarioError, match=match):
        FaultInjector(StandIn(), [event], _image(), "x.toml")

"""The fake plant and the real one declare the same device signals (names, kinds, types).

Both are built from cell.io_decl; this test guards the contract where it is used: the real cell's
image (plant blocks and the robot controller, built from a scenario) against the fake's, for every
device type (robot, grippers, conveyor, machining centre, pallet), single and double gripper, and
the safety devices (light curtain, floor mat, gate, e-stop and reset buttons, the SSM scanner, the
drives' power), whose signals the safety controller declares too.
"""

from __future__ import annotations

import dataclasses

import pytest

from cell.runner import build_cell
from cell.scenario import Scenario, load
from cell.signals import SignalImage
from controllers.cell_controller import CellConfig
from controllers.safety import EMERGENCY, NORMAL, SafetyController
from controllers.safety_config import SafetyConfig
from fakeplant import FakePlant, FakeSafety, FakeTimes

IO_KINDS = ("DI", "DO", "AI", "AO")


def _device_io(img: SignalImage, prefixes: tuple[str, ...]) -> dict[str, tuple[str, type]]:
    return {n: (img.kind(n), type(img[n])) for n in img
            if n.split(".", 1)[0] in prefixes and img.kind(n) in IO_KINDS}


@pytest.mark.parametrize("scenario,variant", [("robot_centred", "single"),
                                              ("robot_centred_double", "double")])
def test_fake_declares_what_the_plant_declares(scenario: str, variant: str) -> None:
    cell = build_cell(load(scenario))
    cfg = CellConfig(variant=variant, n_slots=len(cell.cmap.slot_sites))
    fake_img = SignalImage()
    FakePlant(cfg, FakeTimes(), [], 6.0).declare(fake_img)
    devices = (cfg.robot, cfg.conveyor, cfg.machine, cfg.pallet)
    real, fake = _device_io(cell.image, devices), _device_io(fake_img, devices)
    assert fake == real
    assert {n.split(".")[1] for n in real if n.startswith(f"{cfg.robot}.g")} == set(cfg.grippers)


def test_robot_job_is_a_digital_output_with_speed_limits() -> None:
    """The drift the shared declarations ended: the fake had `r1.job` analogue, no speed limits."""
    img = SignalImage()
    FakePlant(CellConfig(), FakeTimes(), [], 6.0).declare(img)
    assert img.kind("r1.job") == "DO" and isinstance(img["r1.job"], str)
    assert img.kind("r1.speed_override") == "AO" and img["r1.speed_override"] == 1.0
    assert img.kind("r1.reduced_speed") == "DO"


def _with_ssm(sc: Scenario, enabled: bool) -> Scenario:
    return dataclasses.replace(sc, safety=dataclasses.replace(
        sc.safety, ssm=dataclasses.replace(sc.safety.ssm, enabled=enabled)))


@pytest.mark.parametrize("ssm", [False, True])
def test_fake_safety_declares_what_the_safety_devices_declare(ssm: bool) -> None:
    """Names, kinds, types and initial values: the real image has them from the safety
    controller (it declares first) and the device blocks; the fake from cell.io_decl alone."""
    cell = build_cell(_with_ssm(load("safety_estop"), ssm))
    fake_img = SignalImage()
    FakeSafety(ssm=ssm).declare(fake_img)
    real, fake = _device_io(cell.image, ("safety",)), _device_io(fake_img, ("safety",))
    assert fake == real
    assert ("safety.operator_distance_m" in real) == ssm
    assert {n: cell.image[n] for n in real} == {n: fake_img[n] for n in fake}
    blocks = {s.name for block in cell.safety.io.blocks for s in block.signals()}
    assert blocks == set(fake)


def test_a_cell_without_safety_devices_declares_no_safety_inputs() -> None:
    assert _device_io(build_cell(load("robot_centred")).image, ("safety",)) == {}


def test_the_fake_safety_devices_drive_the_safety_controller() -> None:
    """E-stop, category 1 (IEC 60204-1): the drives lose power `stop1_delay_s` after the stop
    begins (0.6 s, 60 scans of 10 ms, seen by the drives one scan later) and get it back once
    the button is released and reset is pressed."""
    scan_s, press_k = 0.01, 50
    cfg = SafetyConfig(estop_category=1, stop1_delay_s=0.6)
    safety, fake, img = SafetyController(cfg), FakeSafety(), SignalImage()
    fake.declare(img)
    safety.declare(img)   # raises on a kind or type that disagrees with the devices'
    cut_at = None
    for k in range(300):
        t = k * scan_s
        fake.estop_pressed = press_k <= k < 200
        fake.reset_held = 220 <= k < 230
        fake.step(t, img)
        if cut_at is None and not fake.power_on:
            cut_at = k
        safety.scan(t, img)
        if k == 150:
            assert safety.state == EMERGENCY
    assert cut_at in (press_k + 61, press_k + 62)   # 0.6 s after the stop, one scan to the drives
    assert fake.power_cuts == 1 and fake.power_on
    assert safety.state == NORMAL

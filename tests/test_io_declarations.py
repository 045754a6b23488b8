"""The fake plant and the real one declare the same device signals (names, kinds, types).

Both are built from cell.io_decl; this test guards the contract where it is used: the real cell's
image (plant blocks and the robot controller, built from a scenario) against the fake's, for every
device type (robot, grippers, conveyor, machining centre, pallet), single and double gripper.
"""

from __future__ import annotations

import pytest

from cell.runner import build_cell
from cell.scenario import load
from cell.signals import SignalImage
from controllers.cell_controller import CellConfig
from fakeplant import FakePlant, FakeTimes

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

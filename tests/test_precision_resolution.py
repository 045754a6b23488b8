"""Control and spatial resolution (cell.precision.resolution) and the precision spec loader.

Closed forms of the notes' one-degree-of-freedom robot and of a two-link arm fully extended, a
slide's lead / counts, and the levers of arm6 against MuJoCo's own site Jacobian of the
hand-written models/arm6/arm6.xml.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.errors import ModelError
from cell.kinematics import DHLink, DHRobot, arm6_robot
from cell.kinematics.arm_types import cartesian_arm, planar2_arm
from cell.precision.resolution import (
    control_resolution,
    levers_m,
    spatial_resolution,
    worst_case_configuration,
)
from cell.precision.setup import ARM6_XML
from cell.precision.spec import PRECISION_TOML, load_precision


def test_one_revolute_link_by_hand() -> None:
    # 1 degree of freedom, L = 0.8 m, 4096 counts, servo sigma 0.5 count:
    # CR = 2 pi / 4096 = 1.5339808e-3 rad; one count moves the tip CR L = 1.2271846e-3 m;
    # SR = CR L (1 + 6 * 0.5) = 4.9087385e-3 m; accuracy SR / 2; repeatability 3 * 0.5 CR L.
    robot = DHRobot([DHLink(0.0, 0.8, 0.0)], qlim=[[-2.0, 2.0]])
    sr = spatial_resolution(robot, [4096], [0.5])
    assert sr.control_resolution[0] == pytest.approx(1.5339808e-3, rel=1e-7)
    assert sr.control_increment_m[0] == pytest.approx(1.2271846e-3, rel=1e-7)
    assert sr.spatial_resolution_m == pytest.approx(4.9087385e-3, rel=1e-7)
    assert sr.accuracy_m == pytest.approx(4.9087385e-3 / 2, rel=1e-7)
    assert sr.repeatability_m == pytest.approx(1.8407769e-3, rel=1e-7)


def test_two_link_arm_is_worst_fully_extended() -> None:
    # Fully extended (q2 = 0) the tip is L1 + L2 = 0.8 m from axis 1 and L2 = 0.3 m from axis 2:
    # SR = 2 pi / 1000 * (0.8 + 0.3) = 6.9115038e-3 m with a noiseless servo.
    sr = spatial_resolution(planar2_arm(0.5, 0.3), [1000, 1000], [0.0, 0.0])
    assert sr.lever_m == pytest.approx([0.8, 0.3], abs=1e-8)
    assert math.cos(sr.q_extended[1]) == pytest.approx(1.0, abs=1e-8)
    assert sr.spatial_resolution_m == pytest.approx(6.9115038e-3, rel=1e-7)
    assert sr.repeatability_m == 0.0


def test_slides_move_the_tool_by_lead_over_counts() -> None:
    # Ball screws of 5 mm lead, 2000 counts per revolution: 2.5 um per count on each slide.
    robot = cartesian_arm()
    assert control_resolution(robot, [2000] * 3, lead_m=[0.005] * 3) == pytest.approx([2.5e-6] * 3)
    sr = spatial_resolution(robot, [2000] * 3, [0.0] * 3, lead_m=[0.005] * 3)
    assert sr.spatial_resolution_m == pytest.approx(7.5e-6)
    with pytest.raises(ModelError, match="lead_m"):
        control_resolution(robot, [2000] * 3)


def test_arm6_levers_are_mujoco_site_jacobian_column_norms() -> None:
    model = mujoco.MjModel.from_xml_path(str(ARM6_XML))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(5)
    robot = arm6_robot()
    for q in robot.qlim[:, 0] + rng.random((4, 6)) * np.ptp(robot.qlim, axis=1):
        data.qpos[:6] = q
        mujoco.mj_forward(model, data)
        jacp = np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jacp, None, model.site("flange").id)
        assert levers_m(robot, q) == pytest.approx(np.linalg.norm(jacp[:, :6], axis=0), abs=1e-9)


def test_arm6_worst_case_beats_every_sampled_configuration() -> None:
    robot = arm6_robot()
    spec = load_precision()
    weights = control_resolution(robot, spec.encoder_counts) * (1 + 6 * spec.servo_error_counts)
    q_ext = worst_case_configuration(robot, weights)
    best = float(weights @ levers_m(robot, q_ext))
    rng = np.random.default_rng(77)
    others = robot.qlim[:, 0] + rng.random((300, 6)) * np.ptp(robot.qlim, axis=1)
    assert all(float(weights @ levers_m(robot, q)) <= best for q in others)
    # Fully extended: the flange about 1 m from the J1 axis (models/arm6/README.md: 1.00 m at full
    # horizontal stretch) and 0.95 m from the shoulder.
    assert levers_m(robot, q_ext)[0] > 0.95
    assert robot.within_limits(q_ext)


def test_the_arm6_spec_file() -> None:
    spec = load_precision()
    assert spec.encoder_counts.tolist() == [2**20] * 3 + [2**18] * 3
    assert spec.dh_length_error_m == pytest.approx(3e-4)
    assert spec.dh_angle_error_rad == pytest.approx(math.radians(0.03))
    assert spec.flange_p_point_m == pytest.approx([0.05, 0.0, 0.1])


@pytest.mark.parametrize(("old", "new", "words"), [
    ("encoder_counts = [1048576,", "encoder_counts = [-1048576,", ("encoder_counts", "positive")),
    ("encoder_counts = [1048576,", "encoder_counts = [1048576.5,", ("encoder_counts", "whole")),
    ("servo_error_counts = [0.5,", "servo_error_counts = [-0.5,", ("servo_error_counts", ">= 0")),
    ("length_mm = 0.3", "length_mm = 0.3\ncolour = 1", ("dh_error", "colour")),
    ("side_m = 0.30", "side_m = 0", ("test_cube.side_m", "positive")),
    ("flange_p_mm = [50.0, 0.0, 100.0]", "flange_p_mm = [50.0, 0.0]", ("flange_p_mm", "3 numbers")),
    ("seed = 1", "seed = -1", ("dh_error.seed", ">= 0")),
])
def test_bad_spec_files_name_the_file_and_key(tmp_path: Path, old: str, new: str,
                                               words: tuple[str, ...]) -> None:
    text = PRECISION_TOML.read_text()
    assert old in text
    path = tmp_path / "precision.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(ModelError) as exc:
        load_precision(path)
    message = str(exc.value)
    assert str(path) in message
    assert all(w in message for w in words), message

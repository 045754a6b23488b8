"""The arm6 precision set-up shared by `workcell robot precision` and `workcell robot calibrate`.

From models/arm6/dh.toml (the nominal robot) and models/arm6/precision.toml (encoders, servo
error, DH error, measuring point, test cube): the nominal robot with its tool at the measuring
point, the robot as built (a RealRobot), the five ISO 9283 test poses with the tool pointing
straight down, and the `home` keyframe of models/arm6/arm6.xml that picks the IK branch.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from cell.kinematics.arm6 import DH_TOML, arm6_robot
from cell.kinematics.dh import DHRobot
from cell.kinematics.transforms import rotx
from cell.precision.iso9283 import cube_poses
from cell.precision.real_robot import RealRobot, draw_dh_error, with_measuring_point
from cell.precision.resolution import control_resolution
from cell.precision.spec import PrecisionSpec, load_precision

ARM6_XML: Path = DH_TOML.with_name("arm6.xml")
TOOL_DOWN = rotx(np.pi)[:3, :3]   # tool z along -base z at every test pose


@dataclass(frozen=True)
class PrecisionSetup:
    """Everything a precision or calibration run needs, built once."""

    spec: PrecisionSpec
    flange_robot: DHRobot          # nominal, tool = flange (the notes' wrist end)
    nominal: DHRobot               # nominal, tool = measuring point
    control_resolution: NDArray[np.float64]
    dh_error: NDArray[np.float64]  # (n, 4) [d m, a m, alpha rad, offset rad]
    real: RealRobot
    poses: NDArray[np.float64]     # (5, 4, 4) P1..P5
    q_home: NDArray[np.float64]


def home_keyframe() -> NDArray[np.float64]:
    """qpos of the `home` keyframe of models/arm6/arm6.xml (rad)."""
    model = mujoco.MjModel.from_xml_path(str(ARM6_XML))
    return model.key("home").qpos.copy()


def arm6_precision_setup(spec_path: Path | str | None = None) -> PrecisionSetup:
    """The set-up of arm6 from its files (spec_path: another precision.toml)."""
    spec = load_precision(spec_path)
    flange_robot = arm6_robot()
    nominal = with_measuring_point(flange_robot, spec.flange_p_point_m)
    cr = control_resolution(nominal, spec.encoder_counts)
    error = draw_dh_error(nominal.n, spec.dh_length_error_m, spec.dh_angle_error_rad, spec.dh_error_seed)
    return PrecisionSetup(
        spec=spec, flange_robot=flange_robot, nominal=nominal, control_resolution=cr, dh_error=error,
        real=RealRobot(nominal, error, cr, spec.servo_error_counts),
        poses=cube_poses(spec.cube_centre_m, spec.cube_side_m, TOOL_DOWN), q_home=home_keyframe())

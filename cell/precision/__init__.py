"""Precision of movement and kinematic calibration (lecture notes; ISO 9283).

Control and spatial resolution per joint (resolution), ISO 9283 pose accuracy and repeatability
(iso9283, measured on the robot as built in MuJoCo by pose_test and real_robot), least-squares
identification of DH parameter errors (identification) and the calibration procedure
(calibration); the `workcell robot precision` and `calibrate` reports (precision_report,
calibration_report) on the arm6 set-up (setup, spec).
"""

from cell.precision.calibration import Calibration, calibrate
from cell.precision.identification import (Identification, dh_parameters, identification_jacobian,
                                           identify, with_dh_parameters)
from cell.precision.iso9283 import (PoseCharacteristics, cube_poses, pose_accuracy_m,
                                    pose_characteristics, pose_repeatability_m)
from cell.precision.real_robot import RealRobot
from cell.precision.resolution import SpatialResolution, control_resolution, spatial_resolution
from cell.precision.spec import PrecisionSpec, load_precision

__all__ = [
    "Calibration",
    "Identification",
    "PoseCharacteristics",
    "PrecisionSpec",
    "RealRobot",
    "SpatialResolution",
    "calibrate",
    "control_resolution",
    "cube_poses",
    "dh_parameters",
    "identification_jacobian",
    "identify",
    "load_precision",
    "pose_accuracy_m",
    "pose_characteristics",
    "pose_repeatability_m",
    "spatial_resolution",
    "with_dh_parameters",
]

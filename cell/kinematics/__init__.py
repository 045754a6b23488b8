"""Kinematics of serial robots: DH chains, forward kinematics, Jacobians and inverse kinematics.

DHLink/DHRobot (dh), closed-form Pieper IK (ik_pieper), damped least squares IK (ik_numeric),
the lecture notes' planar closed forms (planar), arm6 from its DH table (arm6) and the other
textbook anatomies (arm_types).
"""

from cell.kinematics.arm6 import Arm6Spec, arm6_robot, load_arm6
from cell.kinematics.dh import SINGULAR_THRESHOLD, DHLink, DHRobot
from cell.kinematics.ik_numeric import ik_numeric
from cell.kinematics.ik_pieper import NoClosedFormError, ik_pieper
from cell.kinematics.planar import planar2_fk, planar2_ik, planar3_fk, planar3_ik
from cell.kinematics.transforms import inv_transform, pose_error, rotation_exp, rotation_log

__all__ = [
    "SINGULAR_THRESHOLD",
    "Arm6Spec",
    "DHLink",
    "DHRobot",
    "NoClosedFormError",
    "arm6_robot",
    "ik_numeric",
    "ik_pieper",
    "inv_transform",
    "load_arm6",
    "planar2_fk",
    "planar2_ik",
    "planar3_fk",
    "planar3_ik",
    "pose_error",
    "rotation_exp",
    "rotation_log",
]

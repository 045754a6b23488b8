"""Kinematics of serial robots: DH chains, forward kinematics, Jacobians and inverse kinematics.

DHLink/DHRobot (dh), closed-form Pieper IK (ik_pieper), damped least squares IK (ik_numeric),
the lecture notes' planar closed forms (planar), arm6 from its DH table (arm6) and the other
textbook anatomies (arm_types), a MuJoCo model of any DH table (dh_mjcf: dh_spec, dh_model,
imported on first use so that importing the kinematics does not load MuJoCo) and the payload at
the tool (payload); arm6 with its link masses (arm6_dynamics); the dynamics: DHRobot.rne and
DHRobot.inertia (newton_euler) and the Lagrange-Euler formulation (lagrange).
"""

from typing import Any

from cell.kinematics.arm6 import Arm6Spec, arm6_robot, load_arm6
from cell.kinematics.arm6_dynamics import arm6_dynamic_robot, arm6_link_dynamics
from cell.kinematics.dh import SINGULAR_THRESHOLD, DHLink, DHRobot
from cell.kinematics.ik_numeric import ik_numeric
from cell.kinematics.ik_pieper import NoClosedFormError, ik_pieper
from cell.kinematics.lagrange import LagrangeTerms, lagrange_euler, lagrange_terms, pseudo_inertia
from cell.kinematics.payload import Payload
from cell.kinematics.planar import planar2_fk, planar2_ik, planar3_fk, planar3_ik
from cell.kinematics.transforms import inv_transform, pose_error, rotation_exp, rotation_log

__all__ = [
    "SINGULAR_THRESHOLD",
    "Arm6Spec",
    "DHLink",
    "DHRobot",
    "LagrangeTerms",
    "NoClosedFormError",
    "Payload",
    "arm6_dynamic_robot",
    "arm6_link_dynamics",
    "arm6_robot",
    "dh_model",
    "dh_spec",
    "ik_numeric",
    "ik_pieper",
    "inv_transform",
    "lagrange_euler",
    "lagrange_terms",
    "load_arm6",
    "planar2_fk",
    "planar2_ik",
    "planar3_fk",
    "planar3_ik",
    "pose_error",
    "pseudo_inertia",
    "rotation_exp",
    "rotation_log",
]


_LAZY = {"dh_spec": "cell.kinematics.dh_mjcf", "dh_model": "cell.kinematics.dh_mjcf"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

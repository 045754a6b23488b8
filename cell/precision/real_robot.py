"""The "real" robot of the precision tests: the DH table as built, simulated in MuJoCo.

Its DH parameters are the nominal ones plus a stated error vector; its model is
`cell.kinematics.dh_mjcf.dh_model` of that table, and a pose is read at the model's `tcp` site
(the measuring point). The servo commands joint positions quantised to the encoder's counts, and
the joint is placed kinematically (qpos, then mj_kinematics) at

  q = (round(q_cmd / CR) + u + e) CR,   u ~ U(-1/2, 1/2),   e ~ N(0, sigma_servo)   (counts)

u because the encoder cannot tell positions inside one count, so the servo comes to rest anywhere
in the commanded count; e the servo's stated random error. The joints are placed rather than
position-servoed because MuJoCo's position servo with exact gravity compensation settles onto its
setpoint to far below one count (models/arm6/README.md: below 0.01 mrad): a servoed run would
show neither effect, and both are stated inputs here.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.kinematics.dh import DHRobot
from cell.kinematics.dh_mjcf import dh_model
from cell.kinematics.transforms import trans
from cell.precision.identification import dh_parameters, with_dh_parameters


def draw_dh_error(n: int, length_sd_m: float, angle_sd_rad: float, seed: int) -> NDArray[np.float64]:
    """(n, 4) errors of [d, a, alpha, offset] per link: normal, the given standard deviations."""
    rng = np.random.default_rng(seed)
    sd = np.array([length_sd_m, length_sd_m, angle_sd_rad, angle_sd_rad])
    return rng.standard_normal((n, 4)) * sd


def with_measuring_point(robot: DHRobot, flange_p_point_m: ArrayLike) -> DHRobot:
    """`robot` with its tool at the measuring point (a position in the flange frame, m)."""
    x, y, z = (float(v) for v in flange_p_point_m)
    return robot.with_tool(trans(x, y, z))


def quantise(q: ArrayLike, resolution: ArrayLike) -> NDArray[np.float64]:
    """Joint values rounded to whole encoder counts (what the servo can command), rad or m."""
    cr = np.asarray(resolution, dtype=float)
    return np.round(np.asarray(q, dtype=float) / cr) * cr


class RealRobot:
    """A robot as built: nominal DH table + dh_error, in MuJoCo, with a quantising servo."""

    def __init__(self, nominal: DHRobot, dh_error: ArrayLike, control_resolution: ArrayLike,
                 servo_error_counts: ArrayLike) -> None:
        self.dh_error = np.array(dh_error, dtype=float)
        self.robot = with_dh_parameters(nominal, dh_parameters(nominal) + self.dh_error)
        self.control_resolution = np.asarray(control_resolution, dtype=float)
        self.servo_error_counts = np.asarray(servo_error_counts, dtype=float)
        self.model = dh_model(self.robot, name=f"{nominal.name}_as_built")
        self.data = mujoco.MjData(self.model)
        self._tcp = self.model.site("tcp").id

    def joint_positions(self, q_cmd: ArrayLike, rng: np.random.Generator) -> NDArray[np.float64]:
        """Where the joints come to rest for the command q_cmd (see the module docstring)."""
        counts = np.round(np.asarray(q_cmd, dtype=float) / self.control_resolution)
        inside = rng.uniform(-0.5, 0.5, counts.shape)
        servo = rng.standard_normal(counts.shape) * self.servo_error_counts
        return (counts + inside + servo) * self.control_resolution

    def tcp_pose(self, q: ArrayLike) -> NDArray[np.float64]:
        """world_T_tcp (4, 4) of the MuJoCo model with its joints at q."""
        self.data.qpos[:] = q
        mujoco.mj_kinematics(self.model, self.data)
        T = np.eye(4)
        T[:3, :3] = self.data.site_xmat[self._tcp].reshape(3, 3)
        T[:3, 3] = self.data.site_xpos[self._tcp]
        return T

    def move(self, q_cmd: ArrayLike, rng: np.random.Generator) -> NDArray[np.float64]:
        """Command q_cmd and return the attained pose world_T_tcp (4, 4)."""
        return self.tcp_pose(self.joint_positions(q_cmd, rng))

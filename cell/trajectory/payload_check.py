"""The payload check of a planned move: joint torques along it against each joint's rated torque.

The torques tau(t) = D(q) qdd + h(q, qd) + c(q) come from recursive Newton-Euler
(DHRobot.rne) on the arm's link dynamics with the payload at the flange (gripper and part),
sampled every 1 / SAMPLE_HZ s and on both sides of every break of the profile (where the
trapezoids switch acceleration). A move whose |tau_i| exceeds tau_rated_i is slowed uniformly by
the smallest factor k that fits: time scaling by k leaves the gravity part c and divides the rest
by k^2 (cell.trajectory.time_scaled), so per sample and joint
    -tau_rated <= c + (tau - c) x <= tau_rated,   x = 1 / k^2,
is linear in x and k follows in closed form; the slowed move is then checked again at its own
samples and k raised by FIT_STEP until it fits (the samples fall elsewhere on the path).
A move whose gravity torque alone exceeds a rating cannot be fitted by slowing: it runs as
planned and is marked `fits = False`; so is a move that needs more than MAX_FACTOR (it runs at
MAX_FACTOR).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.kinematics.dh import DHRobot
from cell.kinematics.payload import Payload
from cell.trajectory.joint_trajectory import JointTrajectory
from cell.trajectory.time_scaled import time_scaled

# Torque sampling rate, Hz: the physics step of the cell (2 ms), finer than the 250 Hz path update.
SAMPLE_HZ = 500.0
# Break times are sampled this far (s) either side of the break.
BREAK_EPS_S = 1e-9
# Largest slow-down: a move needing more runs at this factor and is reported as not fitting.
MAX_FACTOR = 10.0
# Relative step of k when the slowed move's own samples still exceed a rating.
FIT_STEP = 1.002
_MAX_REFITS = 50
# The closed form fits to the rating less this fraction, so rounding does not force a refit.
FIT_SLACK = 1e-9


@dataclass(frozen=True)
class MoveLoad:
    """Result of the check for one move: the factor it was slowed by (1: as planned), the
    peak |tau| per joint along the move as run (N m), and whether it fits the ratings."""

    factor: float
    peak_torque_nm: tuple[float, ...]
    rated_torque_nm: tuple[float, ...]
    fits: bool

    @property
    def margin(self) -> NDArray[np.float64]:
        """Torque margin per joint: 1 - peak |tau| / tau_rated (0 at the rating, < 0 over it)."""
        return 1.0 - np.asarray(self.peak_torque_nm) / np.asarray(self.rated_torque_nm)


class PayloadCheck:
    """Checks and fits planned moves of one robot carrying one payload (see the module docstring).

    robot: the arm with its link dynamics and its base in the world (its tool is ignored: the
    payload is given in the flange frame, DH frame n); rated_torque_nm: (n,) per joint;
    gravity: gravitational acceleration in the world frame, m/s^2.
    """

    def __init__(self, robot: DHRobot, rated_torque_nm: ArrayLike, payload: Payload,
                 gravity: ArrayLike = (0.0, 0.0, -9.81), sample_hz: float = SAMPLE_HZ) -> None:
        self.robot = robot.with_tool(np.eye(4))
        self.rated = np.asarray(rated_torque_nm, dtype=float)
        if self.rated.shape != (robot.n,) or np.any(self.rated <= 0.0):
            raise ValueError(f"rated_torque_nm must be {robot.n} positive values, got {self.rated}")
        self.payload = payload
        self.gravity = np.asarray(gravity, dtype=float)
        self.sample_hz = float(sample_hz)

    def sample_times(self, trajectory: JointTrajectory) -> NDArray[np.float64]:
        """Sample times (s) of a trajectory: a regular grid plus both sides of each break
        (one sample for a move of no duration: the gravity torque where it stands)."""
        T = trajectory.duration
        if T <= 0.0:
            return np.zeros(1)
        steps = max(1, math.ceil(T * self.sample_hz))
        grid = np.linspace(0.0, T, steps + 1)
        pp = trajectory.piecewise
        if pp is None:
            return grid
        breaks = pp.breaks[1:-1]
        sides = np.concatenate([breaks - BREAK_EPS_S, breaks + BREAK_EPS_S])
        return np.unique(np.clip(np.concatenate([grid, sides]), 0.0, T))

    def torques(self, trajectory: JointTrajectory) -> NDArray[np.float64]:
        """Joint torques (m, n), N m, at the sample times."""
        q, qd, qdd = trajectory.evaluate(self.sample_times(trajectory))
        return self.robot.rne(q, qd, qdd, self.gravity, self.payload)

    def gravity_torques(self, trajectory: JointTrajectory) -> NDArray[np.float64]:
        """The gravity part c(q) (m, n) of `torques`, at the same samples."""
        q, _, _ = trajectory.evaluate(self.sample_times(trajectory))
        zero = np.zeros_like(q)
        return self.robot.rne(q, zero, zero, self.gravity, self.payload)

    def factor_needed(self, tau: NDArray[np.float64], c: NDArray[np.float64]) -> float:
        """Smallest k >= 1 with |c + (tau - c) / k^2| <= rated everywhere (inf if gravity alone
        exceeds a rating)."""
        R = self.rated * (1.0 - FIT_SLACK)
        if np.any(np.abs(c) > R):
            return math.inf
        d = tau - c
        with np.errstate(divide="ignore", invalid="ignore"):
            bound = np.where(d > 0.0, (R - c) / d, np.where(d < 0.0, (-R - c) / d, np.inf))
        x = float(min(1.0, np.min(bound)))
        return 1.0 if x >= 1.0 else 1.0 / math.sqrt(x) if x > 0.0 else math.inf

    def fit(self, trajectory: JointTrajectory) -> tuple[JointTrajectory, MoveLoad]:
        """The trajectory as it may run (slowed if it must be) and its MoveLoad."""
        tau = self.torques(trajectory)
        if np.all(np.abs(tau) <= self.rated) or trajectory.duration <= 0.0:
            return trajectory, self._load(1.0, tau, bool(np.all(np.abs(tau) <= self.rated)))
        k = self.factor_needed(tau, self.gravity_torques(trajectory))
        if not math.isfinite(k):  # gravity alone over a rating: slowing cannot help
            return trajectory, self._load(1.0, tau, False)
        k = min(k, MAX_FACTOR)
        slowed = time_scaled(trajectory, k)
        tau_k = self.torques(slowed)
        for _ in range(_MAX_REFITS):
            if k >= MAX_FACTOR or np.all(np.abs(tau_k) <= self.rated):
                break
            k = min(k * FIT_STEP, MAX_FACTOR)
            slowed = time_scaled(trajectory, k)
            tau_k = self.torques(slowed)
        return slowed, self._load(k, tau_k, bool(np.all(np.abs(tau_k) <= self.rated)))

    def _load(self, factor: float, tau: NDArray[np.float64], fits: bool) -> MoveLoad:
        peak = np.max(np.abs(tau), axis=0)
        return MoveLoad(float(factor), tuple(float(v) for v in peak),
                        tuple(float(v) for v in self.rated), fits)

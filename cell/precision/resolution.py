"""Control resolution per joint and the spatial resolution at the worst case (arm fully extended).

Lecture notes, "Precision of movement": the spatial resolution is the smallest increment of
movement into which the robot can divide its work volume; it depends on the control resolution
and on the mechanical inaccuracies, and the figures apply at the wrist end in the worst case (arm
fully extended). Here, per joint i with c_i encoder counts per revolution:

  control resolution      CR_i = 2 pi / c_i (rad)   (prismatic: lead_i / c_i, m)
  tcp increment           CR_i g_i(q),  g_i = |J_v,i(q)| the tcp's motion per unit of joint i
                          (the distance from axis i to the tcp; 1 for a slide)
  mechanical inaccuracy   6 sigma_i CR_i g_i (the +-3 sigma band of the servo's random error,
                          sigma_i in counts)
  spatial resolution      SR = sum_i (CR_i + 6 sigma_i CR_i) g_i(q_ext)
  accuracy (control)      SR / 2 (a target lies at most half an increment from an attainable point)
  repeatability           +-3 sum_i sigma_i CR_i g_i(q_ext)

with q_ext the configuration inside the joint limits that makes SR largest (the arm fully
extended), found by seeded sampling and a coordinate search. Summing over the joints is the worst
case in which every joint's increment points the same way at the tcp.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.errors import ModelError
from cell.kinematics.dh import DHRobot

# Configurations sampled for the worst case, and the seed (fixed: the figure is a property of the
# robot, not of a run).
_SAMPLES = 1500
_SAMPLE_SEED = 9283
# Coordinate search for the worst case: first step (rad or m), last step, step ratio.
_STEP0 = 0.2
_STEP_MIN = 1e-5
_STEP_RATIO = 0.5
# Joint range used without qlim: one turn (revolute), +-1 m (prismatic).
_FREE_RANGE = (math.pi, 1.0)
# Sigma of the mechanical inaccuracy band each side (the textbook's +-3 sigma).
BAND_SIGMA = 3.0


@dataclass(frozen=True)
class SpatialResolution:
    """Control and spatial resolution of a robot at its worst case (SI units, per joint arrays)."""

    control_resolution: NDArray[np.float64]   # (n,) rad (revolute) or m (prismatic) per count
    q_extended: NDArray[np.float64]           # (n,) the worst-case configuration
    lever_m: NDArray[np.float64]              # (n,) tcp motion per rad (m) or per m (1) at q_extended
    control_increment_m: NDArray[np.float64]  # (n,) tcp motion of one count of each joint, m
    mechanical_m: NDArray[np.float64]         # (n,) +-3 sigma band of the servo error at the tcp, m
    control_part_m: float                     # sum of the control increments, m
    spatial_resolution_m: float               # control part + mechanical inaccuracies, m
    accuracy_m: float                         # SR / 2, m
    repeatability_m: float                    # +- 3 sigma at the tcp, m


def control_resolution(robot: DHRobot, encoder_counts: ArrayLike,
                       lead_m: ArrayLike | None = None) -> NDArray[np.float64]:
    """CR_i = 2 pi / c_i rad for a revolute joint, lead_i / c_i m for a prismatic one.

    lead_m: per joint, the travel of a slide per encoder revolution (m; a ball screw's lead),
    needed for the prismatic joints only.
    """
    counts = np.asarray(encoder_counts, dtype=float)
    if counts.shape != (robot.n,) or np.any(counts <= 0.0):
        raise ModelError(f"{robot.name}: encoder_counts: expected {robot.n} positive counts, "
                         f"got {counts.tolist()}")
    prismatic = np.array([lk.prismatic for lk in robot.links])
    per_rev = np.full(robot.n, 2.0 * math.pi)
    if prismatic.any():
        if lead_m is None:
            raise ModelError(f"{robot.name}: lead_m: a prismatic joint needs its lead (m per "
                             "encoder revolution)")
        lead = np.asarray(lead_m, dtype=float)
        if lead.shape != (robot.n,) or np.any(lead[prismatic] <= 0.0):
            raise ModelError(f"{robot.name}: lead_m: expected {robot.n} leads, positive for the "
                             f"prismatic joints, got {lead.tolist()}")
        per_rev[prismatic] = lead[prismatic]
    return per_rev / counts


def levers_m(robot: DHRobot, q: ArrayLike) -> NDArray[np.float64]:
    """g_i = |J_v,i(q)|: the tcp's speed per unit speed of joint i (m/rad, or 1 for a slide)."""
    return np.linalg.norm(robot.jacobian(q)[:3], axis=0)


def _limits(robot: DHRobot) -> NDArray[np.float64]:
    if robot.qlim is not None:
        return robot.qlim
    span = np.array([_FREE_RANGE[1] if lk.prismatic else _FREE_RANGE[0] for lk in robot.links])
    return np.stack([-span, span], axis=1)


def worst_case_configuration(robot: DHRobot, weights: ArrayLike) -> NDArray[np.float64]:
    """q inside the joint limits maximising sum_i weights_i g_i(q) (the arm fully extended)."""
    w = np.asarray(weights, dtype=float)
    lim = _limits(robot)
    rng = np.random.default_rng(_SAMPLE_SEED)
    samples = lim[:, 0] + rng.random((_SAMPLES, robot.n)) * (lim[:, 1] - lim[:, 0])
    values = [float(w @ levers_m(robot, q)) for q in samples]
    best = int(np.argmax(values))
    q, value, step = samples[best].copy(), values[best], _STEP0
    while step > _STEP_MIN:
        improved = False
        for i in range(robot.n):
            for sign in (1.0, -1.0):
                trial = q.copy()
                trial[i] = np.clip(trial[i] + sign * step, lim[i, 0], lim[i, 1])
                v = float(w @ levers_m(robot, trial))
                if v > value:
                    q, value, improved = trial, v, True
        if not improved:
            step *= _STEP_RATIO
    return q


def spatial_resolution(robot: DHRobot, encoder_counts: ArrayLike, servo_error_counts: ArrayLike,
                       lead_m: ArrayLike | None = None) -> SpatialResolution:
    """Control resolution per joint and the spatial resolution at the robot's tool point, worst case.

    The tool point is robot.tool (the notes' figures are at the wrist end: pass the robot with
    its flange as tool for those).
    """
    cr = control_resolution(robot, encoder_counts, lead_m)
    sigma = np.asarray(servo_error_counts, dtype=float)
    if sigma.shape != (robot.n,) or np.any(sigma < 0.0):
        raise ModelError(f"{robot.name}: servo_error_counts: expected {robot.n} numbers >= 0, "
                         f"got {sigma.tolist()}")
    q_ext = worst_case_configuration(robot, cr * (1.0 + 2.0 * BAND_SIGMA * sigma))
    lever = levers_m(robot, q_ext)
    increment = cr * lever
    mechanical = 2.0 * BAND_SIGMA * sigma * increment
    sr = float(np.sum(increment + mechanical))
    return SpatialResolution(
        control_resolution=cr, q_extended=q_ext, lever_m=lever, control_increment_m=increment,
        mechanical_m=mechanical, control_part_m=float(np.sum(increment)),
        spatial_resolution_m=sr, accuracy_m=sr / 2.0,
        repeatability_m=float(BAND_SIGMA * np.sum(sigma * increment)))

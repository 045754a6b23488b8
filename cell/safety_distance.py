"""Safety distances from the standards' formulas: ISO 13855 minimum distance, ISO/TS 15066 SSM.

Sources (the formulas are the standards'; the numbers below are theirs):
- ISO 13855:2010 (EN ISO 13855), "Positioning of safeguards with respect to the approach speeds
  of parts of the human body", clause 6 (ESPE, approach normal to the detection zone):
  S = K T + C   (1)
  d <= 40 mm:  K = 2000 mm/s, C = 8 (d - 14) mm (C >= 0); S >= 100 mm; if S > 500 mm recompute
               with K = 1600 mm/s, and then S >= 500 mm.
  d > 40 mm:   K = 1600 mm/s, C = 850 mm (reach of an arm through the detection zone).
  T = t1 + t2: ESPE response time plus the machine's stopping time (here the robot's stopping
  time plus the safety controller's response time).
  Clause 7 (pressure-sensitive mats): S = 1600 T + 1200 mm.
- ISO/TS 15066:2016 clause 5.5.4, protective separation distance (speed and separation monitoring):
  S_p = S_h + S_r + S_s + C + Z_d + Z_r,  S_h = v_h (T_r + T_s),  S_r = v_r T_r,
  S_s = the robot's braking distance; v_h = 1.6 m/s where the human speed is not measured
  (the ISO 13855 walking speed). With a constant braking deceleration a: T_s = v_r / a,
  S_s = v_r^2 / (2 a), so S_p is quadratic in v_r and the allowed speed for a given separation is
  its positive root.
Lengths in this module are in mm for ISO 13855 (as the standard writes them) and in m for
ISO/TS 15066; times in s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from cell.errors import ScenarioError

# ISO 13855:2010 clause 6: approach speeds, mm/s.
K_HAND_MM_S = 2000.0
K_BODY_MM_S = 1600.0
# ISO 13855:2010 clause 6: resolution limit between hand/finger and arm/body detection, mm.
D_HAND_MAX_MM = 40.0
# ISO 13855:2010 clause 6: finger width below which no intrusion distance is added, mm.
D_FINGER_MM = 14.0
# ISO 13855:2010 clause 6: intrusion factor, mm of C per mm of resolution above 14 mm.
C_PER_MM = 8.0
# ISO 13855:2010 clause 6: intrusion distance for d > 40 mm, mm.
C_ARM_MM = 850.0
# ISO 13855:2010 clause 6: lower limits of S and the threshold of the K = 1600 recomputation, mm.
S_MIN_MM = 100.0
S_SWITCH_MM = 500.0
# ISO 13855 clause 7: pressure-sensitive mats, intrusion distance (foot/leg reach), mm.
C_MAT_MM = 1200.0
# ISO/TS 15066 5.5.4 / ISO 13855: human walking speed when not measured, m/s.
V_HUMAN_MPS = 1.6

Severity = Literal["error", "warning"]


def intrusion_distance_mm(resolution_mm: float) -> float:
    """ISO 13855 C for an ESPE of detection capability d, mm: 8 (d - 14) >= 0, or 850 for d > 40."""
    if resolution_mm <= 0.0:
        raise ScenarioError(f"resolution_mm = {resolution_mm}: expected > 0 mm")
    if resolution_mm > D_HAND_MAX_MM:
        return C_ARM_MM
    return max(0.0, C_PER_MM * (resolution_mm - D_FINGER_MM))


def minimum_distance_mm(resolution_mm: float, stopping_time_s: float) -> float:
    """ISO 13855 minimum distance S = K T + C of an ESPE (light curtain) from the hazard, mm.

    `stopping_time_s` is the overall T = ESPE response + controller response + machine stopping.
    """
    if stopping_time_s < 0.0:
        raise ScenarioError(f"stopping_time_s = {stopping_time_s}: expected >= 0 s")
    t = stopping_time_s  # K in mm/s times T in s gives mm
    c = intrusion_distance_mm(resolution_mm)
    if resolution_mm > D_HAND_MAX_MM:
        return K_BODY_MM_S * t + c
    s = max(S_MIN_MM, K_HAND_MM_S * t + c)
    if s > S_SWITCH_MM:
        s = max(S_SWITCH_MM, K_BODY_MM_S * t + c)
    return s


def mat_minimum_distance_mm(stopping_time_s: float, step_height_mm: float = 0.0) -> float:
    """ISO 13855 clause 7: outer edge of a pressure-sensitive mat from the hazard, mm.

    S = 1600 T + (1200 - 0.4 H), H the height of a step the mat is mounted on (0 on the floor).
    """
    if stopping_time_s < 0.0:
        raise ScenarioError(f"stopping_time_s = {stopping_time_s}: expected >= 0 s")
    return K_BODY_MM_S * stopping_time_s + C_MAT_MM - 0.4 * step_height_mm


@dataclass(frozen=True)
class StoppingTime:
    """The parts of ISO 13855's T, s."""

    robot_s: float
    sensor_s: float
    controller_s: float

    @property
    def total_s(self) -> float:
        """T = robot stopping time + sensor response + controller response, s."""
        return self.robot_s + self.sensor_s + self.controller_s


@dataclass(frozen=True)
class DistanceVerdict:
    """Outcome of an ISO 13855 check: required S, actual distance, pass or the configured severity."""

    required_mm: float
    distance_mm: float
    stopping_time_s: float
    resolution_mm: float
    ok: bool
    severity: Severity
    message: str

    def raise_if_error(self) -> None:
        """Raise ScenarioError with the message when the check failed with severity "error"."""
        if not self.ok and self.severity == "error":
            raise ScenarioError(self.message)


def check_curtain_distance(
    name: str,
    distance_mm: float,
    resolution_mm: float,
    stopping: StoppingTime,
    severity: Severity = "error",
) -> DistanceVerdict:
    """Check a light curtain `name` placed `distance_mm` from the hazard against ISO 13855."""
    if severity not in ("error", "warning"):
        raise ScenarioError(f"severity = {severity!r}: expected 'error' or 'warning'")
    t = stopping.total_s
    s = minimum_distance_mm(resolution_mm, t)
    ok = distance_mm >= s
    verdict = "ok" if ok else ("too close" if severity == "error" else "too close (warning)")
    message = (
        f"{name}: ISO 13855 minimum distance S = K T + C = {s:.0f} mm "
        f"(d = {resolution_mm:g} mm, T = {t * 1000.0:.0f} ms = robot {stopping.robot_s * 1000.0:.0f}"
        f" + sensor {stopping.sensor_s * 1000.0:.0f} + controller {stopping.controller_s * 1000.0:.0f}"
        f" ms); distance to the hazard {distance_mm:.0f} mm: {verdict}"
    )
    return DistanceVerdict(s, distance_mm, t, resolution_mm, ok, severity, message)


@dataclass(frozen=True)
class SeparationParameters:
    """ISO/TS 15066 5.5.4 terms that do not depend on the robot speed (m, s, m/s, m/s^2)."""

    reaction_time_s: float  # T_r: sensing + controller response until the robot starts braking
    braking_decel_mps2: float  # a: constant TCP deceleration while braking (gives T_s, S_s)
    human_speed_mps: float = V_HUMAN_MPS  # v_h
    intrusion_m: float = 0.0  # C: reach into the sensed zone before detection
    human_uncertainty_m: float = 0.0  # Z_d: position uncertainty of the sensed person
    robot_uncertainty_m: float = 0.0  # Z_r: position uncertainty of the robot

    def __post_init__(self) -> None:
        if self.braking_decel_mps2 <= 0.0 or self.reaction_time_s < 0.0:
            raise ScenarioError(
                f"SSM braking_decel_mps2 = {self.braking_decel_mps2}, reaction_time_s = "
                f"{self.reaction_time_s}: expected a > 0 and T_r >= 0"
            )

    @property
    def constant_m(self) -> float:
        """C + Z_d + Z_r, m."""
        return self.intrusion_m + self.human_uncertainty_m + self.robot_uncertainty_m


def protective_separation_distance_m(
    robot_speed_mps: float,
    human_speed_mps: float,
    reaction_time_s: float,
    stopping_time_s: float,
    braking_distance_m: float,
    intrusion_m: float = 0.0,
    human_uncertainty_m: float = 0.0,
    robot_uncertainty_m: float = 0.0,
) -> float:
    """ISO/TS 15066 S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r, m."""
    s_h = human_speed_mps * (reaction_time_s + stopping_time_s)
    s_r = robot_speed_mps * reaction_time_s
    return (
        s_h + s_r + braking_distance_m + intrusion_m + human_uncertainty_m + robot_uncertainty_m
    )


def separation_distance_m(robot_speed_mps: float, p: SeparationParameters) -> float:
    """S_p for a robot braking at constant deceleration from `robot_speed_mps`, m."""
    t_s = robot_speed_mps / p.braking_decel_mps2
    s_s = robot_speed_mps**2 / (2.0 * p.braking_decel_mps2)
    return protective_separation_distance_m(
        robot_speed_mps, p.human_speed_mps, p.reaction_time_s, t_s, s_s,
        p.intrusion_m, p.human_uncertainty_m, p.robot_uncertainty_m,
    )


def allowed_robot_speed_mps(separation_m: float, p: SeparationParameters) -> float:
    """Largest v_r with S_p(v_r) <= separation (0 when even a standing robot is too close), m/s.

    S_p(v) = v^2 / (2a) + v (v_h / a + T_r) + v_h T_r + C + Z_d + Z_r; positive root of
    S_p(v) = separation.
    """
    a = p.braking_decel_mps2
    b = p.human_speed_mps / a + p.reaction_time_s
    c0 = p.human_speed_mps * p.reaction_time_s + p.constant_m - separation_m
    if c0 >= 0.0:
        return 0.0
    return a * (-b + math.sqrt(b * b - 2.0 * c0 / a))

"""A robot on a floor track: a seven-axis chain, the track's prismatic link before the arm's six.

The track is the first DH link, prismatic along z of frame 0 (the direction of travel):
A_0(s) = Tz(s) Rx(pi/2), so frame 1 is the arm's base moved by s along the track, turned about
the vertical so its y runs along the travel (the arm's J1 offset takes up the turn, see
`TrackRobot.on_track`); world_T_frame1(s) = base A_0(s). FK, the Jacobian (its first column [d; 0]) and the
limits are those of `DHRobot` unchanged. IK is the arm's own closed form (Pieper's) with its base
moved along the track to a given position: the track coordinate of `q_near` when given (a
straight line keeps the track still), else the station's: the track position nearest the target,
clipped to the travel (`track_position`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cell.kinematics.dh import DHLink, DHRobot

# Arms kept per track position (more than a program's stations and pallet slots).
ARM_CACHE_SIZE = 256


def track_link() -> DHLink:
    """The track's prismatic DH link: A_0(s) = Tz(s) Rx(pi/2), so the travel (z of frame 0) is
    y of frame 1, and z of frame 1 (the arm's J1 axis) is vertical when z of frame 0 is level."""
    return DHLink(d=0.0, a=0.0, alpha=math.pi / 2, offset=0.0, prismatic=True)


def rz(angle: float) -> NDArray[np.float64]:
    """A rotation by `angle` (rad) about z as a 4x4 transform."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


class TrackRobot(DHRobot):
    """`arm` (a six-joint DHRobot whose base is its frame 0 at track position 0) on a track
    running along `travel_dir` (world, unit) over `travel_m` = (lo, hi)."""

    def __init__(self, links: Sequence[DHLink], base: ArrayLike = np.eye(4),
                 tool: ArrayLike = np.eye(4), qlim: ArrayLike | None = None,
                 name: str = "robot_on_track") -> None:
        super().__init__(links, base, tool, qlim, name)
        if not self.links[0].prismatic or self.n != 7:
            raise ValueError(f"{name}: a track robot is a prismatic track link and six arm links")
        self._arm = DHRobot(self.links[1:], self.base @ self.links[0].transform(0.0), self.tool,
                            None if self.qlim is None else self.qlim[1:], name)
        self._arms: dict[float, DHRobot] = {}

    @classmethod
    def on_track(cls, arm: DHRobot, travel_dir: ArrayLike, travel_m: tuple[float, float],
                 name: str = "robot_on_track") -> TrackRobot:
        """`arm` (base z vertical) standing at track position 0, on a level track running along
        `travel_dir` (world). Frame 1 is the arm's frame 0 turned by -delta about its z so that
        its y runs along the travel; J1's offset grows by delta, so q1 keeps its meaning."""
        d = np.asarray(travel_dir, dtype=float)
        yaw_arm = math.atan2(float(arm.base[1, 0]), float(arm.base[0, 0]))
        delta = yaw_arm - (math.atan2(float(d[1]), float(d[0])) - math.pi / 2)
        frame1 = arm.base @ rz(-delta)
        link = track_link()
        j1 = dataclasses.replace(arm.links[0], offset=arm.links[0].offset + delta)
        lim = np.vstack([[travel_m], arm.qlim]) if arm.qlim is not None else None
        base = frame1 @ np.linalg.inv(link.transform(0.0))
        return cls((link, j1, *arm.links[1:]), base, arm.tool, lim, name)

    # ---- copies keep the kind ---------------------------------------------------------------
    def with_tool(self, tool: ArrayLike) -> TrackRobot:
        return TrackRobot(self.links, self.base, tool, self.qlim, self.name)

    def with_base(self, base: ArrayLike) -> TrackRobot:
        return TrackRobot(self.links, base, self.tool, self.qlim, self.name)

    def with_qlim(self, qlim: ArrayLike | None) -> TrackRobot:
        return TrackRobot(self.links, self.base, self.tool, qlim, self.name)

    # ---- the track ---------------------------------------------------------------------------
    @property
    def travel_dir(self) -> NDArray[np.float64]:
        """Direction of travel in the world (z of frame 0)."""
        return self.base[:3, 2].copy()

    def arm_at(self, s: float) -> DHRobot:
        """The six-joint arm with its base at track position `s` (m); kept per position (a
        program's stations are a few track positions, and a line holds one: the arm's IK
        constants are then derived once)."""
        arm = self._arms.get(s)
        if arm is None:
            if len(self._arms) >= ARM_CACHE_SIZE:
                self._arms.pop(next(iter(self._arms)))
            arm = DHRobot(self._arm.links, self.base @ self.links[0].transform(s), self.tool,
                          self._arm.qlim, self.name)
            self._arms[s] = arm
        return arm

    def mount_at(self, s: float, j1_offset: float) -> NDArray[np.float64]:
        """world_T_frame0 of the arm itself (as it stands on the carriage, J1's own offset
        `j1_offset`) at track position `s`: frame 1 turned back by the offset taken into J1."""
        return self.arm_at(s).base @ rz(self.links[1].offset - j1_offset)

    def track_position(self, p_world: ArrayLike) -> float:
        """The track position (m) whose base is nearest the point `p_world`: its projection on
        the travel, clipped to the travel limits (the station beside the carriage)."""
        s = float((np.asarray(p_world, dtype=float)[:3] - self.base[:3, 3]) @ self.travel_dir)
        if self.qlim is not None:
            s = min(max(s, float(self.qlim[0, 0])), float(self.qlim[0, 1]))
        return s

    def ik(self, T: ArrayLike, q_near: ArrayLike | None = None) -> list[NDArray[np.float64]]:
        """Every closed-form solution of the arm at one track position, [s, q1..q6] sorted by
        distance to q_near: s = q_near[0] when given, else `track_position` of the target."""
        T = np.asarray(T, dtype=float)
        if q_near is None:
            s, near = self.track_position(T[:3, 3]), None
        else:
            q_near = np.asarray(q_near, dtype=float)
            s, near = float(q_near[0]), q_near[1:]
        return [np.concatenate([[s], q]) for q in self.arm_at(s).ik(T, q_near=near)]

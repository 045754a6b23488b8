"""The one trajectory type the motion commands return and the robot controller runs."""

from __future__ import annotations

import numpy as np

from cell.trajectory.base import Profile, State
from cell.trajectory.piecewise import PiecewisePolynomial

MOTION_KINDS = ("slew", "joint", "linear")


class JointTrajectory(Profile):
    """A planned joint-space motion: a profile plus what it is (`kind`) and when each joint arrives.

    `kind` is "slew", "joint" or "linear"; `joint_durations` (n,) is when each joint reaches its
    target (equal for joint-interpolated and linear motion); `info` carries planning figures
    (e.g. the TCP path length of a linear move, the factor its duration was lengthened by).
    """

    def __init__(self, profile: Profile, kind: str, joint_durations: np.ndarray | None = None,
                 info: dict[str, float] | None = None) -> None:
        self.profile = profile
        self.kind = kind
        self.n = profile.n
        self.duration = float(profile.duration)
        self.joint_durations = (np.full(self.n, self.duration) if joint_durations is None
                                else np.asarray(joint_durations, dtype=float))
        self.info = dict(info or {})
        self._q_end = profile.at_time(self.duration)[0]
        self._q_start = profile.at_time(0.0)[0]
        self.piecewise = profile.to_piecewise()

    def at_time(self, t: float) -> State:
        """(q, qd, qdd) at t (clamped), from the exact polynomial pieces when the profile has them."""
        if self.piecewise is not None and self.duration > 0.0:
            return self.piecewise.at_time(float(t))
        return super().at_time(t)

    def to_piecewise(self) -> PiecewisePolynomial | None:
        return self.piecewise

    def _evaluate(self, t: np.ndarray) -> State:
        return self.profile._evaluate(t)

    @property
    def q_start(self) -> np.ndarray:
        return self._q_start.copy()

    @property
    def q_end(self) -> np.ndarray:
        return self._q_end.copy()

    def __repr__(self) -> str:
        return f"JointTrajectory(kind={self.kind!r}, n={self.n}, duration={self.duration:.4f} s)"

"""A payload carried at the tool: a point mass or a rigid body (gripper, part, or both).

The centre of mass is given in the tool frame (frame_n_T_tool of the DHRobot), the inertia
about the centre of mass in the tool frame's axes. `combine` lumps several rigid bodies into one
(masses add, the centre of mass is their weighted mean, inertias move by the parallel-axis
theorem I + m (|c|^2 E - c c^T)).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

import numpy as np
from numpy.typing import NDArray

from cell.kinematics.dh import Matrix3, Vector3

_ZERO3: Vector3 = (0.0, 0.0, 0.0)
_ZERO33: Matrix3 = (_ZERO3, _ZERO3, _ZERO3)


@dataclass(frozen=True)
class Payload:
    """A rigid body fixed to the tool: mass_kg, com_tool_m (3,) in the tool frame, and inertia
    (3, 3) about the centre of mass in the tool frame's axes (kg m^2; zeros: a point mass)."""

    mass_kg: float
    com_tool_m: Vector3 = _ZERO3
    inertia: Matrix3 = field(default=_ZERO33)

    def __post_init__(self) -> None:
        mass = float(self.mass_kg)
        com = np.asarray(self.com_tool_m, dtype=float)
        inertia = np.asarray(self.inertia, dtype=float)
        if not np.isfinite(mass) or mass < 0.0:
            raise ValueError(f"Payload.mass_kg: expected a mass >= 0 kg, got {self.mass_kg!r}")
        if com.shape != (3,) or not np.all(np.isfinite(com)):
            raise ValueError(f"Payload.com_tool_m: expected a finite 3-vector (m), got {self.com_tool_m!r}")
        if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
            raise ValueError(f"Payload.inertia: expected a finite 3x3 matrix (kg m^2), got {self.inertia!r}")
        if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-12 * max(1.0, np.abs(inertia).max())):
            raise ValueError(f"Payload.inertia: must be symmetric, got {inertia.tolist()}")
        object.__setattr__(self, "mass_kg", mass)
        object.__setattr__(self, "com_tool_m", tuple(float(v) for v in com))
        object.__setattr__(self, "inertia", tuple(tuple(float(v) for v in row) for row in inertia))

    @property
    def com(self) -> NDArray[np.float64]:
        """Centre of mass (3,) in the tool frame, m."""
        return np.array(self.com_tool_m)

    @property
    def inertia_mat(self) -> NDArray[np.float64]:
        """Inertia (3, 3) about the centre of mass, tool axes, kg m^2."""
        return np.array(self.inertia)


def combine(bodies: Iterable[Payload]) -> Payload:
    """One Payload equal to the rigid union of `bodies` (all in the same tool frame)."""
    items = list(bodies)
    mass = sum(b.mass_kg for b in items)
    if mass <= 0.0:
        return Payload(0.0)
    com = sum((b.mass_kg * b.com for b in items), np.zeros(3)) / mass
    inertia = np.zeros((3, 3))
    for b in items:
        c = b.com - com
        inertia += b.inertia_mat + b.mass_kg * (float(c @ c) * np.eye(3) - np.outer(c, c))
    return Payload(mass, tuple(com), tuple(map(tuple, inertia)))

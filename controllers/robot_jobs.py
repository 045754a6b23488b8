"""A robot program as data: taught points, moves and named jobs.

A taught point is a joint vector (rad, shape (n,)) or a pose world_T_tcp (4x4, m) of the job's
tool; a `Move` goes to one point by one motion type ("slew" | "joint" | "linear", or "track":
the first joint, a floor track, alone to the point's track position, the arm held) at a speed
fraction, after its interlocks `wait_for` (input signals that must all be on before the move
starts, as a robot program's WAIT on an input); a `Job` is a named tuple of moves run with one
tool frame (e.g. "gA" or "gB" of a double gripper). Obstacles are avoided by via points written in the job (approach and retract
points above a station), not by a hidden planner.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cell.errors import ScenarioError

MOVE_KINDS: tuple[str, ...] = ("slew", "joint", "linear", "track")


@dataclass(frozen=True)
class Move:
    """One motion to the taught point `point`; `speed` is a fraction (0, 1] of the limits."""

    kind: str
    point: str
    speed: float = 1.0
    wait_for: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in MOVE_KINDS:
            raise ScenarioError(f"move to {self.point!r}: motion type {self.kind!r} is not one of "
                                f"{', '.join(MOVE_KINDS)}")
        if not (0.0 < float(self.speed) <= 1.0):
            raise ScenarioError(f"move to {self.point!r}: speed {self.speed!r} must be in (0, 1]")

    def __str__(self) -> str:
        text = f"{self.kind} {self.point}" + ("" if self.speed == 1.0 else f" @{self.speed:g}")
        return text + (f" after {' and '.join(self.wait_for)}" if self.wait_for else "")


@dataclass(frozen=True)
class Job:
    """A named robot job: its moves in order and the tool frame they are taught for."""

    name: str
    moves: tuple[Move, ...] = field(default_factory=tuple)
    tool: str = "gA"

    def __post_init__(self) -> None:
        object.__setattr__(self, "moves", tuple(self.moves))
        bad = [m for m in self.moves if not isinstance(m, Move)]
        if bad:
            raise ScenarioError(f"job {self.name!r}: moves must be Move records, got {bad[0]!r}")

    def points(self) -> tuple[str, ...]:
        """The taught points the job visits, in order."""
        return tuple(m.point for m in self.moves)


def check_point(name: str, value: object, n: int) -> np.ndarray:
    """A taught point as a float array: joint vector (n,) or pose (4, 4); ScenarioError otherwise."""
    arr = np.asarray(value, dtype=float)
    if arr.shape not in ((n,), (4, 4)):
        raise ScenarioError(
            f"taught point {name!r}: expected a joint vector of {n} values (rad) or a 4x4 pose, "
            f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(f"taught point {name!r} has a non-finite value")
    if arr.shape == (4, 4):
        R = arr[:3, :3]
        if (not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0.0
                or not np.allclose(arr[3], [0.0, 0.0, 0.0, 1.0])):
            raise ScenarioError(f"taught point {name!r}: the 4x4 pose is not a rigid transform")
    arr = arr.copy()
    arr.flags.writeable = False
    return arr


def check_program(points: dict[str, np.ndarray], jobs: dict[str, Job], tools: dict[str, object],
                  home: str) -> None:
    """Every job's points and tool exist and the home point is taught; ScenarioError naming them."""
    known_points = ", ".join(sorted(points)) or "none"
    if home not in points:
        raise ScenarioError(f"home point {home!r} is not a taught point; taught: {known_points}")
    for key, job in jobs.items():
        if key != job.name:
            raise ScenarioError(f"job listed as {key!r} is named {job.name!r}")
        if job.tool not in tools:
            raise ScenarioError(
                f"job {job.name!r}: tool {job.tool!r} is not one of {', '.join(sorted(tools))}")
        for i, move in enumerate(job.moves):
            if move.point not in points:
                raise ScenarioError(
                    f"job {job.name!r} move {i + 1} ({move}): unknown point {move.point!r}; "
                    f"taught: {known_points}")

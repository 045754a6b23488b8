"""The robot program's WAITs on inputs: a move with `wait_for` starts only once they are all on.

The robot controller reads the inputs every PLC scan (`read`); when a move with interlocks is
begun (`begin`) the values seen so far no longer count, so the move starts on a scan after it
was reached (a WAIT reads the input at the next I/O update, never a value from before the
motion that led there). While a move is held (`held`) the time counts for the first input of
its list that is off, by name: the robot's interlock waits of the report.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from controllers.robot_jobs import Move


class MoveInterlocks:
    """The inputs the moves of a program wait for, their latest values and the time waited."""

    def __init__(self, moves: Iterable[Move]) -> None:
        self.signals = tuple(sorted({s for mv in moves for s in mv.wait_for}))
        self.values: dict[str, bool] = {s: False for s in self.signals}
        self.waits_s: dict[str, float] = {s: 0.0 for s in self.signals}
        self._fresh = False       # values read since the move was begun
        self._passed = True       # the current move's interlocks were met (or it has none)
        self.held_s = 0.0         # how long the current move has been held, s

    def read(self, image: Any) -> None:
        """Latch the inputs at a scan."""
        for s in self.signals:
            self.values[s] = bool(image[s])
        self._fresh = True

    def begin(self, move: Move | None) -> None:
        """A new move (None: none) is begun: it waits for fresh inputs if it has interlocks."""
        self._passed = move is None or not move.wait_for
        self._fresh = False
        self.held_s = 0.0

    def held(self, move: Move, dt: float) -> bool:
        """Whether `move` is still held at its interlocks; counts `dt` (s) for the first off."""
        if self._passed:
            return False
        off = next((s for s in move.wait_for if not self.values[s]), None) \
            if self._fresh else move.wait_for[0]
        if off is None:
            self._passed = True
            return False
        self.waits_s[off] += dt
        self.held_s += dt
        return True

    def first_off(self, move: Move) -> str:
        """The first of the move's interlocks not seen on (for a fault message)."""
        return next((s for s in move.wait_for if not (self._fresh and self.values[s])),
                    move.wait_for[0] if move.wait_for else "")

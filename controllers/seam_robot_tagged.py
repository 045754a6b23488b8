"""A station robot of a non-synchronous line: the carrier's tag selects its program.

As `controllers.seam_robot.SeamRobot`, and on each start edge it takes the program and the part
frame of the part type read from the located carrier's tag (`<tf>.<st>.tag`): the seam that
type's program traces, and where that type's part stands on the located carrier (its centre:
the part types differ in height). Inputs beside the robot's: the tag. The controller never
touches MuJoCo.
"""

from __future__ import annotations

from typing import Any

from controllers.seam_robot import PartFrame, SeamRobot, StationProgram


class TaggedSeamRobot(SeamRobot):
    """`programs`: part type -> (its program, its part frame); `tag_signal` the station's tag."""

    def __init__(self, *args: Any, programs: dict[str, tuple[StationProgram, PartFrame]],
                 tag_signal: str, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.programs = dict(programs)
        self.tag_signal = tag_signal
        self.runs_by_type: dict[str, int] = {k: 0 for k in self.programs}

    def signals(self) -> tuple[str, ...]:
        """Every signal the robot reads or writes."""
        return (*super().signals(), self.tag_signal)

    def select(self, part_type: str) -> None:
        """Take the program and part frame of `part_type`."""
        self.program, self.frame = self.programs[part_type]

    def scan(self, t: float, image: Any) -> None:
        """One PLC scan: on a start edge, the tag's program first."""
        start = bool(image[self._sig[0]])
        tag = str(image[self.tag_signal])
        if start and not self.start_prev and not self.busy and tag in self.programs:
            self.select(tag)
            self.runs_by_type[tag] += 1
        super().scan(t, image)

    def program_duration_for(self, part_type: str) -> float:
        """Planned time of `part_type`'s program from home (s)."""
        keep = (self.program, self.frame)
        self.select(part_type)
        try:
            return self.program_duration_s()
        finally:
            self.program, self.frame = keep

"""An intermittent (walking-beam) in-line cell that runs a mix of part types.

As `cell.compose.inline.InlineCell`, with station robots that pick their program by the part type
the line tracks at their nest (`controllers.seam_robot_tagged.TaggedSeamRobot`, the line's
`<tf>.<st>.tag`). `workcell check` and `workcell sequence` plan every type's program (the
non-synchronous cell's `check_programs` and `describe_programs`). The analytic cycle is the
expected value over the mix of the synchronous line's Tc = max over stations of the station
time of the part there + the index time: each station holds a different part, and the parts'
types are drawn independently by share, so E[Tc] = sum over the stations' type combinations of
the product of their shares times the longest station time of the combination, + the index time.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from cell.compose.inline import InlineCell
from cell.compose.inline_nsync import CarrierLineCell, shares


def expected_cycle_s(type_times: dict[str, dict[str, float]], mix: dict[str, float],
                     index_s: float) -> float:
    """E[max over stations of the time of the part type there] + index_s, types drawn
    independently by `mix` (s)."""
    names = list(type_times)
    total = 0.0
    for combo in itertools.product(mix, repeat=len(names)):
        p = 1.0
        for t in combo:
            p *= mix[t]
        total += p * max(type_times[n][t] for n, t in zip(names, combo))
    return total + index_s


@dataclass
class MixInlineCell(InlineCell):
    """An intermittent in-line cell running `[[part_types]]` (see the module docstring)."""

    type_times_s = CarrierLineCell.type_times_s
    check_programs = CarrierLineCell.check_programs

    def station_times_s(self) -> dict[str, float]:
        """Each station's mean program time over the mix (robot motion from home), s."""
        mix = shares(self.scenario)
        return {st: sum(mix[t] * v for t, v in times.items())
                for st, times in self.type_times_s().items()}

    def analytic(self) -> tuple[float, dict[str, float]]:
        """E[Tc] over the mix (module docstring) and its breakdown, s."""
        breakdown = {f"{k}.mean_station_s": v for k, v in self.station_times_s().items()}
        breakdown["index_s"] = self.transfer.index_time_s
        return (expected_cycle_s(self.type_times_s(), shares(self.scenario),
                                 self.transfer.index_time_s), breakdown)

    def describe_programs(self) -> tuple[list[str], str]:
        """Each station robot's program per part type with its moves' planned times, and the
        analytic estimate (what `workcell sequence` prints)."""
        out, _ = CarrierLineCell.describe_programs(self)
        estimate, breakdown = self.analytic()
        parts = ", ".join(f"{k} {v:.2f}" for k, v in breakdown.items())
        return out, (f"analytic cycle Tc = E over the mix of (the longest station time of the "
                     f"parts present + the index time) = {estimate:.2f} s ({parts})")

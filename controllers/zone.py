"""A shared zone's arbiter: robots whose work envelopes overlap at a station take turns in it.

Each robot's sequence raises `<zone>.req.<robot>` before it enters the zone (at the conveyor's
pick position, `cv1.req.r1`) and drops it when it has left; the robot controller writes
`<robot>.in_zone.<zone>` from the measured joints. The arbiter grants the zone to one robot at a
time, `<zone>.grant.<robot>`: a robot holds its grant while it requests the zone or is still in
it, and only then does the next one get it. Of several waiting, the one that asked first gets it
(scenario order on a tie). The robot's sequence starts its move into the zone only with the grant
(the interlock `zone_granted`), so two robots are never in the zone together; the one without the
grant waits outside, and the wait is counted at that interlock (lecture notes, "Interlocks":
two robots working in a common area).
"""

from __future__ import annotations

from dataclasses import dataclass

from cell.errors import ScenarioError
from cell.signals import SignalImage


@dataclass(frozen=True)
class ZoneConfig:
    """A zone by name (the station it surrounds, e.g. `cv1`) and the robots that share it."""

    name: str
    robots: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.robots) < 2 or len(set(self.robots)) != len(self.robots):
            raise ScenarioError(f"zone {self.name}: expected two or more robots of their own, "
                                f"got {self.robots!r}")

    def request(self, robot: str) -> str:
        """The signal `robot` raises to ask for the zone."""
        return f"{self.name}.req.{robot}"

    def grant(self, robot: str) -> str:
        """The signal that gives `robot` the zone."""
        return f"{self.name}.grant.{robot}"

    def in_zone(self, robot: str) -> str:
        """The robot controller's flag: `robot` is inside the zone."""
        return f"{robot}.in_zone.{self.name}"


class ZoneArbiter:
    """Grants `ZoneConfig`'s zone to one robot at a time, once per PLC scan."""

    def __init__(self, config: ZoneConfig) -> None:
        self.config = config
        self.holder: str | None = None
        self.holder_signal = f"{config.name}.zone_holder"
        self._asked_at: dict[str, float] = {}    # robot -> when its standing request rose, s
        self.grants = {r: 0 for r in config.robots}

    def declare(self, image: SignalImage) -> None:
        """Declare the requests, the grants and the holder (INT: internal to the PLC)."""
        c = self.config
        for r in c.robots:
            image.declare(c.request(r), "INT", False, f"{r} asks for zone {c.name}")
            image.declare(c.grant(r), "INT", False, f"zone {c.name} granted to {r}")
        image.declare(self.holder_signal, "INT", "", f"the robot holding zone {c.name}")

    def signals(self) -> tuple[str, ...]:
        """Every signal the arbiter reads or writes."""
        c = self.config
        return (*(c.request(r) for r in c.robots), *(c.grant(r) for r in c.robots),
                *(c.in_zone(r) for r in c.robots), self.holder_signal)

    def scan(self, t: float, image: SignalImage) -> None:
        """Release the holder once it neither asks nor is inside; then grant the first asker."""
        c = self.config
        for r in c.robots:
            if image[c.request(r)] is True:
                self._asked_at.setdefault(r, t)
            else:
                self._asked_at.pop(r, None)
        holder = self.holder
        if holder is not None and image[c.request(holder)] is False \
                and image[c.in_zone(holder)] is False:
            image[c.grant(holder)] = False
            self.holder = holder = None
        if holder is not None:
            return
        if any(image[c.in_zone(r)] is True for r in c.robots):
            return   # a robot inside without the grant (after a reset): wait until it is out
        waiting = [r for r in c.robots if r in self._asked_at]
        if not waiting:
            if image[self.holder_signal] != "":
                image[self.holder_signal] = ""
            return
        first = min(waiting, key=lambda r: (self._asked_at[r], c.robots.index(r)))
        self.holder = first
        self.grants[first] += 1
        image[c.grant(first)] = True
        image[self.holder_signal] = first

    def describe(self) -> str:
        """The arbiter's rule as text (what `workcell sequence` prints)."""
        c = self.config
        robots = ", ".join(c.robots)
        return (f"zone {c.name} (shared by {robots}):\n"
                f"  grant {c.grant('<r>')} to the first robot asking ({c.request('<r>')}),\n"
                f"  held while it asks or {c.in_zone('<r>')}; one robot at a time")

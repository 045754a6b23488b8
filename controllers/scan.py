"""The PLC scan: every controller of the cell, run in a fixed order once per scan.

Order within a scan: conveyor, machines, the arbiters of shared zones, the cell controllers (one
per robot), then whatever is appended (the robot job executors, the safety monitor). A controller reads the outputs that those before it wrote in
the same scan, and those after it wrote in the scan before.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Protocol

from cell.errors import ScenarioError
from cell.signals import SignalImage
from controllers.cell_controller import CellConfig, CellController
from controllers.conveyor import ConveyorConfig, ConveyorController
from controllers.machine import MachineConfig, MachineController
from controllers.zone import ZoneArbiter, ZoneConfig


class Scanned(Protocol):
    """Anything run once per PLC scan."""

    def scan(self, t: float, image: SignalImage) -> None:
        """One scan at simulation time `t` (s)."""


class Controllers:
    """The cell's controllers in scan order, with the figures the report needs."""

    def __init__(self, items: Iterable[Scanned]) -> None:
        self.items: list[Scanned] = list(items)

    def append(self, item: Scanned) -> None:
        """Run `item` after the controllers already here (e.g. the robot job executor)."""
        self.items.append(item)

    def insert(self, index: int, item: Scanned) -> None:
        """Run `item` at position `index` of the scan order."""
        self.items.insert(index, item)

    def scan(self, t: float, image: SignalImage) -> None:
        """One PLC scan at simulation time `t` (s)."""
        image.set_time(t)
        for item in self.items:
            item.scan(t, image)

    def declare(self, image: SignalImage) -> None:
        """Let each controller declare the internal signals it owns."""
        for item in self.items:
            declare = getattr(item, "declare", None)
            if declare is not None:
                declare(image)

    def check_signals(self, image: SignalImage) -> None:
        """Raise `ScenarioError` naming any signal a controller uses that is not declared."""
        for item in self.items:
            signals = getattr(item, "signals", None)
            if signals is not None:
                image.require(signals(), type(item).__name__)

    def of_type(self, kind: type) -> list[Scanned]:
        """The controllers that are instances of `kind`."""
        return [i for i in self.items if isinstance(i, kind)]

    def describe(self) -> str:
        """Every state table, in scan order (what `workcell sequence` prints)."""
        parts = [i.describe() for i in self.items if hasattr(i, "describe")]
        return "\n\n".join(parts)

    def interlock_waits_s(self) -> dict[str, float]:
        """Seconds waited at each named interlock: the cell's by name, others prefixed by device.

        E.g. `raw_part_present` (cell), `mc1.robot_clear` (the machine's own door interlock); in
        a cell with several robots each robot's sequence by robot (`r2.zone_granted`); a robot
        program's WAITs by their inputs (`tr1.in_position`, `tr1.zone.mc2` on a floor track).
        """
        out: dict[str, float] = {}
        several = len(self.of_type(CellController)) > 1
        for item in self.items:
            waits = getattr(item, "interlock_waits_s", None)
            if waits is None:
                continue
            if isinstance(item, CellController) and several:   # one sequence per robot
                out.update({f"{item.config.robot}.{k}": v for k, v in waits().items()})
            elif isinstance(item, CellController) or getattr(item, "waits_named_by_input", False):
                out.update(waits())   # a robot's WAITs are named by their inputs (`tr1.in_position`)
            else:
                prefix = getattr(getattr(item, "config", None), "name", type(item).__name__)
                out.update({f"{prefix}.{k}": v for k, v in waits().items()})
        return out

    def utilization(self, sim_time_s: float) -> dict[str, dict[str, float]]:
        """Fractions of `sim_time_s` busy / idle / blocked / starved, by device name.

        The robot's figures come from the cell controller's sequence (keyed by the robot name),
        each machine's and conveyor's from its own controller.
        """
        out: dict[str, dict[str, float]] = {}
        span = sim_time_s if sim_time_s > 0.0 else 1.0
        for item in self.items:
            by_cat = getattr(item, "time_by_category", None)
            if by_cat is None:
                continue
            cfg = getattr(item, "config", None)
            if isinstance(item, CellController):
                name = item.config.robot
            else:
                name = getattr(cfg, "name", type(item).__name__)
            out[name] = {k: v / span for k, v in by_cat().items()}
        return out


def build_controllers(cell: CellConfig | Sequence[CellConfig],
                      machine: MachineConfig | Sequence[MachineConfig],
                      conveyor: ConveyorConfig | None = None,
                      zones: Sequence[ZoneConfig] = (),
                      make_cell: Callable[[CellConfig], CellController] = CellController
                      ) -> Controllers:
    """Conveyor, machine (each of several, in order), zone arbiters and cell controllers (one
    per robot) in scan order (the robots are appended by the caller); `make_cell` builds each
    cell controller (a subclass, e.g. the task controller an outside chooser drives)."""
    cells = [cell] if isinstance(cell, CellConfig) else list(cell)
    conveyor = conveyor or ConveyorConfig(cells[0].conveyor)
    machines = [machine] if isinstance(machine, MachineConfig) else list(machine)
    names = tuple(m.name for m in machines)
    served = tuple(m for c in cells for m in c.all_machines)
    if names != served:
        raise ScenarioError(f"machine controllers {names} do not match the cell's machines "
                            f"{served}")
    return Controllers([ConveyorController(conveyor), *(MachineController(m) for m in machines),
                        *(ZoneArbiter(z) for z in zones), *(make_cell(c) for c in cells)])

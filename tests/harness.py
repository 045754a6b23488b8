"""Runs the controllers against the fake plant scan by scan, with a force table for tests.

A force holds a signal at a value from `t_on` to `t_off`, as a PLC force table or a stuck
sensor: the `Forcer` writes it before the conveyor and again after the machine controller, so
every controller reads the forced value (the machine's own status outputs included); at `t_off`
the value it displaced comes back (signals the plant rewrites every scan come back anyway).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from cell.signals import SignalImage, Value
from controllers.cell_controller import CellConfig, CellController
from controllers.machine import MachineConfig, MachineController
from controllers.scan import Controllers, build_controllers
from fakeplant import FakePlant, FakeTimes

SCAN_S = 0.01  # PLC scan period, s (the cell specification: default 10 ms)


@dataclass
class Force:
    """Hold `name` at `value` while `t_on <= t < t_off`."""

    name: str
    value: Value
    t_on: float = 0.0
    t_off: float = float("inf")


@dataclass
class Forcer:
    """Writes the active forces into the image (a scanned item)."""

    forces: list[Force] = field(default_factory=list)
    _saved: dict[int, Value] = field(default_factory=dict)

    def scan(self, t: float, image: SignalImage) -> None:
        """Write active forces; when a force ends, put back the value it displaced."""
        for f in self.forces:
            key = id(f)
            if f.t_on <= t < f.t_off:
                if key not in self._saved:
                    self._saved[key] = image[f.name]
                image[f.name] = f.value
            elif key in self._saved and t >= f.t_off:
                image[f.name] = self._saved.pop(key)


class Harness:
    """Fake plant + controllers + forcer, stepped at `SCAN_S`."""

    def __init__(self, variant: str = "single", n_slots: int = 4, machining_time_s: float = 8.0,
                 arrivals: list[float] | None = None, times: FakeTimes | None = None,
                 make_cell: Callable[[CellConfig], CellController] = CellController) -> None:
        self.cfg = CellConfig(variant=variant, n_slots=n_slots)
        self.image = SignalImage()
        self.plant = FakePlant(self.cfg, times or FakeTimes(),
                               arrivals if arrivals is not None else [0.0 + 3.0 * i
                                                                      for i in range(200)],
                               machining_time_s)
        self.controllers: Controllers = build_controllers(
            self.cfg, MachineConfig(machining_time_s=machining_time_s), make_cell=make_cell)
        self.forcer = Forcer()
        self.controllers.insert(0, self.forcer)
        self.controllers.insert(3, self.forcer)  # after conveyor and machine, before the cell
        self.plant.declare(self.image)
        self.controllers.declare(self.image)
        self.controllers.check_signals(self.image)
        self.k = 0

    @property
    def t(self) -> float:
        return self.k * SCAN_S

    @property
    def cell(self) -> CellController:
        return self.controllers.of_type(CellController)[0]  # type: ignore[return-value]

    @property
    def machine(self) -> MachineController:
        return self.controllers.of_type(MachineController)[0]  # type: ignore[return-value]

    def step(self) -> None:
        self.k += 1
        t = self.t
        self.image.set_time(t)
        self.plant.step(t, self.image)
        self.controllers.scan(t, self.image)

    def run_for(self, seconds: float) -> None:
        for _ in range(round(seconds / SCAN_S)):
            self.step()

    def run_until(self, done: Callable[["Harness"], bool], t_max: float) -> bool:
        """Step until `done(self)`; False if `t_max` (s of sim time) passed first."""
        while self.t < t_max:
            if done(self):
                return True
            self.step()
        return done(self)

    def place_times(self) -> list[float]:
        """Times at which the cell counted a part placed on the pallet."""
        name = self.cell.count_signals["places"]
        return [t for t, n, _ in self.image.changes if n == name]

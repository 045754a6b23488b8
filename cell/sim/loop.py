"""The simulation loop: physics steps between robot path updates and PLC scans.

Per PLC scan, in a fixed order (as a PLC does): read inputs from the plant, account for parts,
run the controllers on the signal image, apply the outputs. Per path-update period the robot
controller turns its trajectory into servo setpoints. MuJoCo steps `nstep` at a time between
these ticks. Both periods must be whole multiples of the physics timestep.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Protocol

import mujoco
import numpy as np

from cell.errors import ScenarioError
from cell.sim.plant import Plant


class ScanLogic(Protocol):
    """Anything the PLC runs once per scan."""

    def scan(self, t: float, image) -> None: ...


class PlantIO(Protocol):
    """A plant-side block with its own sensors and actuators (safety devices, fault injection):
    `read` runs right after the plant's inputs are sampled, `write` right after its outputs are
    applied, once per scan each."""

    def read(self, t: float, image) -> None: ...

    def write(self, t: float, image) -> None: ...


@dataclass
class Contacts:
    """Unwanted contacts seen during the run (robot against machine, conveyor, fence...)."""
    pairs: dict[tuple[str, str], float] = field(default_factory=dict)   # first time seen

    def note(self, t: float, a: str, b: str) -> bool:
        key = (a, b)
        if key in self.pairs:
            return False
        self.pairs[key] = t
        return True


def whole_multiple(period_s: float, dt_s: float, key: str, source: str) -> int:
    """Steps per period; a period that is not a whole multiple of the timestep is an error."""
    n = round(period_s / dt_s)
    if n < 1 or abs(n * dt_s - period_s) > 1e-9 * max(1.0, period_s):
        raise ScenarioError(f"{source}: {key}: expected a whole multiple of run.physics_dt_s "
                            f"({dt_s:g} s), got {period_s:g} s")
    return n


class Simulation:
    """Runs plant and controllers together; see the module docstring."""

    def __init__(self, plant: Plant, image, robot_ctrl, logic: list[ScanLogic], *,
                 scan_s: float, path_rate_hz: float, source: str = "scenario",
                 watch: tuple[np.ndarray, dict[int, str]] | None = None,
                 recorder=None, on_scan: Callable[[float], None] | None = None,
                 io_blocks: list[PlantIO] | None = None) -> None:
        self.plant = plant
        self.image = image
        self.robot = robot_ctrl
        self.logic = logic
        self.scan_s = scan_s
        dt = plant.m.opt.timestep
        self.n_scan = whole_multiple(scan_s, dt, "run.scan_s", source)
        self.n_path = whole_multiple(1.0 / path_rate_hz, dt, "run.path_rate_hz (as a period)", source)
        self.recorder = recorder
        self.on_scan = on_scan
        self.io_blocks: list[PlantIO] = list(io_blocks or [])
        self.contacts = Contacts()
        self._watch_mask, self._watch_names = watch if watch else (None, {})
        self.steps = 0
        self.wall_physics_s = 0.0
        self.wall_logic_s = 0.0

    @property
    def t(self) -> float:
        return float(self.plant.d.time)

    def scan(self) -> None:
        """One PLC scan: inputs, parts, logic, outputs."""
        t = self.t
        img, plant = self.image, self.plant
        img.set_time(t)
        plant.read_inputs(img)
        for io in self.io_blocks:
            io.read(t, img)
        plant.update_parts(t, img, self.scan_s)
        for block in self.logic:
            block.scan(t, img)
        plant.apply_outputs(t, img, self.scan_s)
        for io in self.io_blocks:
            io.write(t, img)
        if self._watch_mask is not None:
            self._check_contacts(t)
        if self.on_scan is not None:
            self.on_scan(t)

    def _check_contacts(self, t: float) -> None:
        d = self.plant.d
        if d.ncon == 0:
            return
        geoms = d.contact.geom[: d.ncon]
        hit = (self._watch_mask[geoms[:, 0]] != 0) & (self._watch_mask[geoms[:, 1]] != 0)
        for g1, g2 in geoms[hit != 0]:
            groups = (self._watch_names[int(self._watch_mask[g1])], self._watch_names[int(self._watch_mask[g2])])
            if groups[0] != groups[1] and "robot" in groups:
                a, b = self.plant.m.geom(int(g1)).name, self.plant.m.geom(int(g2)).name
                if self.contacts.note(t, a, b):
                    self.plant.log(t, "ERROR", "collision", f"{a} touches {b}")

    def advance(self, until_s: float) -> None:
        """Step until simulated time `until_s` (whole ticks)."""
        m, d, plant = self.plant.m, self.plant.d, self.plant
        n_scan, n_path = self.n_scan, self.n_path
        rec = self.recorder
        while d.time < until_s - 1e-12:
            i = self.steps
            w0 = time.perf_counter()
            if i % n_scan == 0:
                self.scan()
            if i % n_path == 0:
                q_sp = self.robot.servo(d.time, plant.robot_q())
                plant.set_robot_setpoint(q_sp)
                if rec is not None and rec.due(d.time):
                    rec.frame(d.time, d)
            k = min(n_scan - i % n_scan, n_path - i % n_path)
            w1 = time.perf_counter()
            mujoco.mj_step(m, d, nstep=k)
            self.wall_physics_s += time.perf_counter() - w1
            self.wall_logic_s += w1 - w0
            self.steps += k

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
from cell.sim.quiescence import Quiescence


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
                 io_blocks: list[PlantIO] | None = None, skip_quiescent: bool = False,
                 motion=None) -> None:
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
        self._contacts_checked: bytes | None = None   # contact geom pairs at the last check
        self._watch_mask, self._watch_names = watch if watch else (None, {})
        n_groups = int(self._watch_mask.max()) + 1 if self._watch_mask is not None else 1
        ids = range(n_groups)
        self._robot_pair = np.array(
            [[a != 0 and b != 0 and a != b and "robot" in (self._watch_names.get(a), self._watch_names.get(b))
              for b in ids] for a in ids], dtype=bool)
        self.steps = 0
        # Wall-time split (s): physics (mj_step), signal exchange (plant inputs and outputs, part
        # accounting, io blocks, contact watch), controllers (logic blocks' scans and the robot
        # servo), recording (recorder due/frame), hooks (on_scan); wall_logic_s = all but physics.
        self.wall_physics_s = 0.0
        self.wall_logic_s = 0.0
        self.wall_io_s = 0.0
        self.wall_controllers_s = 0.0
        self.wall_record_s = 0.0
        self.wall_hooks_s = 0.0
        # The physics step, mujoco.mj_step(m, d, nstep=k); replaceable by a wrapper with the same
        # signature (bench/run.py times raw mj_step on a copy of each state through it).
        self.step_fn: Callable[..., None] = mujoco.mj_step
        # Quiescent-time skipping (cell.sim.quiescence): `motion` is the robot controller whose
        # `moving` says whether a trajectory is active (default: the servo object itself).
        self.quiet = Quiescence(plant, motion if motion is not None else robot_ctrl,
                                period_steps=self.n_scan) if skip_quiescent else None

    @property
    def t(self) -> float:
        return float(self.plant.d.time)

    def scan(self) -> None:
        """One PLC scan: inputs, parts, logic, outputs."""
        clock = time.perf_counter
        w0 = clock()
        t = self.t
        img, plant = self.image, self.plant
        img.set_time(t)
        plant.read_inputs(img)
        for io in self.io_blocks:
            io.read(t, img)
        plant.update_parts(t, img, self.scan_s)
        w1 = clock()
        for block in self.logic:
            block.scan(t, img)
        w2 = clock()
        plant.apply_outputs(t, img, self.scan_s)
        for io in self.io_blocks:
            io.write(t, img)
        if self._watch_mask is not None:
            self._check_contacts(t)
        w3 = clock()
        self.wall_io_s += (w1 - w0) + (w3 - w2)
        self.wall_controllers_s += w2 - w1
        if self.on_scan is not None:
            self.on_scan(t)
            self.wall_hooks_s += clock() - w3

    def _check_contacts(self, t: float) -> None:
        d = self.plant.d
        ncon = d.ncon
        if ncon == 0:
            return
        geoms = d.contact.geom[:ncon]
        # The same geom pairs as at the last check (a coasted period, sleeping parts): every
        # robot pair among them was noted then, and a noted pair is never news again.
        key = geoms.tobytes()
        if key == self._contacts_checked:
            return
        self._contacts_checked = key
        groups = self._watch_mask[geoms]
        # Only a contact between two different watched groups, one of them the robot, is news.
        hit = self._robot_pair[groups[:, 0], groups[:, 1]]
        if not hit.any():
            return
        for g1, g2 in geoms[hit]:
            ids = (int(self._watch_mask[g1]), int(self._watch_mask[g2]))
            groups = (self._watch_names[ids[0]], self._watch_names[ids[1]])
            if ids[0] != ids[1] and "robot" in groups:   # two robots are two groups
                a, b = self.plant.m.geom(int(g1)).name, self.plant.m.geom(int(g2)).name
                if self.contacts.note(t, a, b):
                    self.plant.log(t, "ERROR", "collision", f"{a} touches {b}")

    def advance(self, until_s: float) -> None:
        """Step until simulated time `until_s` (whole ticks)."""
        m, d, plant = self.plant.m, self.plant.d, self.plant
        n_scan, n_path = self.n_scan, self.n_path
        rec, robot, step, clock = self.recorder, self.robot, self.step_fn, time.perf_counter
        i = self.steps
        phys = ctrl = record = 0.0
        w_start = clock()
        quiet, coast = self.quiet, False
        while d.time < until_s - 1e-12:
            i_scan, i_path = i % n_scan, i % n_path
            if i_scan == 0:
                if quiet is None:
                    self.scan()
                else:   # physics may coast through the next scan period if nothing moves
                    quiet.before_scan(self.image)
                    self.scan()
                    coast = quiet.after_scan(self.image)
            if i_path == 0:
                w0 = clock()
                q_sp = robot.servo(d.time, plant.robot_q())
                if coast and not quiet.same_setpoint(q_sp):
                    coast = False
                plant.set_robot_setpoint(q_sp)
                w1 = clock()
                ctrl += w1 - w0
                if rec is not None and rec.due(d.time):
                    if quiet is not None:
                        quiet.flush()
                    rec.frame(d.time, d)
                    record += clock() - w1
            k = min(n_scan - i_scan, n_path - i_path)
            w1 = clock()
            if coast:
                quiet.coast(k)
            else:
                if quiet is not None and quiet.pending:
                    quiet.flush()   # the twins' trees, to where the coast has taken them
                step(m, d, nstep=k)
            phys += clock() - w1
            i += k
            self.steps = i
        if quiet is not None:
            quiet.flush()   # the state whole when the caller looks (counted with the loop)
        total = clock() - w_start
        self.wall_physics_s += phys
        self.wall_logic_s += total - phys
        self.wall_controllers_s += ctrl
        self.wall_record_s += record

"""Plant-side I/O block of one gripper (or one side of a double gripper): close ramp, grasp, weld.

Per scan `write` ramps the close command of the gripper's actuator (finger aperture or cup
adhesion) over `close_time_s`, and once the grasp is sensed activates the palm-part weld at the
current relative pose (MUJOCO-NOTES: the weld stands for the grip in fast moves); opening releases
the part at once (a valve). Grasp sensing:
- fingers: both pads pressed on the part at `PAD_FORCE_MIN_N` or more;
- vacuum cup: the cup seals when its face is pressed on the part (touch >= `CUP_FORCE_MIN_N`, in
  contact with it); from then the vacuum builds up, dp(t) = dp_full (1 - exp(-t / tau)), and the
  vacuum switch closes at its set point (cell.sim.blocks.grip_hold: numbers from the model file).
Every scan a weld is on, its holding limit is checked: the force MuJoCo's constraints make the
gripper exert on the part, averaged over the last `HOLD_WINDOW_S`, against the gripper's capacity
(grip_hold). The average, because the soft weld and pad or lip contacts make a held part buzz
from scan to scan (measured: +-8 N about the mean on a 1.5 kg part on the cup in a fast move),
where a real grip gives way only to a load that lasts (air has to flow under a lifted lip, a
part to slide along the pads). An overloaded grasp, like
air loss (cell.sim.faults), takes the grip force away whatever the valve (the fingers open, the
cup vents) until the close command is withdrawn: the part falls under physics, is dropped in
transfer and goes out as scrap (`grasp overload`). `read` gives `<robot>.<tool>.grasp_ok` and
`<robot>.<tool>.open`. Where a part is, is the plant's accounting: the block tells it through
`PartAccounts`.
"""

from __future__ import annotations

from collections import deque
from typing import Any, Protocol

import mujoco
import numpy as np

from cell.build.cellmap import ToolMap
from cell.io_decl import SignalDecl, gripper_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.blocks.grip_hold import GripRating, grip_force_w
from cell.sim.parts import Part

PAD_FORCE_MIN_N = 3.0          # grasp sensed: both pads pressed at least this hard
CUP_FORCE_MIN_N = 1.0          # vacuum ok: the cup face pressed on the part
FINGER_OPEN_TOL_M = 0.002      # gripper "open" switch: within 2 mm of the open limit
HOLD_WINDOW_S = 0.05           # the grip load is judged over this window (module docstring)
OVERLOAD_REASON = "grasp overload"
AIR_LOSS_REASON = "air loss"


class PartAccounts(Protocol):
    """What a gripper block asks of the plant's part accounting (cell.sim.plant.Plant)."""

    def part_of_body(self, body: int) -> Part | None:
        """The live part in pool body `body` (an index into the part pool), if any."""
        ...

    def picked(self, part: Part, holder: str) -> None:
        """`part` is held by gripper `holder` (`r1.gA`)."""
        ...

    def released(self, part: Part) -> None:
        """`part` was let go by the gripper's opening."""
        ...

    def dropped(self, t: float, part: Part, holder: str, reason: str) -> None:
        """`part` was lost by gripper `holder` at `t` (s) while carried: it falls, then is scrap."""
        ...

    def log(self, t: float, level: str, kind: str, detail: str) -> None:
        """An event of the run."""
        ...


class GripperIO(DeviceIO):
    """One gripper on robot `robot`; see the module docstring."""

    def __init__(self, robot: str, tool: ToolMap, model: mujoco.MjModel, data: mujoco.MjData,
                 part_bodies: np.ndarray, part_geoms: np.ndarray, close_time_s: float,
                 parts: PartAccounts) -> None:
        self.robot, self.tool, self.m, self.d, self.parts = robot, tool, model, data, parts
        self.name = f"{robot}.{tool.name}"
        self.close_time_s = float(close_time_s)
        self._window = 1                       # scans in HOLD_WINDOW_S (set at the first write)
        self._part_bodies = part_bodies
        self._part_geoms = [int(g) for g in part_geoms]
        self._part_of_geom = {g: i for i, g in enumerate(self._part_geoms)}
        self._part_dofs = [int(model.jnt_dofadr[model.body_jntadr[int(b)]]) for b in part_bodies]
        self._pad_mask = np.zeros(model.ngeom, dtype=bool)
        self._pad_mask[sorted(tool.pad_geoms)] = True
        self.rating = GripRating.of(model, tool)
        self.ramp = 0.0                # close command, 0 open .. 1 closed
        self.held: Part | None = None
        self.air_ok = True
        self.sealed_at: float | None = None   # when the cup sealed on a part (vacuum), s
        self.vacuum_pa = 0.0                   # vacuum built up in the cup, Pa
        self.load_n = 0.0                      # grip load on a held part, mean over the window, N
        self._loads: deque[float] = deque()    # the window's loads, N
        self._lost: str | None = None          # why the grip force is gone (overload), if it is
        self.grasps = 0
        self.overloads = 0
        self.peak_load_fraction = 0.0          # highest load / capacity over the run
        decl = self.signals()
        self._grasp_sig, self._open_sig, self._close_sig = (s.name for s in decl)
        self._in_sig = (self._grasp_sig, self._open_sig)
        # Switch thresholds as Python floats: numpy scalars would give numpy bools.
        self._finger_open_at = float(tool.ctrl_open) - FINGER_OPEN_TOL_M
        self._open_ctrl_at = float(tool.ctrl_open) + 1e-9

    def signals(self) -> tuple[SignalDecl, ...]:
        return gripper_signals(self.robot, self.tool.name)

    def reset(self) -> None:
        """The gripper commanded open."""
        self.d.ctrl[self.tool.actuator] = self.tool.ctrl_open

    def set_air(self, ok: bool) -> None:
        """Air (or vacuum) on or lost; lost: no grip force (cell.sim.faults)."""
        self.air_ok = ok

    # --- scan ---------------------------------------------------------------------------------
    def read(self, t: float, image: SignalImage) -> None:
        tool = self.tool
        if tool.vacuum:
            opened = float(self.d.ctrl[tool.actuator]) <= self._open_ctrl_at
        else:
            opened = float(self.d.sensordata[tool.position_adr]) >= self._finger_open_at
        image.assign(self._in_sig, [self.held is not None, opened])

    def write(self, t: float, image: SignalImage, scan_s: float) -> None:
        """Ramp the gripper command; weld a part once the grasp is sensed, check its holding
        limit while held, release on open."""
        close = bool(image[self._close_sig])
        self._window = max(1, round(HOLD_WINDOW_S / scan_s))
        if not close:
            self._lost = None
        tool = self.tool
        if close and self.air_ok and self._lost is None and self.held is not None:
            if tool.vacuum:
                self.vacuum_pa = self.rating.vacuum_pa(t - self.sealed_at)
            self._check_hold(t)
        # Air loss or an overload: no grip force, whatever the valve.
        grip = close and self.air_ok and self._lost is None
        ramp_step = scan_s / max(self.close_time_s, 1e-6)
        x = min(1.0, self.ramp + ramp_step) if grip else 0.0   # opening is not ramped: a valve
        self.ramp = x
        self.d.ctrl[tool.actuator] = tool.ctrl_open + x * (tool.ctrl_closed - tool.ctrl_open)
        if grip and self.held is None:
            if tool.vacuum:
                part = self._vacuum_switch(t)
            else:
                part = self._sensed_part()
            if part is not None:
                self._weld(part)
                self._loads.clear()
                self.held = part
                self.grasps += 1
                self.parts.picked(part, self.name)
        if not grip:
            self.sealed_at, self.vacuum_pa = None, 0.0
            if self.held is not None:
                self._let_go(t, close)

    def _vacuum_switch(self, t: float) -> Part | None:
        """The vacuum builds up from the seal; the part once the switch closes.

        The cup seals when pressed on a part (`CUP_FORCE_MIN_N`); it stays sealed while the part
        is within the lip's reach (a MuJoCo contact, active or in the 2 mm gap: the lip's touch
        reading may flicker under a heavy part that settles into the cup)."""
        if self.sealed_at is None:
            sealed = self._sensed_part()
        else:
            sealed = self._sensed_part(pressed=False)
        if sealed is None:   # not (or no longer) sealed: the cup draws air, no vacuum
            self.sealed_at, self.vacuum_pa = None, 0.0
            return None
        if self.sealed_at is None:
            self.sealed_at = t
        self.vacuum_pa = self.rating.vacuum_pa(t - self.sealed_at)
        if self.vacuum_pa < self.rating.switch_fraction * self.rating.full_vacuum_pa:
            return None
        return sealed

    def _check_hold(self, t: float) -> None:
        """Compare the grip load (MuJoCo's constraint forces) with the holding capacity."""
        part, tool = self.held, self.tool
        force = grip_force_w(self.m, self.d, int(tool.welds[part.body]),
                             self._part_dofs[part.body], self._part_geoms[part.body],
                             self._pad_mask)
        loads = self._loads
        loads.append(self.rating.load_n(force, self.d.site_xmat[tool.tcp_site]))
        if len(loads) > self._window:
            loads.popleft()
        load = sum(loads) / len(loads)
        capacity = self.rating.capacity_n(self.vacuum_pa)
        self.load_n = load
        if capacity > 0.0:
            self.peak_load_fraction = max(self.peak_load_fraction, load / capacity)
        if load > capacity:
            self._lost = OVERLOAD_REASON
            self.overloads += 1
            self.parts.log(t, "WARN", "grasp_overload",
                           f"{self.name}: part {part.id} load {load:.1f} N over the holding "
                           f"capacity {capacity:.1f} N")

    def _let_go(self, t: float, close: bool) -> None:
        """Deactivate the weld: released on open, else lost in transfer (air loss, overload)."""
        part = self.held
        self.d.eq_active[self.tool.welds[part.body]] = 0
        self.held = None
        if not close:
            self.parts.released(part)
        elif self._lost is not None:   # the grip gave way: physics drops the part
            self.parts.dropped(t, part, self.name, self._lost)
        else:
            self.parts.dropped(t, part, self.name, f"dropped in transfer: {self.name} lost "
                                                         f"its grip ({AIR_LOSS_REASON})")

    def _sensed_part(self, pressed: bool = True) -> Part | None:
        """The part touching the gripper's pads (all pads for fingers), if pressed hard enough
        (`pressed`; else within contact distance)."""
        tool, d = self.tool, self.d
        s = d.sensordata
        limit = CUP_FORCE_MIN_N if tool.vacuum else PAD_FORCE_MIN_N
        if pressed and any(s[a] < limit for a in tool.sensor_adr):
            return None
        touching = set()
        part_of_geom = self._part_of_geom
        for k in range(d.ncon):
            con = d.contact[k]
            g1, g2 = int(con.geom1), int(con.geom2)
            if g1 in tool.pad_geoms and g2 in part_of_geom:
                touching.add(part_of_geom[g2])
            elif g2 in tool.pad_geoms and g1 in part_of_geom:
                touching.add(part_of_geom[g1])
        for body in sorted(touching):
            part = self.parts.part_of_body(body)
            if part is not None:
                return part
        return None

    def _weld(self, part: Part) -> None:
        """Activate the palm-part weld at the current relative pose (MUJOCO-NOTES pitfall)."""
        m, d, tool = self.m, self.d, self.tool
        eq = tool.welds[part.body]
        palm, body = tool.palm_body, self._part_bodies[part.body]
        R_palm = d.xmat[palm].reshape(3, 3)
        rel_pos = R_palm.T @ (d.xpos[body] - d.xpos[palm])
        q_inv = np.zeros(4)
        mujoco.mju_negQuat(q_inv, d.xquat[palm])
        rel_quat = np.zeros(4)
        mujoco.mju_mulQuat(rel_quat, q_inv, d.xquat[body])
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = rel_pos
        m.eq_data[eq, 6:10] = rel_quat
        m.eq_data[eq, 10] = 1.0
        d.eq_active[eq] = 1

    def report(self, sim_time_s: float) -> dict[str, Any]:
        """Grasps made, grasps lost to an overload, the highest load over capacity."""
        return {"grasps": self.grasps, "overloads": self.overloads,
                "peak_load_fraction": round(self.peak_load_fraction, 4)}

    def still(self) -> bool:
        """False while a cup's vacuum builds up towards its switch (time, not motion, decides)."""
        return self.sealed_at is None or self.held is not None

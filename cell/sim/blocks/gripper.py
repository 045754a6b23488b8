"""Plant-side I/O block of one gripper (or one side of a double gripper): close ramp, grasp, weld.

Per scan `write` ramps the close command of the gripper's actuator (finger aperture or cup
adhesion) over `close_time_s`, and once the grasp is sensed activates the palm-part weld at the
current relative pose (MUJOCO-NOTES: the weld stands for the grip in fast moves); opening releases
the part at once (a valve). Air loss (cell.sim.faults) takes the grip force away whatever the
valve: a part held is dropped in transfer. `read` gives `<robot>.<tool>.grasp_ok` and
`<robot>.<tool>.open`. Where a part is, is the plant's accounting: the block tells it through
`PartAccounts`.
"""

from __future__ import annotations

from typing import Protocol

import mujoco
import numpy as np

from cell.build.cellmap import ToolMap
from cell.io_decl import SignalDecl, gripper_signals
from cell.signals import SignalImage
from cell.sim.blocks.base import DeviceIO
from cell.sim.parts import Part

PAD_FORCE_MIN_N = 3.0          # grasp sensed: both pads pressed at least this hard
CUP_FORCE_MIN_N = 1.0          # vacuum ok: the cup face pressed on the part
FINGER_OPEN_TOL_M = 0.002      # gripper "open" switch: within 2 mm of the open limit


class PartAccounts(Protocol):
    """What a gripper block asks of the plant's part accounting (cell.sim.plant.Plant)."""

    def part_of_body(self, body: int) -> Part | None:
        """The live part in pool body `body` (an index into the part pool), if any."""
        ...

    def picked(self, part: Part, holder: str) -> None:
        """`part` is held by gripper `holder` (`gA`)."""
        ...

    def released(self, part: Part) -> None:
        """`part` was let go by the gripper's opening."""
        ...

    def dropped(self, t: float, part: Part, holder: str, reason: str) -> None:
        """`part` was lost by gripper `holder` at `t` (s) while carried: it falls, then is scrap."""
        ...


class GripperIO(DeviceIO):
    """One gripper on robot `robot`; see the module docstring."""

    def __init__(self, robot: str, tool: ToolMap, model: mujoco.MjModel, data: mujoco.MjData,
                 part_bodies: np.ndarray, part_geoms: np.ndarray, close_time_s: float,
                 parts: PartAccounts) -> None:
        self.robot, self.tool, self.m, self.d, self.parts = robot, tool, model, data, parts
        self.name = f"{robot}.{tool.name}"
        self.close_time_s = float(close_time_s)
        self._part_bodies = part_bodies
        self._part_of_geom = {int(g): i for i, g in enumerate(part_geoms)}
        self.ramp = 0.0                # close command, 0 open .. 1 closed
        self.held: Part | None = None
        self.air_ok = True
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
        """Ramp the gripper command; weld a part once the grasp is sensed, release on open."""
        close = bool(image[self._close_sig])
        tool = self.tool
        ramp_step = scan_s / max(self.close_time_s, 1e-6)
        grip = close and self.air_ok   # air loss: no grip force, whatever the valve
        x = min(1.0, self.ramp + ramp_step) if grip else 0.0   # opening is not ramped: a valve
        self.ramp = x
        self.d.ctrl[tool.actuator] = tool.ctrl_open + x * (tool.ctrl_closed - tool.ctrl_open)
        if grip and self.held is None:
            part = self._sensed_part()
            if part is not None:
                self._weld(part)
                self.held = part
                self.parts.picked(part, tool.name)
        elif not grip and self.held is not None:
            part = self.held
            self.d.eq_active[tool.welds[part.body]] = 0
            self.held = None
            if close:   # lost, not released: physics drops it; it goes out as scrap
                self.parts.dropped(t, part, tool.name, f"dropped in transfer: {self.name} lost "
                                                       "its grip (air loss)")
            else:
                self.parts.released(part)

    def _sensed_part(self) -> Part | None:
        """The part touching the gripper's pads (all pads for fingers), if pressed hard enough."""
        tool, d = self.tool, self.d
        s = d.sensordata
        limit = CUP_FORCE_MIN_N if tool.vacuum else PAD_FORCE_MIN_N
        if any(s[a] < limit for a in tool.sensor_adr):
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

    def still(self) -> bool:
        return True

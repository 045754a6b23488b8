"""Skipping quiescent physics (issue 6): coast the clock while nothing in the cell moves.

At each PLC scan boundary the loop asks whether the next scan period needs physics. It does not
when, over the scan just run,
- the robot controller has no active trajectory (`moving` is False) and the servo setpoint stays;
- the scan changed nothing: no signal changed (the image's change log did not grow), and the plant
  wrote no state (qpos, qvel, ctrl, equality activations and belt surface velocity are
  bit-identical before and after the scan: no release, park, weld, belt or actuator command);
- no dropped part is falling;
- every degree of freedom is still: |qvel| below `vel_tol` (rad/s or m/s) and |qacc| below
  `acc_tol`, except the spindle, which turns at a steady speed (|qacc| below `acc_tol`).
Then MuJoCo is not stepped for that period: the clock advances by the same additions of the
timestep that `mj_step` makes, the spindle angle by qvel * dt (its angle is observed by nothing;
the speed switch reads its velocity), every other state stays as it is (sleeping parts stay
bit-identical). The controllers still scan every period and the servo runs every path tick, so
every timer, timeout, accumulator and scheduled event (machine cycle end, arrivals, scenario
events, pallet swap, part machining time) is met at the same scan as without skipping: the first
scan that changes anything ends the coast and the physics resumes from the held state. What is
not reproduced is the sub-tolerance settling (below `vel_tol`) the skipped steps would have made.
"""

from __future__ import annotations

from typing import Any

import numpy as np

# A still joint (rad/s or m/s): the servo-held arm settles to ~1e-6 rad/s at rest; moving joints of
# the cell are > 1e-2 (issue 6 brief: judge 'still' by qvel tolerance, e.g. 1e-4 rad/s).
STILL_VEL_TOL = 1e-4
# Steady (rad/s^2 or m/s^2): over a 10 ms scan this changes a velocity by < 1e-5.
STILL_ACC_TOL = 1e-3


class Quiescence:
    """The loop's quiescence test and coasting; see the module docstring."""

    def __init__(self, plant: Any, motion: Any, vel_tol: float = STILL_VEL_TOL,
                 acc_tol: float = STILL_ACC_TOL) -> None:
        self.plant, self.motion = plant, motion
        self.vel_tol, self.acc_tol = float(vel_tol), float(acc_tol)
        m, d, c = plant.m, plant.d, plant.cmap
        self.m, self.d = m, d
        self.dt = float(m.opt.timestep)
        jnt = int(m.actuator_trnid[c.spindle_act, 0])
        self._sp_dof = int(m.jnt_dofadr[jnt])
        self._sp_qadr = int(m.jnt_qposadr[jnt])
        others = np.ones(m.nv, dtype=bool)
        others[self._sp_dof] = False
        self._others = others
        self._dof_tree = np.asarray(m.dof_treeid)
        self._belt = int(c.belt_geom)
        self._robot_act = np.asarray(c.robot_act)
        self._armed = False
        self._snap: tuple[Any, ...] = ()
        self.skipped_s = 0.0       # simulated time coasted, s
        self.skipped_steps = 0     # physics steps not taken

    def before_scan(self, img: Any) -> None:
        """Snapshot the state the scan may change (only when no trajectory is active)."""
        self._armed = not self.motion.moving
        if self._armed:
            d = self.d
            self._snap = (len(img.changes), d.qpos.copy(), d.qvel.copy(), d.ctrl.copy(),
                          d.eq_active.copy(), self.m.geom_surfacevel[self._belt].copy())

    def after_scan(self, img: Any) -> bool:
        """Whether the next scan period may coast (see the module docstring)."""
        if not self._armed or self.motion.moving or self.plant._dropped:
            return False
        d = self.d
        n, qpos, qvel, ctrl, eq, belt = self._snap
        if len(img.changes) != n:
            return False
        if not (np.array_equal(d.ctrl, ctrl) and np.array_equal(d.qpos, qpos)
                and np.array_equal(d.qvel, qvel) and np.array_equal(d.eq_active, eq)
                and np.array_equal(self.m.geom_surfacevel[self._belt], belt)):
            return False
        return self.still()

    def still(self) -> bool:
        """Every dof at rest within tolerance; the spindle at a steady speed."""
        d, others = self.d, self._others
        if float(np.max(np.abs(d.qvel[others]))) >= self.vel_tol:
            return False
        # Sleeping trees keep a stale qacc (e.g. gravity) and are still by definition.
        awake = d.tree_awake[self._dof_tree] != 0
        return not awake.any() or float(np.max(np.abs(d.qacc[awake]))) < self.acc_tol

    def same_setpoint(self, q_sp: np.ndarray) -> bool:
        """The servo's new setpoint equals the robot's actuator command (the arm stays held)."""
        return bool(np.array_equal(self.d.ctrl[self._robot_act], q_sp))

    def coast(self, k: int) -> None:
        """Advance the clock by k timesteps without physics; the spindle turns at its speed."""
        d, dt = self.d, self.dt
        t = float(d.time)
        for _ in range(k):
            t += dt            # the same additions mj_step makes
        d.time = t
        d.qpos[self._sp_qadr] += float(d.qvel[self._sp_dof]) * dt * k
        self.skipped_s += k * dt
        self.skipped_steps += k

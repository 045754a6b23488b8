"""Skipping quiescent physics (issue 6): coast the clock while nothing in the cell moves.

At each PLC scan boundary the loop asks whether the next scan period needs physics. It does not
when, over the scan just run,
- the robot controller has no active trajectory (`moving` is False) and the servo setpoint stays;
- the scan changed nothing: no signal changed (the image's change log did not grow), and the plant
  wrote no state (qpos, qvel, ctrl, equality activations and belt surface velocity are
  bit-identical before and after the scan: no release, park, weld, belt or actuator command);
- no dropped part is falling, and no vacuum cup is building up its vacuum towards its switch
  (cell.sim.blocks.gripper: time, not motion, decides when that grasp is made);
- every degree of freedom is still: |qvel| below `vel_tol` (rad/s or m/s) and |qacc| below
  `acc_tol`, except the spindles (one per machining centre), which may run up, down or steady
  while they touch nothing, each machine's door and clamp, which may move while clear of
  everything by more than they travel over the period (each of these is stepped by its twin,
  below), and the turning of a part held in a gripper, within `HELD_SPIN_TOL_RAD_S` (below).
Then the cell's MuJoCo model is not stepped for that period: the clock advances by the same
additions of the timestep that `mj_step` makes, each spindle and each moving door or clamp is
stepped alone by MuJoCo in its one-tree twin (cell.sim.twin: the same motion, joint sensors and
poses as in the whole cell, to rounding), every other state stays as it is (sleeping parts stay
bit-identical). The controllers still scan every period and the servo runs every path tick, so
every timer, timeout, accumulator and scheduled event (machine cycle end, arrivals, scenario
events, pallet swap, part machining time) is met at the same scan as without skipping: the first
scan that changes anything ends the coast and the physics resumes from the held state. What is
not reproduced is the sub-tolerance settling (below `vel_tol`) the skipped steps would have made.

The spindle. Its tree is one hinge with no contact, driven by a velocity servo, and nothing
couples it to the rest of the cell, so the twin steps it through a run-up or run-down (about 2 s
of every machining cycle, when the robot waits at the machine) as the cell would, to rounding:
those periods coast too. Without a twin (`use_twins` False, or a spindle that is not such a
tree) the spindle coasts only at a steady speed, held there: below the servo's force limit
M w' = c (w_cmd - w), with M its inertia and c the servo gain plus joint damping, so
its speed approaches the command with time constant tau = M / c and the gap still to close is
exactly |w'| tau. Coasting holds the speed where it is, at most that gap short of where physics
would take it. Nothing observes the spindle but its speed switch, far above and below the gap, and
the gap decays by the same exp(-t / tau) once physics resumes; at the next stop the deceleration
through the switch's threshold w_th is at least w_th / tau, so the switch moves by at most
gap * tau / w_th (under 0.1 ms for the 50 rad/s switch and the 0.05 rad/s gap of arm-cell
spindles: 8000 rpm, tau 0.12 s), far inside a physics step: an edge that falls that close to a
scan boundary may land one scan away (seen once, in scenarios/fault_machine.toml: a spin-up after
a fault 5 us earlier). Waiting for |w'| < `acc_tol` instead would keep the physics running
through the last 0.7 s of every spin-up.

Doors and clamps. Each is one body on a slide, with its position servo and its joint limits, and
nothing else drives it, so its twin moves it as the cell would while it touches nothing. Before
a period is coasted with one moving, its twin runs the period ahead (`TreeTwin.travel`: the
farthest the slide gets from the pose the geoms stand at) and every geom MuJoCo would test
against the door's or clamp's must be farther away than that travel plus their contact margin
(`TreeTwin.clear_by`, MuJoCo's own `mj_geomDistance`): a slide moves each of its points by its
travel, so no contact can begin within the period. Otherwise the physics runs, and the contact
(a clamp closing on its part, a door on an arm left in the doorway) is the whole cell's
(`tests/test_speed_twin.py` closes the door onto the arm both ways). About an eighth of the
default cell's time is a door opening or closing while the robot waits.

A held part. A part welded to the gripper and pressed between its pads keeps turning slowly in
the grip after the arm has stopped: measured in the double gripper's wait at the machine, 8e-3
rad/s falling to 2e-5 with a time constant of about 0.8 s, under 0.4 degrees in all (the contacts'
soft friction creeping against the weld). Its linear velocity settles within a few scans. Nothing
observes the part's attitude in the grip (the grasp signal is the weld; fixture and pallet
sensors see the part once it is set down, by position within millimetres), and the turning
still to come when coasting starts at |w| < `HELD_SPIN_TOL_RAD_S` is about |w| tau < 1 mrad,
which the physics makes up once it resumes. So a held part's angular dofs count as still below
`HELD_SPIN_TOL_RAD_S` and `HELD_SPIN_ACC_TOL` (tau = 0.8 s: |w'| = |w| / tau); the double
gripper then coasts where it waits at the machine instead of never.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from cell.sim.twin import TreeTwin

# A still joint (rad/s or m/s): the servo-held arm settles to ~1e-6 rad/s at rest; moving joints of
# the cell are > 1e-2 (issue 6 brief: judge 'still' by qvel tolerance, e.g. 1e-4 rad/s).
STILL_VEL_TOL = 1e-4
# Steady (rad/s^2 or m/s^2): over a 10 ms scan this changes a velocity by < 1e-5.
STILL_ACC_TOL = 1e-3
# The spindle counts as steady this close to the speed its servo settles at, rad/s (module
# docstring): 6e-6 of 8000 rpm.
SPINDLE_GAP_RAD_S = 0.05
# A held part's turning in the grip counts as still below these (module docstring).
HELD_SPIN_TOL_RAD_S = 1e-3
HELD_SPIN_ACC_TOL = 1e-2

_max = np.maximum.reduce   # what ndarray.max calls, without its Python wrapper


class Quiescence:
    """The loop's quiescence test and coasting; see the module docstring."""

    def __init__(self, plant: Any, motion: Any, vel_tol: float = STILL_VEL_TOL,
                 acc_tol: float = STILL_ACC_TOL, period_steps: int = 1) -> None:
        self.plant, self.motion = plant, motion
        self.period_steps = int(period_steps)   # physics steps in a scan period: one coast
        self.vel_tol, self.acc_tol = float(vel_tol), float(acc_tol)
        m, d, c = plant.m, plant.d, plant.cmap
        self.m, self.d = m, d
        self.dt = float(m.opt.timestep)
        # Every machine's spindle: (dof, qpos address, acceleration tolerance), in machine order.
        self._spindles = [self._spindle(mm.spindle_act) for mm in c.machines]
        # Each spindle's one-tree twin (cell.sim.twin; None where it has none), and the geoms of
        # its body: a twinned spindle coasts through a run-up or run-down, stepped alone, while it
        # touches nothing.
        def tree_of_act(act: int) -> int:
            return int(m.dof_treeid[m.jnt_dofadr[m.actuator_trnid[act, 0]]])

        self._twins: list[TreeTwin | None] = [TreeTwin.of(m, tree_of_act(mm.spindle_act))
                                               for mm in c.machines]
        self._twin_geoms = np.zeros(m.ngeom, dtype=bool)
        for tw in self._twins:
            if tw is not None:
                self._twin_geoms[tw.geoms] = True
        # Each machine's door and clamp (slides): coasted while moving, stepped by their twins,
        # when clear of everything by more than their travel over the period (TreeTwin.clear_by).
        slides = [TreeTwin.of(m, tree_of_act(act))
                  for mm in c.machines for act in (mm.door_act, mm.clamp_act)]
        self._slides = [tw for tw in slides if tw is not None and tw.slide]
        self._moving_slides: list[TreeTwin] = []   # those the coast steps (set by `still`)
        self.pending = 0                            # steps coasted, not yet flushed to twins
        self.use_twins = any(tw is not None for tw in self._twins) or bool(self._slides)
        self._grippers = tuple(plant.grippers.values())   # their `held` Part (or None)
        self._part_dof = [int(x) for x in c.part_dof]
        self._dof_tree = np.asarray(m.dof_treeid)
        self._belt = int(c.belt_geom)
        self._robot_act = np.asarray(c.robot_act)
        self._robot_ctrl = getattr(plant, "_ctrl_view", None)   # None: not contiguous in ctrl
        # Views into MjData / MjModel, valid for their life (the buffers are never reallocated):
        # each attribute access costs ~1 us, each of them is read every scan.
        self._watched = (d.qpos, d.qvel, d.ctrl, d.eq_active, m.geom_surfacevel[self._belt])
        self._floats = tuple(a for a in self._watched if a.dtype.kind == "f")
        self._qvel, self._qacc, self._tree_awake = d.qvel, d.qacc, d.tree_awake
        self._vbuf = np.empty(m.nv)
        self._awake_key = b""            # tree_awake bytes the awake dof list was made for
        self._awake_dofs = np.zeros(0, dtype=np.intp)
        self._abuf = np.empty(0)
        self._armed = False
        self._snap: tuple[Any, ...] = ()
        self._memo_key: tuple[Any, ...] | None = None   # inputs of the last `_still_but_twins`
        self._memo = False
        self._judged_key: tuple[Any, ...] | None = None  # what `_judged_dofs` was made for
        self._judged = (np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp))
        self.skipped_s = 0.0       # simulated time coasted, s
        self.skipped_steps = 0     # physics steps not taken

    @property
    def _sp_dof(self) -> int:
        """The first machine's spindle dof."""
        return self._spindles[0][0]

    @property
    def _sp_qadr(self) -> int:
        """The first machine's spindle qpos address."""
        return self._spindles[0][1]

    @property
    def spindle_acc_tol(self) -> float:
        """|w'| (rad/s^2) under which the first machine's spindle counts as steady."""
        return self._spindles[0][2]

    @spindle_acc_tol.setter
    def spindle_acc_tol(self, tol: float) -> None:
        dof, qadr, _ = self._spindles[0]
        self._spindles[0] = (dof, qadr, float(tol))

    @property
    def _more_spindles(self) -> tuple[tuple[int, int, float], ...]:
        """The spindles of the machines after the first."""
        return tuple(self._spindles[1:])

    def before_scan(self, img: Any) -> None:
        """Snapshot the state the scan may change (only when no trajectory is active)."""
        self.flush()
        self._armed = not self.motion.moving
        if self._armed:
            self._snap = (len(img.changes), [a.tobytes() for a in self._watched])

    def after_scan(self, img: Any) -> bool:
        """Whether the next scan period may coast (see the module docstring)."""
        self._moving_slides = []
        if not self._armed or self.motion.moving or self.plant._dropped:
            return False
        n, before = self._snap
        if len(img.changes) != n or not self._unchanged(before):
            return False
        if not all(g.still() for g in self._grippers):   # a cup's vacuum building up
            return False
        return self.still()

    def _unchanged(self, before: list[bytes]) -> bool:
        """`np.array_equal(now, before)` for every watched array, without its ~3 us each.

        Equal bytes are equal values unless an element is NaN (NaN != NaN); `x @ x` is NaN
        exactly when x holds a NaN (a sum of squares cannot make one from finite or inf values).
        Differing bytes may still be equal values (-0.0 == 0.0): those take numpy's path.
        """
        for a, b in zip(self._watched, before):
            if a.tobytes() != b:
                if not np.array_equal(a, np.frombuffer(b, dtype=a.dtype)):
                    return False
        for a in self._floats:
            x = float(a @ a)
            if x != x:
                return False
        return True

    def still(self) -> bool:
        """Every dof at rest within tolerance, but the spindles and the moving slides that
        their twins step (see the module docstring)."""
        self._moving_slides = []
        if not self._still_but_twins_memo():
            return False
        if not self.use_twins:
            return True
        # A door or clamp still, or moving clear of everything over the coming period.
        d, qvel, qacc = self.d, self._qvel, self._qacc
        moving = [tw for tw in self._slides
                  if not (abs(float(qvel[tw.dof])) < self.vel_tol
                          and abs(float(qacc[tw.dof])) < self.acc_tol)]
        for tw in moving:
            if not tw.clear_by(self.m, d, tw.travel(d, self.period_steps)):
                return False
        self._moving_slides = moving
        return True

    def _still_but_twins_memo(self) -> bool:
        """`_still_but_twins`, recomputed only when one of its inputs changed.

        Over a coasted halt those inputs stay bit-identical scan after scan (coasting writes
        nothing but the clock and the twins' trees, whose speeds the test leaves out unless a
        twin is missing), so the test is made once instead of every scan.
        """
        d = self.d
        vel_dofs, acc_dofs = self._judged_dofs()
        key = (self._qvel.take(vel_dofs).tobytes(), self._qacc.take(acc_dofs).tobytes(),
               self._tree_awake.tobytes(), d.contact.geom[:d.ncon].tobytes(),
               tuple(None if g.held is None else g.held.body for g in self._grippers),
               self.use_twins, self.vel_tol, self.acc_tol, tuple(self._spindles))
        if key != self._memo_key:
            self._memo = self._still_but_twins()
            self._memo_key = key
        return self._memo

    def _judged_dofs(self) -> tuple[np.ndarray, np.ndarray]:
        """The dofs whose speed, and those whose acceleration, `_still_but_twins` can judge: all
        but the spindles' speeds, and with the twins on, neither of the twinned trees' dofs."""
        key = (self.use_twins, tuple(self._spindles))
        if self._judged_key != key:
            nv = self.m.nv
            free_vel = {dof for dof, _, _ in self._spindles}
            free_acc: set[int] = set()
            if self.use_twins:
                free_acc = {dof for (dof, _, _), tw in zip(self._spindles, self._twins)
                            if tw is not None}
                slides = {tw.dof for tw in self._slides}
                free_vel |= slides
                free_acc |= slides
            self._judged = (np.array([i for i in range(nv) if i not in free_vel], dtype=np.intp),
                            np.array([i for i in range(nv) if i not in free_acc], dtype=np.intp))
            self._judged_key = key
        return self._judged

    def _still_but_twins(self) -> bool:
        """`still` for every dof but those of the twins' trees (the spindles always; the doors
        and clamps when `use_twins`)."""
        # max |qvel| over all dofs but the spindle: with the spindle's entry set to 0 the maximum
        # is the same (|v| >= 0, NaN propagates as in np.max), without a fancy-indexed copy.
        v = np.abs(self._qvel, out=self._vbuf)
        for dof, _, _ in self._spindles:
            v[dof] = 0.0
        # dofs that may be above acc_tol, each up to its own tolerance: the spindles, and the
        # angular dofs of a held part that turns slower than HELD_SPIN_TOL_RAD_S.
        loose = self._spindles
        if self.use_twins:
            if self._twin_geoms[self.d.contact.geom[:self.d.ncon]].any():
                return False   # a spindle touches something: its twin would not know
            loose = [(dof, qadr, math.inf if tw is not None else tol)
                     for (dof, qadr, tol), tw in zip(self._spindles, self._twins)]
            for tw in self._slides:   # judged by `still` once the rest is
                v[tw.dof] = 0.0
                loose.append((tw.dof, tw.qadr, math.inf))
        for gripper in self._grippers:
            part = gripper.held
            if part is not None:
                w0 = self._part_dof[part.body] + 3
                if float(_max(v[w0:w0 + 3])) < HELD_SPIN_TOL_RAD_S:
                    v[w0:w0 + 3] = 0.0
                    loose = loose + [(w0 + i, 0, HELD_SPIN_ACC_TOL) for i in range(3)]
        if float(_max(v)) >= self.vel_tol:
            return False
        # Sleeping trees keep a stale qacc (e.g. gravity) and are still by definition.
        awake = self._awake()
        if awake.size == 0:
            return True
        a = np.abs(self._qacc.take(awake, out=self._abuf), out=self._abuf)
        if float(_max(a)) < self.acc_tol:
            return True
        # Only those may be above acc_tol, each within its own tolerance (a spindle within its
        # gap of its settled speed). A sleeping one is not among the awake dofs: the unsteady dof
        # is then another one.
        for dof, _, tol in loose:
            if not abs(float(self._qacc[dof])) < tol:
                return False
            pos = int(np.searchsorted(awake, dof))   # the spindle's place among them
            if pos < awake.size and awake[pos] == dof:
                a[pos] = 0.0
        return float(_max(a)) < self.acc_tol

    def _spindle(self, act: int) -> tuple[int, int, float]:
        """(dof, qpos address, acceleration tolerance) of the spindle driven by actuator `act`."""
        jnt = int(self.m.actuator_trnid[act, 0])
        dof = int(self.m.jnt_dofadr[jnt])
        return dof, int(self.m.jnt_qposadr[jnt]), self._spindle_acc_tol(act, dof)

    def _spindle_acc_tol(self, act: int, dof: int) -> float:
        """|w'| (rad/s^2) at which the spindle is SPINDLE_GAP_RAD_S from its settled speed:
        gap / tau, tau = M / c (module docstring). Without a velocity feedback (c <= 0) the
        spindle has no settled speed to be near: then it must be steady like any dof."""
        m, d = self.m, self.d
        c = float(m.dof_damping[dof]) - float(m.actuator_biasprm[act, 2])
        e, col = np.zeros(m.nv), np.zeros(m.nv)
        e[dof] = 1.0
        mujoco.mj_mulM(m, d, col, e)     # column dof of the joint-space inertia (plant is forward)
        M = float(col[dof])
        if c <= 0.0 or M <= 0.0 or m.dof_frictionloss[dof] > 0.0:
            return self.acc_tol
        return max(self.acc_tol, SPINDLE_GAP_RAD_S * c / M)

    def _awake(self) -> np.ndarray:
        """Indices of the dofs of awake trees (remade only when `tree_awake` changed)."""
        key = self._tree_awake.tobytes()
        if key != self._awake_key:
            self._awake_key = key
            self._awake_dofs = np.flatnonzero(self._tree_awake[self._dof_tree] != 0)
            self._abuf = np.empty(self._awake_dofs.size)
        return self._awake_dofs

    def same_setpoint(self, q_sp: np.ndarray) -> bool:
        """The servo's new setpoint equals the robot's actuator command (the arm stays held)."""
        held = self._robot_ctrl
        if held is None:
            held = self.d.ctrl[self._robot_act]
        return bool(np.array_equal(held, q_sp))

    def coast(self, k: int) -> None:
        """Advance the clock by k timesteps without physics; the twins' trees move on (at the
        next `flush`), a spindle without one turns at its speed."""
        d, dt = self.d, self.dt
        t = float(d.time)
        for _ in range(k):
            t += dt            # the same additions mj_step makes
        d.time = t
        if self.use_twins:
            self.pending += k
        for (dof, qadr, _), tw in zip(self._spindles, self._twins):
            if tw is None or not self.use_twins:
                d.qpos[qadr] += float(d.qvel[dof]) * dt * k
        self.skipped_s += k * dt
        self.skipped_steps += k

    def flush(self) -> None:
        """Step the twins' trees (each spindle, the doors and clamps moving) by the timesteps
        coasted since the last flush: the loop calls it before anything reads the state (a scan,
        a recorded frame, the physics resuming). One call of k steps is the same as k calls of
        one: nothing but its own state and its constant controls drives a twin's tree."""
        k = self.pending
        if not k:
            return
        self.pending = 0
        d = self.d
        for tw in self._twins:
            if tw is not None:
                tw.step(d, k)   # MuJoCo steps the spindle alone (runs up, down or steady)
        for tw in self._moving_slides:
            tw.step(d, k)

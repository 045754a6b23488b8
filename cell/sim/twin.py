"""A one-tree twin: MuJoCo stepping one kinematic tree of the cell alone (the speed specification).

A tree that is one body on one hinge or slide joint, hung from bodies fixed to the world, driven
by its own actuators and touching nothing, moves as it would in the whole cell: the cell's mass
matrix is block-diagonal by tree, no constraint and no contact couples it to the rest, and its
bias and actuator forces depend on its own state and controls only. The twin is a MuJoCo model of
just that chain (the fixed ancestors, the body, its joint, its actuators, its joint sensors) with
every number copied from the cell's compiled model, so MuJoCo does the same arithmetic on it,
to rounding: it expresses a body's inertia about the centre of mass of its root's subtree, which
in the cell takes in the machine's other bodies (1e-14 relative on the first step;
`tests/test_speed_twin.py` steps both side by side through a run-up and a run-down and finds
them within 1e-12, the speed switch flipping at the same step). While the rest of the cell is
still, the loop coasts the cell and steps the twin of a spindle running up or down
(cell.sim.quiescence) instead of the whole cell.
"""

from __future__ import annotations

import mujoco
import numpy as np

_JOINT = {int(mujoco.mjtJoint.mjJNT_HINGE): "hinge", int(mujoco.mjtJoint.mjJNT_SLIDE): "slide"}
_SENSORS = {int(mujoco.mjtSensor.mjSENS_JOINTPOS): "jointpos",
            int(mujoco.mjtSensor.mjSENS_JOINTVEL): "jointvel"}


def _tendon_trees(m: mujoco.MjModel, ten: int) -> set[int]:
    """The trees a tendon's path runs through (the trees of its joints, sites and geoms)."""
    trees = set()
    for w in range(int(m.tendon_adr[ten]), int(m.tendon_adr[ten] + m.tendon_num[ten])):
        kind, obj = int(m.wrap_type[w]), int(m.wrap_objid[w])
        if kind == int(mujoco.mjtWrap.mjWRAP_JOINT):
            trees.add(int(m.dof_treeid[m.jnt_dofadr[obj]]))
        elif kind == int(mujoco.mjtWrap.mjWRAP_SITE):
            trees.add(int(m.body_treeid[m.site_bodyid[obj]]))
        elif kind in (int(mujoco.mjtWrap.mjWRAP_SPHERE), int(mujoco.mjtWrap.mjWRAP_CYLINDER)):
            trees.add(int(m.body_treeid[m.geom_bodyid[obj]]))
    return trees


class TreeTwin:
    """The twin of tree `tree` of model `m` (use `TreeTwin.of`, which says None when the tree is
    not such a tree)."""

    def __init__(self, m: mujoco.MjModel, body: int, chain: list[int], acts: list[int],
                 sensors: list[int]) -> None:
        jnt = int(m.body_jntadr[body])
        self.qadr, self.dof = int(m.jnt_qposadr[jnt]), int(m.jnt_dofadr[jnt])
        self.acts = np.array(acts, dtype=int)
        self.sensors = [(int(m.sensor_adr[s]), k) for k, s in enumerate(sensors)]
        self.body = body
        nest = "".join(f'<body name="b{i}">' for i in range(len(chain)))
        kind = _JOINT[int(m.jnt_type[jnt])]
        limit = ' limited="true" range="0 1"' if m.jnt_limited[jnt] else ""
        grav = ' gravcomp="1"' if m.body_gravcomp[body] != 0.0 else ""   # sizes ngravcomp
        g0, ng = int(m.body_geomadr[body]), int(m.body_geomnum[body])
        self.geoms = np.arange(g0, g0 + ng)
        # The body's geoms, for their poses only (no mass, no collisions).
        shapes = '<geom type="sphere" size="0.01" mass="0" contype="0" conaffinity="0"/>' * ng
        xml = (f'<mujoco><worldbody>{nest}<body name="tree"{grav}><inertial pos="0 0 0" mass="1" '
               f'diaginertia="1 1 1"/><joint name="j" type="{kind}"{limit}/>{shapes}</body>'
               f'{"</body>" * len(chain)}</worldbody><actuator>'
               + "".join(f'<general name="a{i}" joint="j"/>' for i in range(len(acts)))
               + "</actuator><sensor>"
               + "".join(f'<{_SENSORS[int(m.sensor_type[s])]} joint="j"/>' for s in sensors)
               + "</sensor></mujoco>")
        t = mujoco.MjModel.from_xml_string(xml)
        # Every number the dynamics use, copied bit for bit from the compiled cell model.
        for name in ("timestep", "integrator", "gravity", "wind", "magnetic", "density",
                     "viscosity", "disableflags", "solver", "iterations", "tolerance",
                     "ls_iterations", "ls_tolerance", "noslip_iterations", "noslip_tolerance",
                     "impratio", "cone", "o_margin", "o_solref", "o_solimp"):
            setattr(t.opt, name, getattr(m.opt, name))
        # The cell's model is big enough for MuJoCo's sparse Jacobian; the twin's would not be.
        t.opt.jacobian = (int(mujoco.mjtJacobian.mjJAC_SPARSE) if mujoco.mj_isSparse(m)
                          else int(mujoco.mjtJacobian.mjJAC_DENSE))
        t.opt.enableflags = m.opt.enableflags & ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
        # Its geoms (poses only) collide with nothing: skip the collision pipeline.
        t.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        for i, b in enumerate([*chain, body]):
            t.body_pos[i + 1], t.body_quat[i + 1] = m.body_pos[b], m.body_quat[b]
        tb = len(chain) + 1
        # (with what the compiler derives from them: the simple-body flags MuJoCo's mass-matrix
        # shortcuts go by, the subtree mass, the inertia at qpos0)
        for name in ("body_ipos", "body_iquat", "body_mass", "body_inertia", "body_gravcomp",
                     "body_sameframe", "body_simple", "body_subtreemass", "body_invweight0"):
            getattr(t, name)[tb] = getattr(m, name)[body]
        for i, b in enumerate(chain):
            for name in ("body_sameframe", "body_simple"):
                getattr(t, name)[i + 1] = getattr(m, name)[b]
        for name in ("jnt_pos", "jnt_axis", "jnt_stiffness", "jnt_range", "jnt_limited",
                     "jnt_margin", "jnt_solref", "jnt_solimp", "qpos_spring", "qpos0"):
            src = getattr(m, name)
            getattr(t, name)[0] = src[self.qadr] if name in ("qpos_spring", "qpos0") else src[jnt]
        for name in ("dof_armature", "dof_damping", "dof_frictionloss", "dof_M0", "dof_simplenum",
                     "dof_invweight0"):
            getattr(t, name)[0] = getattr(m, name)[self.dof]
        for i, a in enumerate(acts):
            for name in ("actuator_gaintype", "actuator_biastype", "actuator_dyntype",
                         "actuator_gainprm", "actuator_biasprm", "actuator_dynprm",
                         "actuator_gear", "actuator_ctrlrange", "actuator_forcerange",
                         "actuator_ctrllimited", "actuator_forcelimited", "actuator_acc0",
                         "actuator_length0", "actuator_lengthrange"):
                getattr(t, name)[i] = getattr(m, name)[a]
        for k, s in enumerate(sensors):
            t.sensor_noise[k], t.sensor_cutoff[k] = m.sensor_noise[s], m.sensor_cutoff[s]
        for name in ("geom_pos", "geom_quat", "geom_sameframe"):
            getattr(t, name)[:] = getattr(m, name)[self.geoms]
        self.slide = int(m.jnt_type[jnt]) == int(mujoco.mjtJoint.mjJNT_SLIDE)
        self._tb = tb
        self.model = t
        self.data = mujoco.MjData(t)
        self._scratch = mujoco.MjData(t)
        self._ahead, self._ahead_from = 0, ()   # steps `travel` took ahead, and from what state
        self._bound: tuple | None = None         # (the MjData, views into it) of `_views`
        self._candidates = self._collision_candidates(m)

    def _collision_candidates(self, m: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
        """(tree geom, other geom) pairs MuJoCo would test for contact: compatible contype /
        conaffinity, different bodies, the body pair not excluded."""
        excluded = {int(x) for x in m.exclude_signature}
        ours, others = [], []
        for g in self.geoms:
            if not (m.geom_contype[g] or m.geom_conaffinity[g]):
                continue
            for o in range(m.ngeom):
                if int(m.geom_bodyid[o]) == self.body:
                    continue
                if not (m.geom_contype[g] & m.geom_conaffinity[o]
                        or m.geom_contype[o] & m.geom_conaffinity[g]):
                    continue
                b1, b2 = sorted((self.body, int(m.geom_bodyid[o])))
                if (b1 << 16) + b2 in excluded:
                    continue
                ours.append(int(g))
                others.append(o)
        return np.array(ours, dtype=int), np.array(others, dtype=int)

    @classmethod
    def of(cls, m: mujoco.MjModel, tree: int) -> "TreeTwin | None":
        """The twin of `tree`, or None where the tree is more than one body on one unlimited,
        frictionless hinge or slide below fixed bodies, with stateless joint actuators, no
        equality constraint and no sensor but joint position and velocity."""
        body = int(m.tree_bodyadr[tree])
        if int(m.tree_bodynum[tree]) != 1 or int(m.body_jntnum[body]) != 1:
            return None
        jnt = int(m.body_jntadr[body])
        if int(m.jnt_type[jnt]) not in _JOINT or m.dof_frictionloss[m.jnt_dofadr[jnt]] != 0.0:
            return None
        chain, b = [], int(m.body_parentid[body])
        while b != 0:
            if int(m.body_jntnum[b]) != 0 or int(m.body_weldid[b]) != 0:
                return None
            chain.insert(0, b)
            b = int(m.body_parentid[b])
        trn = (int(mujoco.mjtTrn.mjTRN_JOINT), int(mujoco.mjtTrn.mjTRN_JOINTINPARENT))
        acts = []
        for a in range(m.nu):
            on = int(m.actuator_trntype[a]) in trn and int(m.actuator_trnid[a, 0]) == jnt
            if on and int(m.actuator_dyntype[a]) != int(mujoco.mjtDyn.mjDYN_NONE):
                return None
            if not on and int(m.actuator_trntype[a]) == int(mujoco.mjtTrn.mjTRN_TENDON):
                ten = int(m.actuator_trnid[a, 0])
                if tree in _tendon_trees(m, ten):
                    return None
            elif not on and int(m.actuator_trntype[a]) not in trn:
                return None   # site or body transmissions: could reach this tree; not checked
            if on:
                acts.append(a)
        if acts and acts != list(range(acts[0], acts[0] + len(acts))):
            return None   # `step` reads and writes them as one slice of ctrl
        for e in range(m.neq):
            if body in (int(m.eq_obj1id[e]), int(m.eq_obj2id[e])) or (
                    int(m.eq_type[e]) == int(mujoco.mjtEq.mjEQ_JOINT)
                    and jnt in (int(m.eq_obj1id[e]), int(m.eq_obj2id[e]))):
                return None
        sensors = []
        for s in range(m.nsensor):
            if int(m.sensor_objtype[s]) == int(mujoco.mjtObj.mjOBJ_JOINT) and \
                    int(m.sensor_objid[s]) == jnt:
                if int(m.sensor_type[s]) not in _SENSORS:
                    return None
                sensors.append(s)
            elif int(m.sensor_objtype[s]) in (int(mujoco.mjtObj.mjOBJ_BODY),
                                              int(mujoco.mjtObj.mjOBJ_XBODY)) and \
                    int(m.sensor_objid[s]) == body:
                return None
        return cls(m, body, chain, acts, sensors)

    def step(self, d: mujoco.MjData, k: int) -> None:
        """Step the tree k timesteps from its state and controls in `d` and write back its
        position, velocity, acceleration, actuator forces, joint sensors and poses, as `mj_step`
        of the whole cell leaves them (sensors and poses are of the state the last step started
        from). The k steps `travel` has just taken from this same state are not taken again."""
        v = self._views(d)
        if self._ahead and k == self._ahead and self._ahead_from == self._state(v):
            td, self._scratch, self.data = self._scratch, self.data, self._scratch
        else:
            td = self.data
            self._load(v, td)
            mujoco.mj_step(self.model, td, nstep=k)
        self._ahead = 0
        (qpos, qvel, qacc, warm, _, force, sensors, xpos, xquat, xmat, xipos, ximat, gpos,
         gmat) = v
        qpos[0], qvel[0], qacc[0], warm[0] = td.qpos[0], td.qvel[0], td.qacc[0], \
            td.qacc_warmstart[0]
        force[:] = td.actuator_force
        if sensors:
            sd = td.sensordata
            for view, i in sensors:
                view[0] = sd[i]
        tb = self._tb
        xpos[:], xquat[:], xmat[:] = td.xpos[tb], td.xquat[tb], td.xmat[tb]
        xipos[:], ximat[:] = td.xipos[tb], td.ximat[tb]
        gpos[:], gmat[:] = td.geom_xpos, td.geom_xmat

    def _views(self, d: mujoco.MjData) -> tuple:
        """Views into `d` of what `step` reads and writes (each MjData attribute access costs
        about a microsecond; the views, once, none)."""
        if self._bound is not None and self._bound[0] is d:
            return self._bound[1]
        q, v, b = self.qadr, self.dof, self.body
        a0, na = int(self.acts[0]) if self.acts.size else 0, int(self.acts.size)
        if na and not np.array_equal(self.acts, np.arange(a0, a0 + na)):
            raise ValueError("a twin's actuators must be consecutive in the model")
        g0, ng = int(self.geoms[0]) if self.geoms.size else 0, int(self.geoms.size)
        views = (d.qpos[q:q + 1], d.qvel[v:v + 1], d.qacc[v:v + 1], d.qacc_warmstart[v:v + 1],
                 d.ctrl[a0:a0 + na], d.actuator_force[a0:a0 + na],
                 [(d.sensordata[adr:adr + 1], i) for adr, i in self.sensors],
                 d.xpos[b], d.xquat[b], d.xmat[b], d.xipos[b], d.ximat[b],
                 d.geom_xpos[g0:g0 + ng], d.geom_xmat[g0:g0 + ng])
        self._bound = (d, views)
        return views

    @staticmethod
    def _state(v: tuple) -> tuple[float, ...]:
        return (float(v[0][0]), float(v[1][0]), float(v[3][0]), *v[4].tolist())

    @staticmethod
    def _load(v: tuple, td: mujoco.MjData) -> None:
        td.qpos[0], td.qvel[0], td.qacc_warmstart[0] = v[0][0], v[1][0], v[3][0]
        td.ctrl[:] = v[4]

    def travel(self, d: mujoco.MjData, n: int) -> float:
        """The farthest the joint gets, over the next n steps from its state in `d`, from where
        the poses in `d` put it (they are those the last step started from, one step of qvel
        behind qpos, as mj_step leaves them): m for a slide, rad for a hinge. Those n steps are
        kept for a `step` of n from the same state."""
        td, v = self._scratch, self._views(d)
        self._load(v, td)
        q_now = float(v[0][0])
        q_pose = q_now - float(v[1][0]) * self.model.opt.timestep
        far = abs(q_now - q_pose)
        tq = td.qpos
        for _ in range(n):
            mujoco.mj_step(self.model, td)
            far = max(far, abs(float(tq[0]) - q_pose))
        self._ahead, self._ahead_from = n, self._state(v)
        return far

    def clear_by(self, m: mujoco.MjModel, d: mujoco.MjData, reach: float) -> bool:
        """Whether every geom MuJoCo would test against the tree's is farther from it than its
        contact margin plus `reach` (m), as the poses in `d` stand. A slide moves every point of
        the body by its joint travel, so a distance changes by at most the travel: no contact can
        start while the travel stays below `reach`."""
        ours, others = self._candidates
        if ours.size == 0:
            return True
        margin = m.geom_margin[ours] + m.geom_margin[others]
        # Bounding spheres first (numpy, every pair), then MuJoCo's distance for the near ones.
        centre = np.linalg.norm(d.geom_xpos[ours] - d.geom_xpos[others], axis=1)
        near = centre - m.geom_rbound[ours] - m.geom_rbound[others] <= reach + margin
        for g, o, mg in zip(ours[near], others[near], margin[near]):
            limit = float(reach + mg) + 1e-6
            if mujoco.mj_geomDistance(m, d, int(g), int(o), limit + 1e-3, None) <= limit:
                return False
        return True

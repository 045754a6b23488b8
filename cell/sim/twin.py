"""A one-tree twin: MuJoCo stepping one kinematic tree of the cell alone (issue 6).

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
        xml = (f'<mujoco><worldbody>{nest}<body name="tree"><inertial pos="0 0 0" mass="1" '
               f'diaginertia="1 1 1"/><joint name="j" type="{kind}"/></body>'
               f'{"</body>" * len(chain)}</worldbody><actuator>'
               + "".join(f'<general name="a{i}" joint="j"/>' for i in range(len(acts)))
               + "</actuator><sensor>"
               + "".join(f'<{_SENSORS[int(m.sensor_type[s])]} joint="j"/>' for s in sensors)
               + "</sensor></mujoco>")
        t = mujoco.MjModel.from_xml_string(xml)
        # Every number the dynamics use, copied bit for bit from the compiled cell model.
        for name in ("timestep", "integrator", "gravity", "wind", "magnetic", "density",
                     "viscosity", "disableflags"):
            setattr(t.opt, name, getattr(m.opt, name))
        t.opt.enableflags = m.opt.enableflags & ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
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
        for name in ("jnt_pos", "jnt_axis", "jnt_stiffness", "qpos_spring", "qpos0"):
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
        self.model = t
        self.data = mujoco.MjData(t)

    @classmethod
    def of(cls, m: mujoco.MjModel, tree: int) -> "TreeTwin | None":
        """The twin of `tree`, or None where the tree is more than one body on one unlimited,
        frictionless hinge or slide below fixed bodies, with stateless joint actuators, no
        equality constraint and no sensor but joint position and velocity."""
        body = int(m.tree_bodyadr[tree])
        if int(m.tree_bodynum[tree]) != 1 or int(m.body_jntnum[body]) != 1:
            return None
        jnt = int(m.body_jntadr[body])
        if int(m.jnt_type[jnt]) not in _JOINT or m.jnt_limited[jnt] or \
                m.dof_frictionloss[m.jnt_dofadr[jnt]] != 0.0:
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
        position, velocity, acceleration, actuator forces and joint sensors, as `mj_step` of the
        whole cell leaves them (a sensor reads the state the last step started from)."""
        t, td = self.model, self.data
        td.time = d.time
        td.qpos[0] = d.qpos[self.qadr]
        td.qvel[0] = d.qvel[self.dof]
        td.qacc_warmstart[0] = d.qacc_warmstart[self.dof]
        td.ctrl[:] = d.ctrl[self.acts]
        mujoco.mj_step(t, td, nstep=k)
        d.qpos[self.qadr] = td.qpos[0]
        d.qvel[self.dof] = td.qvel[0]
        d.qacc[self.dof] = td.qacc[0]
        d.qacc_warmstart[self.dof] = td.qacc_warmstart[0]
        d.actuator_force[self.acts] = td.actuator_force
        for adr, i in self.sensors:
            d.sensordata[adr] = td.sensordata[i]

"""The robot twin measured by bench/robot_twin.py: the robot tree(s) and held part(s) alone in their own MuJoCo model.

What it holds. The cell's MjSpec (`cell.build.assemble.build_spec`, the spec the cell is compiled
from) with everything deleted but the robot's kinematic tree(s) (every body of a tree that has a
robot dof: the arm's links, the tool and its fingers or cup, the fixed base they hang from) and,
while parts are held, those parts (free bodies): the world's own geoms (floor), every other
device, every other part, the actuators, sensors, tendons, equalities and contact exclusions of
what is gone, the keyframes. Left: the arm's servos, the gripper's actuator, its finger tendon and
coupling, the joint, torque, tendon and pad sensors, the active grasp welds, the gripper-part
contacts (MuJoCo's own collision among what is left).

How the numbers are copied. Compiling the cut spec derives some numbers from the model as a whole
(the model statistics, the inverse weights, the actuators' acc0),
so after compiling every per-object array of MjModel (body_, jnt_, dof_, geom_, site_, actuator_,
sensor_, eq_, tendon_ and qpos0 / qpos_spring) is copied over from the cell's compiled model for
the objects the twin keeps, matched by name (dofs and qpos through their joints), all but the
index arrays (ids, addresses, counts); the options (but `jacobian`: the cell's is sparse, and the
twin is made sparse too, for the same arithmetic) and the model statistics are copied whole. The
weld's relative pose (`eq_data`), which the gripper writes at each grasp, is copied at each sync.
Compilation order keeps the cell's relative order of bodies, dofs and constraints.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from cell.build.assemble import build_spec
from cell.scenario import Scenario

# Per-object arrays of MjModel copied from the cell, by prefix: (prefix, count attribute).
_PREFIXES = (("body_", "nbody"), ("jnt_", "njnt"), ("dof_", "nv"), ("geom_", "ngeom"),
             ("site_", "nsite"), ("actuator_", "nu"), ("sensor_", "nsensor"), ("eq_", "neq"),
             ("tendon_", "ntendon"))
_INDEX_SUFFIXES = ("adr", "num", "id", "plugin")     # ids, addresses and counts: the twin's own
_OPTIONS = ("timestep", "integrator", "gravity", "wind", "magnetic", "density", "viscosity",
            "disableflags", "enableflags", "solver", "iterations", "tolerance", "ls_iterations",
            "ls_tolerance", "noslip_iterations", "noslip_tolerance", "ccd_iterations",
            "ccd_tolerance", "impratio", "cone", "o_margin", "o_solref", "o_solimp",
            "o_friction", "sleep_tolerance", "disableactuator")
_STATS = ("meaninertia", "meanmass", "meansize", "extent", "center")
_OBJ = mujoco.mjtObj


def robot_bodies(m: mujoco.MjModel, robot_dofs: np.ndarray) -> list[int]:
    """The bodies of the robot tree(s) (those with a robot dof) and the fixed bodies they hang
    from (up to the world, not included), in the cell's body order."""
    trees = {int(m.dof_treeid[v]) for v in robot_dofs}
    out = {b for b in range(1, m.nbody) if int(m.body_treeid[b]) in trees}
    for b in list(out):
        p = int(m.body_parentid[b])
        while p != 0:
            out.add(p)
            p = int(m.body_parentid[p])
    return sorted(out)


def _name(m: mujoco.MjModel, obj: int, i: int) -> str:
    return mujoco.mj_id2name(m, obj, i) or ""


@dataclass(frozen=True)
class Maps:
    """Cell ids and the twin's ids of the same objects, one array pair per kind."""
    body: tuple[np.ndarray, np.ndarray]
    jnt: tuple[np.ndarray, np.ndarray]
    dof: tuple[np.ndarray, np.ndarray]
    qpos: tuple[np.ndarray, np.ndarray]
    geom: tuple[np.ndarray, np.ndarray]
    site: tuple[np.ndarray, np.ndarray]
    actuator: tuple[np.ndarray, np.ndarray]
    sensor: tuple[np.ndarray, np.ndarray]
    sensordata: tuple[np.ndarray, np.ndarray]
    eq: tuple[np.ndarray, np.ndarray]
    tendon: tuple[np.ndarray, np.ndarray]


def _pairs(m: mujoco.MjModel, t: mujoco.MjModel, obj: int, n_t: int) -> tuple[np.ndarray, np.ndarray]:
    cell_ids, twin_ids = [], []
    for i in range(n_t):
        j = mujoco.mj_name2id(m, obj, _name(t, obj, i))
        if j < 0:
            raise ValueError(f"twin object {_name(t, obj, i)!r} not in the cell")
        cell_ids.append(j)
        twin_ids.append(i)
    return np.array(cell_ids, dtype=np.intp), np.array(twin_ids, dtype=np.intp)


def _ids(a: list[int]) -> np.ndarray:
    return np.array(a, dtype=np.intp)


def _maps(m: mujoco.MjModel, t: mujoco.MjModel) -> Maps:
    body = _pairs(m, t, _OBJ.mjOBJ_BODY, t.nbody)
    jnt = _pairs(m, t, _OBJ.mjOBJ_JOINT, t.njnt)
    sizes = {0: 7, 1: 4, 2: 1, 3: 1}   # free, ball, slide, hinge: qpos size
    dsizes = {0: 6, 1: 3, 2: 1, 3: 1}
    cq, tq, cv, tv = [], [], [], []
    for cj, tj in zip(*jnt):
        k = int(m.jnt_type[cj])
        cq += range(int(m.jnt_qposadr[cj]), int(m.jnt_qposadr[cj]) + sizes[k])
        tq += range(int(t.jnt_qposadr[tj]), int(t.jnt_qposadr[tj]) + sizes[k])
        cv += range(int(m.jnt_dofadr[cj]), int(m.jnt_dofadr[cj]) + dsizes[k])
        tv += range(int(t.jnt_dofadr[tj]), int(t.jnt_dofadr[tj]) + dsizes[k])
    sensor = _pairs(m, t, _OBJ.mjOBJ_SENSOR, t.nsensor)
    cs, ts = [], []
    for c, w in zip(*sensor):
        cs += range(int(m.sensor_adr[c]), int(m.sensor_adr[c] + m.sensor_dim[c]))
        ts += range(int(t.sensor_adr[w]), int(t.sensor_adr[w] + t.sensor_dim[w]))
    return Maps(body=body, jnt=jnt, dof=(_ids(cv), _ids(tv)), qpos=(_ids(cq), _ids(tq)),
                geom=_pairs(m, t, _OBJ.mjOBJ_GEOM, t.ngeom),
                site=_pairs(m, t, _OBJ.mjOBJ_SITE, t.nsite),
                actuator=_pairs(m, t, _OBJ.mjOBJ_ACTUATOR, t.nu), sensor=sensor,
                sensordata=(_ids(cs), _ids(ts)), eq=_pairs(m, t, _OBJ.mjOBJ_EQUALITY, t.neq),
                tendon=_pairs(m, t, _OBJ.mjOBJ_TENDON, t.ntendon))


def _cut_spec(scenario: Scenario, m: mujoco.MjModel, keep_bodies: set[str],
              keep_welds: set[str]) -> mujoco.MjSpec:
    """The cell's spec with all but `keep_bodies` (and their subtrees) and the welds deleted."""
    spec = build_spec(scenario)
    for key in list(spec.keys):
        spec.delete(key)
    for b in list(spec.worldbody.bodies):
        if b.name not in keep_bodies:
            spec.delete(b)
    for g in list(spec.worldbody.geoms):
        spec.delete(g)
    for s in list(spec.worldbody.sites):
        spec.delete(s)
    bodies = {b.name for b in spec.bodies}
    joints = {j.name for j in spec.joints}
    sites = {s.name for s in spec.sites}
    tendons = set()
    for ten in list(spec.tendons):
        j = mujoco.mj_name2id(m, _OBJ.mjOBJ_TENDON, ten.name)
        objs = [int(m.wrap_objid[w]) for w in range(int(m.tendon_adr[j]),
                                                     int(m.tendon_adr[j] + m.tendon_num[j]))]
        if all(_name(m, _OBJ.mjOBJ_JOINT, o) in joints for o in objs):
            tendons.add(ten.name)
        else:
            spec.delete(ten)
    for a in list(spec.actuators):
        if a.target not in joints | tendons | sites | bodies:
            spec.delete(a)
    for s in list(spec.sensors):
        if s.objname not in joints | tendons | sites | bodies:
            spec.delete(s)
    for e in list(spec.equalities):
        weld = e.type == mujoco.mjtEq.mjEQ_WELD
        if (weld and e.name not in keep_welds) or e.name1 not in bodies | joints or \
                (e.name2 and e.name2 not in bodies | joints):
            spec.delete(e)
    for x in list(spec.excludes):
        if x.bodyname1 not in bodies or x.bodyname2 not in bodies:
            spec.delete(x)
    for p in list(spec.pairs):
        spec.delete(p)
    return spec


def _copy_numbers(m: mujoco.MjModel, t: mujoco.MjModel, maps: Maps) -> None:
    """Every per-object array but the index arrays, from cell to twin (module docstring)."""
    by_prefix = {"body_": maps.body, "jnt_": maps.jnt, "dof_": maps.dof, "geom_": maps.geom,
                 "site_": maps.site, "actuator_": maps.actuator, "sensor_": maps.sensor,
                 "eq_": maps.eq, "tendon_": maps.tendon}
    for prefix, count in _PREFIXES:
        cell_ids, twin_ids = by_prefix[prefix]
        for name in dir(m):
            if not name.startswith(prefix) or name.endswith(_INDEX_SUFFIXES):
                continue
            src, dst = getattr(m, name), getattr(t, name, None)
            if not isinstance(src, np.ndarray) or dst is None or src.ndim == 0 or \
                    src.shape[0] != getattr(m, count) or dst.shape[1:] != src.shape[1:]:
                continue
            dst[twin_ids] = src[cell_ids]
    for name in ("qpos0", "qpos_spring"):
        getattr(t, name)[maps.qpos[1]] = getattr(m, name)[maps.qpos[0]]
    for name in _OPTIONS:
        setattr(t.opt, name, getattr(m.opt, name))
    t.opt.jacobian = int(mujoco.mjtJacobian.mjJAC_SPARSE if mujoco.mj_isSparse(m)
                         else mujoco.mjtJacobian.mjJAC_DENSE)
    for name in _STATS:
        setattr(t.stat, name, getattr(m.stat, name))


class RobotTwin:
    """The twin model for one set of active grasp welds (module docstring), with the index maps
    that load it from the cell's MjData and write it back."""

    def __init__(self, scenario: Scenario, m: mujoco.MjModel, robot_dofs: np.ndarray,
                 welds: tuple[int, ...]) -> None:
        self.welds = welds
        self.robot_bodies = robot_bodies(m, robot_dofs)
        self.part_bodies = sorted({int(m.eq_obj2id[e]) for e in welds})
        keep = {_name(m, _OBJ.mjOBJ_BODY, b) for b in self.robot_bodies + self.part_bodies}
        spec = _cut_spec(scenario, m, keep, {_name(m, _OBJ.mjOBJ_EQUALITY, e) for e in welds})
        self.model = t = spec.compile()
        self.maps = _maps(m, t)
        _copy_numbers(m, t, self.maps)
        self.data = mujoco.MjData(t)
        cb = set(self.robot_bodies + self.part_bodies)
        # The geoms that move with the twin (not on the fixed base) and their cell ids.
        self.moving_geoms = np.array([g for g in range(m.ngeom) if int(m.geom_bodyid[g]) in cb
                                      and int(m.body_weldid[m.geom_bodyid[g]]) != 0], dtype=np.intp)
        self.cell_geoms = np.zeros(m.ngeom, dtype=bool)
        self.cell_geoms[[g for g in range(m.ngeom) if int(m.geom_bodyid[g]) in cb]] = True
        gmap = dict(zip(*[a.tolist() for a in self.maps.geom]))
        self.moving_geoms_twin = np.array([gmap[int(g)] for g in self.moving_geoms], dtype=np.intp)
        self.cell_dofs = np.zeros(m.nv, dtype=bool)
        self.cell_dofs[self.maps.dof[0]] = True
        ceq, teq = self.maps.eq
        self._runs: list | None = None   # write_back's slice runs, made on first use
        self._weld_rows = [(int(c), int(w)) for c, w in zip(ceq, teq) if int(c) in welds]
        # Which entries of the qpos / dof maps are the held parts' (their free joints).
        parts = set(self.part_bodies)
        part_q = np.array([int(m.jnt_bodyid[j]) in parts for j in range(m.njnt)])
        q_jnt = np.searchsorted(m.jnt_qposadr, self.maps.qpos[0], side="right") - 1
        v_jnt = np.asarray(m.dof_jntid)[self.maps.dof[0]]
        self._part_q, self._part_v = part_q[q_jnt], part_q[v_jnt]

    def load(self, m: mujoco.MjModel, d: mujoco.MjData, td: mujoco.MjData) -> None:
        """Put the cell's state of the twin's trees (and the weld poses) into twin data `td`."""
        mp, t = self.maps, self.model
        td.time = d.time
        td.qpos[mp.qpos[1]] = d.qpos[mp.qpos[0]]
        td.qvel[mp.dof[1]] = d.qvel[mp.dof[0]]
        td.qacc_warmstart[mp.dof[1]] = d.qacc_warmstart[mp.dof[0]]
        td.ctrl[mp.actuator[1]] = d.ctrl[mp.actuator[0]]
        for c, w in self._weld_rows:
            t.eq_data[w] = m.eq_data[c]
        td.eq_active[mp.eq[1]] = d.eq_active[mp.eq[0]]

    def write_back(self, td: mujoco.MjData, d: mujoco.MjData) -> None:
        """Write the twin's state, forces, sensors and poses into the cell's data `d`, as a loop
        stepping the twin would (what `mj_step` of the cell leaves for these objects), one slice
        copy per contiguous run of ids."""
        if self._runs is None:
            self._runs = self._make_runs()
        for name, runs in self._runs:
            src, dst = getattr(td, name), getattr(d, name)
            for (c0, c1), (t0, t1) in runs:
                dst[c0:c1] = src[t0:t1]

    def _make_runs(self) -> list[tuple[str, list[tuple[tuple[int, int], tuple[int, int]]]]]:
        mp = self.maps
        by = {"qpos": mp.qpos, "qvel": mp.dof, "qacc": mp.dof, "qacc_warmstart": mp.dof,
              "actuator_force": mp.actuator, "sensordata": mp.sensordata,
              "xpos": mp.body, "xquat": mp.body, "xmat": mp.body, "xipos": mp.body,
              "ximat": mp.body, "geom_xpos": mp.geom, "geom_xmat": mp.geom,
              "site_xpos": mp.site, "site_xmat": mp.site}
        out = []
        for name, (cell_ids, twin_ids) in by.items():
            runs: list[tuple[tuple[int, int], tuple[int, int]]] = []
            for c, t in zip(cell_ids.tolist(), twin_ids.tolist()):
                if runs and runs[-1][0][1] == c and runs[-1][1][1] == t:
                    runs[-1] = ((runs[-1][0][0], c + 1), (runs[-1][1][0], t + 1))
                else:
                    runs.append(((c, c + 1), (t, t + 1)))
            out.append((name, runs))
        return out

    def differences(self, td: mujoco.MjData, d: mujoco.MjData) -> dict[str, float]:
        """Max |twin - cell| of the robot joints' qpos and qvel and the held parts' qpos."""
        mp = self.maps
        cq, tq = mp.qpos
        cv, tv = mp.dof
        part = self._part_q
        dq = np.abs(td.qpos[tq] - d.qpos[cq])
        dv = np.abs(td.qvel[tv] - d.qvel[cv])
        return {"robot_qpos": float(dq[~part].max(initial=0.0)),
                "robot_qvel": float(dv[~self._part_v].max(initial=0.0)),
                "part_qpos": float(dq[part].max(initial=0.0)),
                "part_qvel": float(dv[self._part_v].max(initial=0.0))}

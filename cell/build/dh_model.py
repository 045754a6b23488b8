"""MuJoCo model of a robot configuration built from its DH table (models/<kind>/dh.toml).

The chain follows the table as models/arm6 does: body `link<i>` carries `joint<i>` (a hinge, or a
slide for a prismatic joint) about its local z at its origin, and body link(i+1) sits in link(i) at
A_i(0) = Rz(offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), so qpos[i] is the DH variable q_i and the
`flange` site (in link6 at A_6(0)) is frame 6. The root body `<kind>` is the mounting frame; link1
sits in it at mount_T_frame0. Each link's mass, centre of mass and principal inertia are given in
its DH frame i and placed in the body frame through A_i(0). Position servos `act<i>` with the
table's gains, the rated torque (force) as forcerange and the joint's actuatorfrcrange, gravity
compensation through the joints; sensors `joint<i>_pos|_vel|_torque`; keyframe `home`.
The drawn and collision shapes of each configuration are in cell.build.dh_shapes.

`python -m cell.build.dh_model` writes models/<kind>/<kind>.xml from the builder (the file the
scenes include; tests/test_configurations_models.py checks that the file and the builder agree).
"""

from __future__ import annotations

import sys
from pathlib import Path

import mujoco
import numpy as np

from cell.build.dh_shapes import RGBA, add_shapes
from cell.build.frames import mat_to_quat
from cell.kinematics.robot_kinds import CONFIGURATIONS, load_table
from cell.paths import MODELS_DIR
from cell.kinematics.robot_table import RobotTable

TIMESTEP_S = 0.002        # as models/arm6 and the cell
SITE_GROUP = 4


def _a0(link) -> np.ndarray:
    """A_i at q_i = 0 (the constant placement of the next body)."""
    return link.transform(0.0)


def build_robot_spec(table: RobotTable) -> mujoco.MjSpec:
    """The robot alone as an MjSpec: root body `<kind>`, bodies link1..link<n>, sites, servos."""
    spec = mujoco.MjSpec()
    spec.modelname = table.kind
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.option.timestep = TIMESTEP_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    main = spec.add_default(table.kind, spec.default)
    main.joint.actgravcomp = True
    main.site.group = SITE_GROUP
    visual = spec.add_default("visual", main)
    visual.geom.group, visual.geom.contype, visual.geom.conaffinity = 2, 0, 0
    visual.geom.density = 0.0
    collision = spec.add_default("collision", main)
    collision.geom.group = 3
    collision.geom.density = 0.0
    collision.geom.rgba = [0.5, 0.5, 0.9, 0.4]
    for name, rgba in RGBA.items():
        spec.add_material(name=f"{table.kind}_{name}", rgba=list(rgba))

    root = spec.worldbody.add_body(name=table.kind)
    root.childclass = table.kind
    parent, place = root, np.array(table.mount_T_frame0)
    bodies = [root]
    for i, (link, inert, servo) in enumerate(zip(table.links, table.inertias, table.servos), 1):
        body = parent.add_body(name=f"link{i}", pos=place[:3, 3].tolist(),
                               quat=mat_to_quat(place[:3, :3]).tolist(), gravcomp=1.0)
        A = _a0(link)
        body.explicitinertial = True
        body.mass = inert.mass
        body.ipos = (A[:3, :3] @ np.array(inert.com) + A[:3, 3]).tolist()
        body.iquat = mat_to_quat(A[:3, :3]).tolist()
        body.inertia = list(inert.inertia)
        lo, hi = (float(v) for v in table.qlim[i - 1])
        limit = float(table.torque[i - 1])
        body.add_joint(name=f"joint{i}", axis=[0.0, 0.0, 1.0],
                       type=mujoco.mjtJoint.mjJNT_SLIDE if link.prismatic else mujoco.mjtJoint.mjJNT_HINGE,
                       range=[lo, hi], armature=servo.armature, damping=servo.damping,
                       actfrcrange=[-limit, limit], actgravcomp=True)
        act = spec.add_actuator(name=f"act{i}", target=f"joint{i}", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=servo.kp, kv=servo.kv)
        act.ctrlrange, act.forcerange = [lo, hi], [-limit, limit]
        bodies.append(body)
        parent, place = body, A
    parent.add_site(name="flange", pos=place[:3, 3].tolist(), quat=mat_to_quat(place[:3, :3]).tolist(),
                    size=[0.01, 0.01, 0.01], rgba=[1.0, 0.2, 0.2, 1.0])
    parent.add_site(name="tcp", pos=place[:3, 3].tolist(), quat=mat_to_quat(place[:3, :3]).tolist(),
                    size=[0.01, 0.01, 0.01], rgba=[0.2, 1.0, 0.2, 1.0])
    for pair in add_shapes(table, bodies, visual, collision):
        spec.add_exclude(bodyname1=pair[0], bodyname2=pair[1])
    for i in range(1, table.n + 1):
        for what, kind in (("pos", mujoco.mjtSensor.mjSENS_JOINTPOS),
                           ("vel", mujoco.mjtSensor.mjSENS_JOINTVEL),
                           ("torque", mujoco.mjtSensor.mjSENS_JOINTACTFRC)):
            sensor = spec.add_sensor(name=f"joint{i}_{what}", type=kind)
            sensor.objtype, sensor.objname = mujoco.mjtObj.mjOBJ_JOINT, f"joint{i}"
    home = [float(v) for v in table.home]
    spec.add_key(name="home", qpos=home, ctrl=home)
    return spec


def robot_spec(kind: str) -> mujoco.MjSpec:
    """The MjSpec of models/<kind> built from its dh.toml."""
    return build_robot_spec(load_table(kind))


def write_model_file(kind: str) -> Path:
    """Write models/<kind>/<kind>.xml from the builder; returns the path."""
    path = MODELS_DIR / kind / f"{kind}.xml"
    header = (f"<!-- {kind}: written by `python -m cell.build.dh_model` from dh.toml (the one "
              "source of its numbers; do not edit by hand). See README.md. -->\n")
    path.write_text(header + robot_spec(kind).to_xml())
    return path


if __name__ == "__main__":
    for name in sys.argv[1:] or CONFIGURATIONS:
        print(write_model_file(name))

"""The holding limit of a grasp weld: what a gripper can hold, and what MuJoCo makes it carry.

The rating comes from the gripper's model file, nowhere else:
- friction grip (parallel fingers): capacity F_hold = mu n_f F_pad, with mu the pads' geom
  friction, F_pad the finger servo's force limit (`forcerange`) and n_f the number of pads
  (Groover, Industrial Robotics: the friction grip must carry m (g + a) = mu n_f F);
- vacuum cup: capacity F_hold = dp(t) A, with A = pi r^2 of the cup geom and the vacuum built up
  since the cup sealed, dp(t) = dp_full (1 - exp(-t / tau)); dp_full, tau and the vacuum switch's
  set point are the model's custom numerics `vacuum_full_pa`, `vacuum_tau_s`,
  `vacuum_switch_fraction` (models/gripper_vacuum/README.md quotes them).

The load is MuJoCo's own: the constraint forces (`efc_force`) of the weld's rows and of the
contacts between the gripper's pad (or cup) geoms and the part, mapped onto the part's free joint
by MuJoCo's constraint Jacobian, plus the cup's adhesion force on the part (`qfrc_actuator`): the
world force F the gripper exerts on the part. While nothing but the gripper touches the part (in
transfer) that is MuJoCo's `qfrc_constraint = J^T efc_force` on the part's free joint, read as it
is; otherwise the weld's rows (`efc_type` equality, `efc_id` the weld) and the pad contacts' rows
are picked out and mapped by `mj_mulJacTVec`. What of it the grip must
hold by friction or suction:
- fingers: the component in the pads' plane, |F - (F.y) y| (y: the finger travel, tcp y);
  along y the coupled fingers hold the part by form;
- cup: S / mu + (F.n)_pull with n the cup axis (tcp z, out of the face), S the shear: the lip's
  normal force dp A - pull must carry the shear by friction (a push into the part, placing it, is
  carried by the lip).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from cell.build.cellmap import ToolMap
from cell.errors import ModelError

VACUUM_KEYS = ("vacuum_full_pa", "vacuum_tau_s", "vacuum_switch_fraction")
_EQUALITY = int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
_CONTACT_MIN = int(mujoco.mjtConstraint.mjCNSTR_CONTACT_FRICTIONLESS)   # contact types follow it


@dataclass(frozen=True)
class GripRating:
    """A gripper's holding capacity, from its model (see the module docstring)."""

    vacuum: bool
    friction: float              # pad or cup lip friction coefficient
    pad_force_n: float           # per finger: the servo's force limit (0 for a cup)
    n_pads: int                  # fingers (pads) pressing the part; 1 for a cup
    full_vacuum_pa: float = 0.0  # working vacuum dp_full of the ejector, Pa
    cup_area_m2: float = 0.0     # cup face area A, m^2
    tau_s: float = 0.0           # vacuum build-up time constant, s
    switch_fraction: float = 0.0   # vacuum switch set point, fraction of dp_full

    @classmethod
    def of(cls, m: mujoco.MjModel, tool: ToolMap) -> GripRating:
        """The rating of gripper `tool` in compiled model `m`."""
        pads = [g for g in sorted(tool.pad_geoms) if m.geom_contype[g] or m.geom_conaffinity[g]]
        if not pads:
            raise ModelError(f"gripper {tool.name}: no colliding geom on its pad or cup bodies")
        friction = float(min(m.geom_friction[g, 0] for g in pads))
        if not tool.vacuum:
            if not m.actuator_forcelimited[tool.actuator]:
                raise ModelError(f"gripper {tool.name}: actuator {m.actuator(tool.actuator).name!r}"
                                 " has no forcerange (the pad force a friction grip holds by)")
            return cls(False, friction, float(m.actuator_forcerange[tool.actuator, 1]),
                       len(tool.sensor_adr))
        prefix = m.actuator(tool.actuator).name.rsplit("/", 1)[0] + "/"
        values = []
        for key in VACUUM_KEYS:
            try:
                values.append(float(m.numeric(prefix + key).data[0]))
            except KeyError:
                raise ModelError(f"gripper {tool.name}: custom numeric {prefix + key!r} missing "
                                 "(models/gripper_vacuum/gripper_vacuum.xml <custom>)") from None
        cups = [g for g in pads if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER]
        if not cups:
            raise ModelError(f"gripper {tool.name}: no cylinder cup geom to take the area from")
        area = math.pi * float(m.geom_size[cups[0], 0]) ** 2
        full, tau, fraction = values
        return cls(True, friction, 0.0, 1, full, area, tau, fraction)

    def vacuum_pa(self, sealed_s: float) -> float:
        """dp(t) = dp_full (1 - exp(-t / tau)), `sealed_s` after the cup sealed, Pa."""
        return self.full_vacuum_pa * -math.expm1(-max(sealed_s, 0.0) / self.tau_s)

    def switch_s(self) -> float:
        """Time from the seal to the vacuum switch's set point: -tau ln(1 - fraction), s."""
        return -self.tau_s * math.log1p(-self.switch_fraction)

    def capacity_n(self, vacuum_pa: float = 0.0) -> float:
        """Holding force: mu n_f F_pad (fingers) or dp A at vacuum `vacuum_pa` (cup), N."""
        if self.vacuum:
            return vacuum_pa * self.cup_area_m2
        return self.friction * self.n_pads * self.pad_force_n

    def load_n(self, force_w: np.ndarray, tcp_xmat: np.ndarray) -> float:
        """What of the gripper's force on the part (world, N) friction or suction must hold,
        to be compared with `capacity_n` (module docstring); `tcp_xmat` the tcp's 3x3 frame
        (row-major, as MuJoCo's `site_xmat`)."""
        fx, fy, fz = force_w.tolist()
        r = tcp_xmat.tolist()
        k = 2 if self.vacuum else 1          # the cup axis (tcp z) or the finger travel (tcp y)
        along = fx * r[k] + fy * r[3 + k] + fz * r[6 + k]
        shear = math.sqrt(max(fx * fx + fy * fy + fz * fz - along * along, 0.0))
        if self.vacuum:
            return shear / self.friction - along   # along < 0: the cup pulls the part
        return shear


def grip_force_w(m: mujoco.MjModel, d: mujoco.MjData, weld_eq: int, part_dof: int,
                 part_geom: int, pad_mask: np.ndarray) -> np.ndarray:
    """The world force (N) the gripper exerts on the part: MuJoCo's constraint forces of the
    weld `weld_eq` and of the contacts between pad geoms (`pad_mask[geom]`) and `part_geom`,
    through the constraint Jacobian onto the part's free joint (first dof `part_dof`), plus the
    actuator force on it (a cup's adhesion)."""
    ncon = d.ncon
    if ncon:
        for a, b in d.contact.geom[:ncon].tolist():
            if (a == part_geom and not pad_mask[b]) or (b == part_geom and not pad_mask[a]):
                return grip_rows_force_w(m, d, weld_eq, part_dof, part_geom, pad_mask)
    lin = slice(part_dof, part_dof + 3)
    return d.qfrc_constraint[lin] + d.qfrc_actuator[lin]


def grip_rows_force_w(m: mujoco.MjModel, d: mujoco.MjData, weld_eq: int, part_dof: int,
                      part_geom: int, pad_mask: np.ndarray) -> np.ndarray:
    """`grip_force_w` from the gripper's own constraint rows, whatever else touches the part."""
    n = d.nefc
    force = d.qfrc_actuator[part_dof:part_dof + 3].copy()
    if n == 0:
        return force
    kind, ids = d.efc_type[:n], d.efc_id[:n]
    rows = (kind == _EQUALITY) & (ids == weld_eq)
    ncon = d.ncon
    if ncon:
        g = d.contact.geom[:ncon]
        mine = (pad_mask[g[:, 0]] & (g[:, 1] == part_geom)) | (pad_mask[g[:, 1]]
                                                              & (g[:, 0] == part_geom))
        if mine.any():
            contact = kind >= _CONTACT_MIN
            rows |= contact & mine[np.where(contact, ids, 0)]
    if not rows.any():
        return force
    vec = np.where(rows, d.efc_force[:n], 0.0)
    gen = np.zeros(m.nv)
    mujoco.mj_mulJacTVec(m, d, gen, vec)
    return force + gen[part_dof:part_dof + 3]

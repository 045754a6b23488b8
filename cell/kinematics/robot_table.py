"""A robot configuration read from its one DH table, models/<kind>/dh.toml (revolute and prismatic).

Used for the polar, cylindrical and cartesian configurations (arm6 keeps its own loader,
cell.kinematics.arm6). One [[link]] table per joint, standard DH (A_i = Rz(theta_i + offset_i)
Tz(d_i) Tx(a_i) Rx(alpha_i)); a revolute joint gives its limits in degrees (`qlim_deg`,
`vmax_deg_s`, `amax_deg_s2`, `torque_nm`, `home_deg`), a prismatic one (`type = "prismatic"`, the
variable added to d) in metres (`qlim_m`, `vmax_m_s`, `amax_m_s2`, `force_n`, `home_m`). Each link
also gives its mass, centre of mass in its own DH frame i, principal inertia about it, the servo
gains and a radius for its drawn and collision shapes; the DHLinks carry the mass, centre of mass
and inertia (m, r, I) for the dynamics. `[mount]` places DH frame 0 in the
robot's mounting frame (the root body of its MuJoCo model). Everything in SI units after loading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cell.errors import ModelError
from cell.kinematics.table_file import read_table, readonly
from cell.kinematics.dh import DHLink
from cell.kinematics.transforms import rotx, roty, rotz

_DEG = math.pi / 180.0
_COMMON = ("d", "a", "alpha_deg", "offset_deg", "mass_kg", "com_m", "inertia_kgm2", "kp", "kv",
           "armature", "damping", "radius_m")
_REVOLUTE = _COMMON + ("qlim_deg", "vmax_deg_s", "amax_deg_s2", "torque_nm", "home_deg")
_PRISMATIC = _COMMON + ("type", "qlim_m", "vmax_m_s", "amax_m_s2", "force_n", "home_m")
_TOP = ("name", "kind", "link", "mount")



@dataclass(frozen=True)
class LinkInertia:
    """Mass (kg), centre of mass in DH frame i (m) and principal inertia about it (kg m^2)."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float]


@dataclass(frozen=True)
class ServoGains:
    """Position servo of one joint: kp (N m/rad or N/m), kv, armature, viscous damping."""

    kp: float
    kv: float
    armature: float
    damping: float


@dataclass(frozen=True)
class RobotTable:
    """One configuration as declared in its dh.toml, in SI units (rad or m per joint)."""

    name: str
    kind: str
    links: tuple[DHLink, ...]
    qlim: NDArray[np.float64]     # (n, 2) rad or m
    vmax: NDArray[np.float64]     # (n,) rad/s or m/s
    amax: NDArray[np.float64]     # (n,) rad/s^2 or m/s^2
    torque: NDArray[np.float64]   # (n,) rated torque N m (revolute) or force N (prismatic)
    home: NDArray[np.float64]     # (n,) the `home` keyframe
    inertias: tuple[LinkInertia, ...]
    servos: tuple[ServoGains, ...]
    radii: tuple[float, ...]      # m, drawn and collision shape of each link
    mount_T_frame0: NDArray[np.float64]
    source: Path

    @property
    def n(self) -> int:
        return len(self.links)

    @property
    def prismatic(self) -> tuple[bool, ...]:
        return tuple(lk.prismatic for lk in self.links)


def _number(value: Any, where: str, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ModelError(f"{where}: expected a finite number, got {value!r}")
    if positive and value <= 0.0:
        raise ModelError(f"{where}: expected a positive number, got {value!r}")
    return float(value)


def _vector(value: Any, where: str, length: int) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != length:
        raise ModelError(f"{where}: expected a list of {length} numbers, got {value!r}")
    return tuple(_number(v, where) for v in value)


def _link(table: Any, where: str) -> tuple[DHLink, dict[str, Any]]:
    """The DHLink of one [[link]] table and its other values in SI units."""
    if not isinstance(table, dict):
        raise ModelError(f"{where}: expected a table")
    kind = table.get("type", "revolute")
    if kind not in ("revolute", "prismatic"):
        raise ModelError(f"{where}.type: expected 'revolute' or 'prismatic', got {kind!r}")
    prismatic = kind == "prismatic"
    keys = _PRISMATIC if prismatic else _REVOLUTE
    unknown = sorted(set(table) - set(keys) - {"type"})
    missing = [k for k in keys if k not in table and k != "type"]
    if unknown or missing:
        raise ModelError(f"{where}: unknown keys {unknown}, missing keys {missing} for a {kind} "
                         f"joint; expected {list(keys)}")
    u = 1.0 if prismatic else _DEG           # joint unit: m or degrees -> rad
    sfx = ("_m", "_m_s", "_m_s2", "force_n", "home_m") if prismatic else \
          ("_deg", "_deg_s", "_deg_s2", "torque_nm", "home_deg")
    lo, hi = _vector(table[f"qlim{sfx[0]}"], f"{where}.qlim{sfx[0]}", 2)
    if lo >= hi:
        raise ModelError(f"{where}.qlim{sfx[0]}: lower {lo} must be below upper {hi}")
    home = _number(table[sfx[4]], f"{where}.{sfx[4]}") * u
    if not lo * u <= home <= hi * u:
        raise ModelError(f"{where}.{sfx[4]}: expected a value within qlim, got {table[sfx[4]]}")
    inertia = _vector(table["inertia_kgm2"], f"{where}.inertia_kgm2", 3)
    if min(inertia) <= 0.0:
        raise ModelError(f"{where}.inertia_kgm2: expected three positive moments, got {inertia}")
    mass = _number(table["mass_kg"], f"{where}.mass_kg", True)
    com = _vector(table["com_m"], f"{where}.com_m", 3)
    # The link's dynamics in its DH frame i (standard DH), as DHLink takes them.
    link = DHLink(d=_number(table["d"], f"{where}.d"), a=_number(table["a"], f"{where}.a"),
                  alpha=_number(table["alpha_deg"], f"{where}.alpha_deg") * _DEG,
                  offset=_number(table["offset_deg"], f"{where}.offset_deg") * _DEG,
                  prismatic=prismatic, m=mass, r=com, I=np.diag(inertia))
    values = {
        "qlim": (lo * u, hi * u),
        "vmax": _number(table[f"vmax{sfx[1]}"], f"{where}.vmax{sfx[1]}", True) * u,
        "amax": _number(table[f"amax{sfx[2]}"], f"{where}.amax{sfx[2]}", True) * u,
        "torque": _number(table[sfx[3]], f"{where}.{sfx[3]}", True),
        "home": home,
        "inertia": LinkInertia(mass, com, inertia),
        "servo": ServoGains(*(_number(table[k], f"{where}.{k}", k in ("kp", "kv"))
                              for k in ("kp", "kv", "armature", "damping"))),
        "radius": _number(table["radius_m"], f"{where}.radius_m", True),
    }
    return link, values


def _mount(table: Any, where: str) -> NDArray[np.float64]:
    """mount_T_frame0 from `[mount] xyz_m, rpy_deg` (R = Rz(yaw) Ry(pitch) Rx(roll)); identity if absent."""
    T = np.eye(4)
    if table is None:
        return T
    if not isinstance(table, dict) or set(table) - {"xyz_m", "rpy_deg"}:
        raise ModelError(f"{where}: expected a table with keys xyz_m, rpy_deg")
    roll, pitch, yaw = (v * _DEG for v in _vector(table.get("rpy_deg", [0, 0, 0]), f"{where}.rpy_deg", 3))
    T = rotz(yaw) @ roty(pitch) @ rotx(roll)
    T[:3, 3] = _vector(table.get("xyz_m", [0, 0, 0]), f"{where}.xyz_m", 3)
    return T


@lru_cache(maxsize=16)
def load_robot_table(path: Path | str) -> RobotTable:
    """Read and check a configuration's dh.toml; ModelError names the file and the key."""
    path = Path(path)
    data = read_table(path, "DH table")
    unknown = sorted(set(data) - set(_TOP))
    if unknown:
        raise ModelError(f"{path}: unknown keys {unknown}; expected {list(_TOP)}")
    for key in ("name", "kind"):
        if not isinstance(data.get(key), str):
            raise ModelError(f"{path}: {key}: expected a string, got {data.get(key)!r}")
    tables = data.get("link")
    if not isinstance(tables, list) or not tables:
        raise ModelError(f"{path}: link: expected [[link]] tables, one per joint")
    parsed = [_link(t, f"{path}: link[{i}]") for i, t in enumerate(tables)]
    links = tuple(lk for lk, _ in parsed)
    rows = [v for _, v in parsed]
    return RobotTable(
        name=data["name"], kind=data["kind"], links=links,
        qlim=readonly([r["qlim"] for r in rows]), vmax=readonly([r["vmax"] for r in rows]),
        amax=readonly([r["amax"] for r in rows]), torque=readonly([r["torque"] for r in rows]),
        home=readonly([r["home"] for r in rows]),
        inertias=tuple(r["inertia"] for r in rows), servos=tuple(r["servo"] for r in rows),
        radii=tuple(r["radius"] for r in rows),
        mount_T_frame0=readonly(_mount(data.get("mount"), f"{path}: mount")), source=path)

"""Entity paths of a workcell recording: one function per branch of the tree.

Every name that comes from a model or a scenario becomes exactly one path part: a `/` inside a
MuJoCo name (attach prefixes such as `cv1/belt`) is escaped with Rerun's own escaping, so a body is
never nested under another body by accident and its world-frame transform is never composed twice.

```
/                                       view coordinates (right-handed, z up, as MuJoCo)
/world/<body>                           Transform3D of the body in the world frame
/world/<body>/<geom>                    static shape + the geom's pose in its body frame
/world/work_volume/<robot>              Points3D: the robot's work envelope (world frame, static)
/robot/<robot>/joint/{q,qd,tau}/<i>     Scalars per joint i (rad, rad/s, N m)
/robot/<robot>/tcp/path                 Points3D: the TCP position per frame (m)
/robot/<robot>/tcp/speed                Scalars: measured TCP speed (m/s)
/robot/<robot>/tcp/speed_limit          Scalars: active TCP speed limit (m/s)
/signals/<device>/<name>                Scalars (bool, int, float) or TextLog (str), step series
/state/<controller>                     TextLog (state name) + Scalars (state index)
/events                                 TextLog with levels
/cycles                                 Scalars (cycle time, s) + TextLog per completed cycle
```
One timeline, `sim_time`: the simulation clock as a duration.
"""

from __future__ import annotations

import mujoco
import rerun as rr

TIMELINE = "sim_time"
WORLD = "/world"
ROBOT = "/robot"
SIGNALS = "/signals"
STATE = "/state"
EVENTS = "/events"
CYCLES = "/cycles"

# Device part of a signal without a `<device>.` prefix (cell-level signals such as `cycle_start`).
CELL_DEVICE = "cell"

JOINT_QUANTITIES = ("q", "qd", "tau")


def part(name: str) -> str:
    """One entity path part for an arbitrary name (escapes `/`, spaces and the like)."""
    return rr.escape_entity_path_part(name)


def body_name(model: mujoco.MjModel, body_id: int) -> str:
    """The body's MuJoCo name, or `body_<id>` for an unnamed body."""
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body_id)
    return name if name else f"body_{body_id}"


def geom_name(model: mujoco.MjModel, geom_id: int) -> str:
    """The geom's name without its body's attach prefix, or `geom_<id>` for an unnamed geom.

    A geom `cv1/belt` on body `cv1/conveyor` is shown as `belt` under the body `cv1/conveyor`.
    """
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom_id)
    if not name:
        return f"geom_{geom_id}"
    owner = body_name(model, int(model.geom_bodyid[geom_id]))
    prefix = owner[: owner.rfind("/") + 1]
    if prefix and name.startswith(prefix) and len(name) > len(prefix):
        return name[len(prefix):]
    return name


def body_entity(model: mujoco.MjModel, body_id: int) -> str:
    """`/world/<body>`: the entity whose transform is the body's pose in the world frame."""
    return f"{WORLD}/{part(body_name(model, body_id))}"


def geom_entity(model: mujoco.MjModel, geom_id: int) -> str:
    """`/world/<body>/<geom>`: the geom's static shape, moved by its body's transform."""
    return f"{body_entity(model, int(model.geom_bodyid[geom_id]))}/{part(geom_name(model, geom_id))}"


def work_volume_entity(robot: str) -> str:
    """`/world/work_volume/<robot>`: the robot's work envelope as points in the world frame."""
    return f"{WORLD}/work_volume/{part(robot)}"


def joint_entity(robot: str, quantity: str, index: int) -> str:
    """`/robot/<robot>/joint/<quantity>/<index>` with quantity in q, qd, tau."""
    return f"{ROBOT}/{part(robot)}/joint/{quantity}/{index}"


def tcp_entity(robot: str, what: str) -> str:
    """`/robot/<robot>/tcp/<what>` with what in path, speed, speed_limit."""
    return f"{ROBOT}/{part(robot)}/tcp/{what}"


def split_signal(name: str) -> tuple[str, str]:
    """(device, rest) of a signal name: `mc1.door_open` -> (`mc1`, `door_open`)."""
    device, dot, rest = name.partition(".")
    if not dot or not device or not rest:
        return CELL_DEVICE, name
    return device, rest


def signal_entity(name: str) -> str:
    """`/signals/<device>/<name>`: `r1.gA.close` -> `/signals/r1/gA.close`."""
    device, rest = split_signal(name)
    return f"{SIGNALS}/{part(device)}/{part(rest)}"


def state_entity(controller: str) -> str:
    """`/state/<controller>`."""
    return f"{STATE}/{part(controller)}"

"""Safety device models built in code with MjSpec: light curtain, floor mat, fence, operator.

Each builder returns a standalone `mujoco.MjSpec` whose worldbody holds one root body named after
the device kind, with the `visual` / `collision` default classes of the device model conventions
(models/*/README.md), so the lead attaches it with a prefix like any models/<device>/<device>.xml.
`attach_device` does that attachment onto a body or frame of a parent spec.
"""

from __future__ import annotations

import mujoco

from cell.errors import ModelError

# Device model conventions (models/*/README.md): visual geoms group 2 without contacts and
# without mass, collision geoms group 3.
VISUAL_GROUP = 2
COLLISION_GROUP = 3


def new_device_spec(model_name: str) -> mujoco.MjSpec:
    """An empty MjSpec named `model_name` with the `visual` and `collision` geom classes."""
    spec = mujoco.MjSpec()
    spec.modelname = model_name
    spec.compiler.degree = False  # angles in radians, as every MJCF file of models/ says
    visual = spec.add_default("visual", spec.default)
    visual.geom.group = VISUAL_GROUP
    visual.geom.contype = 0
    visual.geom.conaffinity = 0
    visual.geom.density = 0.0  # visual geoms add no mass; the collision geom carries it
    collision = spec.add_default("collision", spec.default)
    collision.geom.group = COLLISION_GROUP
    return spec


def attach_device(
    parent: mujoco.MjSpec,
    child: mujoco.MjSpec,
    prefix: str,
    body: mujoco.MjsBody | mujoco.MjsFrame | None = None,
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0),
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0),
) -> mujoco.MjsFrame:
    """Attach `child` into `parent` at `pos`/`quat` in `body` (a body or frame; default the world).

    Every name of the child (bodies, joints, sites, sensors, actuators, classes) gets `prefix`.
    Returns the frame that holds the attached root body.
    """
    if not prefix:
        raise ModelError("attach_device needs a non-empty prefix, e.g. 'lc1/'")
    holder = parent.worldbody if body is None else body
    frame = holder.add_frame(pos=list(pos), quat=list(quat))
    parent.attach(child, prefix=prefix, frame=frame)
    return frame

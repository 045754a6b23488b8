"""Tracking belt: the continuous transfer of an in-line cell (a belt that never stops), built in code.

Root body `tracking_belt` (fixed, origin on the floor at belt coordinate 0, x along the travel):
the belt, a static box whose top is at `height_m` from x = -BELT_OVERRUN_M to `length_m` +
BELT_OVERRUN_M, compiled with its surface velocity `speed_mps` along +x (MuJoCo drives contacts
with a geom's surface velocity only when compiled nonzero); guide rails along both edges; the frame
(side members, legs); the sync sensor at x = `sync_m`: an emitter and a reflector either side of
the belt (static geoms, which the eye's ray does not see) and the site `sync_eye` on the belt's
centre line at the belt surface. Sites `load` and `unload` mark the two ends of the travel.
"""

from __future__ import annotations

import mujoco

from cell.devices import new_device_spec

__all__ = ["BELT_OVERRUN_M", "build_tracking_belt"]

# The belt runs this far beyond the load and unload positions (drums and their covers), m (chosen).
BELT_OVERRUN_M = 0.3
BELT_HALF_THICK_M = 0.01
# Belt friction: a rubber-topped transport belt (mu ~0.8 on steel, belt makers' tables); priority
# 1 makes the belt's friction win in belt contacts (as models/conveyor).
BELT_FRICTION = (0.8, 0.005, 0.0001)
# Guide rails: 10 mm wide, 30 mm high, this far beside the part's long edges (chosen).
GUIDE_GAP_M = 0.02
GUIDE_HALF_WIDTH_M = 0.005
GUIDE_HALF_HEIGHT_M = 0.015
# Frame: side members 20 mm x 80 mm under the belt edges, 40 mm legs about every 1.5 m.
LEG_SPACING_M = 1.5
BELT_RGBA = (0.12, 0.12, 0.12, 1.0)
FRAME_RGBA = (0.35, 0.45, 0.55, 1.0)
GUIDE_RGBA = (0.9, 0.9, 0.9, 1.0)
EYE_RGBA = (0.1, 0.1, 0.8, 1.0)
REFLECTOR_RGBA = (0.8, 0.1, 0.1, 1.0)


def belt_half_width_m(part_width_m: float) -> float:
    """Half the belt's width: the part, the guides' gap and the guides themselves."""
    return part_width_m / 2 + GUIDE_GAP_M + 2 * GUIDE_HALF_WIDTH_M


def build_tracking_belt(length_m: float = 2.4, height_m: float = 0.5, part_width_m: float = 0.16,
                        speed_mps: float = 0.06, sync_m: float = 0.3) -> mujoco.MjSpec:
    """The belt from load (x = 0) to unload (x = `length_m`) with its top at `height_m`, wide
    enough for parts `part_width_m` wide, running at `speed_mps`, its sync eye at `sync_m`
    (defaults: scenarios/in_line_continuous.toml's)."""
    spec = new_device_spec("tracking_belt")
    collision, visual = spec.find_default("collision"), spec.find_default("visual")
    box = mujoco.mjtGeom.mjGEOM_BOX
    half_w = belt_half_width_m(part_width_m)
    x0, x1 = -BELT_OVERRUN_M, length_m + BELT_OVERRUN_M
    cx, half_l = (x0 + x1) / 2, (x1 - x0) / 2
    root = spec.worldbody.add_body(name="tracking_belt")
    belt = dict(pos=[cx, 0.0, height_m - BELT_HALF_THICK_M], size=[half_l, half_w, BELT_HALF_THICK_M])
    g = root.add_geom(default=collision, name="belt", type=box, priority=1,
                      friction=list(BELT_FRICTION), **belt)
    g.surfacevel = [speed_mps, 0.0, 0.0, 0.0, 0.0, 0.0]
    root.add_geom(default=visual, type=box, rgba=list(BELT_RGBA), **belt)
    guide_y = part_width_m / 2 + GUIDE_GAP_M + GUIDE_HALF_WIDTH_M
    for side, y in (("l", guide_y), ("r", -guide_y)):
        guide = dict(pos=[cx, y, height_m + GUIDE_HALF_HEIGHT_M],
                     size=[half_l, GUIDE_HALF_WIDTH_M, GUIDE_HALF_HEIGHT_M])
        root.add_geom(default=collision, name=f"guide_{side}", type=box, priority=1,
                      friction=[0.15, 0.005, 0.0001], **guide)
        root.add_geom(default=visual, type=box, rgba=list(GUIDE_RGBA), **guide)
        member = dict(pos=[cx, y + (0.01 if y > 0 else -0.01), height_m - 0.06],
                      size=[half_l, 0.01, 0.04])
        root.add_geom(default=collision, name=f"side_{side}", type=box, **member)
        root.add_geom(default=visual, type=box, rgba=list(FRAME_RGBA), **member)
    n_legs = max(2, int(round((x1 - x0) / LEG_SPACING_M)) + 1)
    leg_h = (height_m - 0.10) / 2
    for k in range(n_legs):
        x = x0 + 0.05 + k * (x1 - x0 - 0.10) / (n_legs - 1)
        for y in (half_w - 0.02, -half_w + 0.02):
            leg = dict(pos=[x, y, leg_h], size=[0.02, 0.02, leg_h])
            root.add_geom(default=collision, type=box, **leg)
            root.add_geom(default=visual, type=box, rgba=list(FRAME_RGBA), **leg)
    eye_y = half_w + 0.03
    for name, y, rgba in (("sync_emitter", eye_y, EYE_RGBA), ("sync_reflector", -eye_y,
                                                               REFLECTOR_RGBA)):
        housing = dict(pos=[sync_m, y, height_m + 0.02], size=[0.01, 0.01, 0.03])
        root.add_geom(default=collision, name=name, type=box, **housing)
        root.add_geom(default=visual, type=box, rgba=list(rgba), **housing)
    root.add_site(name="sync_eye", pos=[sync_m, 0.0, height_m], size=[0.005, 0.0, 0.0],
                  rgba=[1.0, 0.0, 0.0, 1.0], group=4)
    root.add_site(name="load", pos=[0.0, 0.0, height_m], size=[0.01, 0.0, 0.0], group=4)
    root.add_site(name="unload", pos=[length_m, 0.0, height_m], size=[0.01, 0.0, 0.0], group=4)
    return spec

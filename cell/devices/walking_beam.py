"""Walking beam transfer: the intermittent (synchronous) transfer of an in-line cell, built in code.

Root body `walking_beam` (fixed, origin at nest 0 on the floor, x along the transfer): two rails
whose tops (at `height_m`) the parts rest on, and at every nest k (x = k * pitch) a pair of
locating stops before and after the part (a stop on each rail at each end, lower than the beam's
lift, clear of the part by `STOP_GAP_M`) with an upward-looking proximity sensor `nest<k>` (a
rangefinder from the rails' top plane: the part's underside within `IN_POSITION_MM` of it means
the part rests on its rests). Child body `beam` between the rails, on the slide joints `lift`
(z, 0 = down, 10 mm below the rests) and `advance` (x, 0 = back, one pitch = forward), driven by
the position servos `lift` and `advance` with sensors `lift_pos`, `advance_pos`. The beam spans
nests 0 .. n-2 when back; raised, it carries every part up off its rests and over the stops,
forward one pitch, and sets it down at the next nest.
"""

from __future__ import annotations

import mujoco

from cell.devices import new_device_spec

__all__ = ["BEAM_DROP_M", "IN_POSITION_MM", "MIN_PART_WIDTH_M", "build_walking_beam"]

# Rails: 30 mm wide steel flats under the part's long edges, 25 mm in from them (chosen).
RAIL_HALF_WIDTH_M = 0.015
RAIL_INSET_M = 0.025
RAIL_HALF_HEIGHT_M = 0.02
# Locating stops: 8 mm high (below the 20 mm default lift), 10 mm thick, 0.5 mm clear of the part.
STOP_HEIGHT_M = 0.008
STOP_HALF_THICK_M = 0.005
STOP_GAP_M = 0.0005
# Beam: 40 mm wide, 20 mm deep, its top this far below the rests when down.
BEAM_HALF_WIDTH_M = 0.02
BEAM_HALF_DEPTH_M = 0.01
BEAM_DROP_M = 0.01
BEAM_MASS_KG = 15.0
# The beam's locating blocks before and after each part it carries, above its top: a part on
# soft contacts creeps on the beam under the index's acceleration (12 mm per index at 1 m/s^2
# seen without them); the blocks hold it within STOP_GAP_M. Below the rests when the beam is down.
BEAM_PIN_HEIGHT_M = 0.005
# Servos: omega = 80 rad/s critically damped on 15 kg plus up to 10 kg of parts:
# kp = m omega^2 = 1.6e5 N/m, kv = 2 m omega = 4000 N s/m (chosen, as the rail's).
BEAM_KP_N_M = 1.6e5
BEAM_KV_NS_M = 4000.0
BEAM_FORCE_N = 5000.0
# Narrowest part the rails carry: both rails, the beam between them and a sensor's gap, m.
MIN_PART_WIDTH_M = 2 * (RAIL_INSET_M + 2 * RAIL_HALF_WIDTH_M + BEAM_HALF_WIDTH_M)
# The proximity sensor sees this far, m (farther, or nothing: -1).
SENSOR_CUTOFF_M = 0.1
# Part in position: its underside within this of the rests' top, mm.
IN_POSITION_MM = 1.0
RAIL_RGBA = (0.35, 0.36, 0.38, 1.0)
BEAM_RGBA = (0.85, 0.55, 0.10, 1.0)
STOP_RGBA = (0.15, 0.15, 0.15, 1.0)


def build_walking_beam(n_nests: int = 5, pitch_m: float = 0.6, height_m: float = 0.5,
                       part_size_m: tuple = (0.2, 0.16, 0.05),
                       lift_m: float = 0.02) -> mujoco.MjSpec:
    """The walking beam for `n_nests` nests at `pitch_m`, rests at `height_m`, for a box part of
    `part_size_m` (x, y, z edges, m), lifting the parts `lift_m` above the rests."""
    spec = new_device_spec("walking_beam")
    collision, visual = spec.find_default("collision"), spec.find_default("visual")
    box = mujoco.mjtGeom.mjGEOM_BOX
    lx, ly = float(part_size_m[0]), float(part_size_m[1])
    length = (n_nests - 1) * pitch_m
    root = spec.worldbody.add_body(name="walking_beam")
    rail_y = ly / 2 - RAIL_INSET_M
    rail_len = length + lx + 4 * STOP_HALF_THICK_M + 0.1
    for side, y in (("l", rail_y), ("r", -rail_y)):
        geom = dict(pos=[length / 2, y, height_m - RAIL_HALF_HEIGHT_M],
                    size=[rail_len / 2, RAIL_HALF_WIDTH_M, RAIL_HALF_HEIGHT_M], rgba=list(RAIL_RGBA))
        root.add_geom(default=collision, name=f"rail_{side}", type=box, **geom)
        root.add_geom(default=visual, type=box, **geom)
        leg_h = (height_m - 2 * RAIL_HALF_HEIGHT_M) / 2
        for x in (0.0, length):
            root.add_geom(default=visual, type=box, pos=[x, y, leg_h],
                          size=[0.02, 0.02, leg_h], rgba=list(RAIL_RGBA))
    for k in range(n_nests):
        x = k * pitch_m
        for end, dx in (("b", -1.0), ("f", 1.0)):
            cx = x + dx * (lx / 2 + STOP_GAP_M + STOP_HALF_THICK_M)
            for side, y in (("l", rail_y), ("r", -rail_y)):
                root.add_geom(default=collision, name=f"stop{k}{end}{side}", type=box,
                              pos=[cx, y, height_m + STOP_HEIGHT_M / 2],
                              size=[STOP_HALF_THICK_M, RAIL_HALF_WIDTH_M, STOP_HEIGHT_M / 2],
                              rgba=list(STOP_RGBA))
        # The proximity sensor looks up from just under the rests' top plane between the rails.
        sensor_y = (BEAM_HALF_WIDTH_M + rail_y - RAIL_HALF_WIDTH_M) / 2   # beam and rail apart
        root.add_site(name=f"nest{k}", pos=[x, sensor_y, height_m - 1e-4],
                      size=[0.01, 0.0, 0.0], rgba=[0.2, 0.8, 0.2, 0.5], group=4)
        eye = spec.add_sensor(name=f"nest{k}", type=mujoco.mjtSensor.mjSENS_RANGEFINDER,
                              objname=f"nest{k}", objtype=mujoco.mjtObj.mjOBJ_SITE,
                              cutoff=SENSOR_CUTOFF_M)
        eye.intprm[0] = 1   # the distance (MJCF's default data="dist")
    beam = root.add_body(name="beam", pos=[0.0, 0.0, height_m - BEAM_DROP_M], gravcomp=1.0)
    beam.add_joint(name="advance", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0],
                   range=[-0.01, pitch_m + 0.01])
    beam.add_joint(name="lift", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0],
                   range=[-0.005, BEAM_DROP_M + lift_m + 0.005])
    span = (n_nests - 2) * pitch_m + lx
    bar = dict(pos=[span / 2 - lx / 2, 0.0, -BEAM_HALF_DEPTH_M],
               size=[span / 2, BEAM_HALF_WIDTH_M, BEAM_HALF_DEPTH_M], rgba=list(BEAM_RGBA))
    beam.add_geom(default=collision, name="beam", type=box, mass=BEAM_MASS_KG, **bar)
    beam.add_geom(default=visual, type=box, **bar)
    for k in range(n_nests - 1):   # the beam's own locating blocks carry each part positively
        for end, dx in (("b", -1.0), ("f", 1.0)):
            cx = k * pitch_m + dx * (lx / 2 + STOP_GAP_M + STOP_HALF_THICK_M)
            beam.add_geom(default=collision, name=f"pin{k}{end}", type=box,
                          pos=[cx, 0.0, BEAM_PIN_HEIGHT_M / 2],
                          size=[STOP_HALF_THICK_M, BEAM_HALF_WIDTH_M, BEAM_PIN_HEIGHT_M / 2],
                          rgba=list(STOP_RGBA))
    for joint, travel in (("advance", pitch_m), ("lift", BEAM_DROP_M + lift_m)):
        spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gaintype=mujoco.mjtGain.mjGAIN_FIXED, gainprm=[BEAM_KP_N_M] + [0] * 9,
                          biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                          biasprm=[0.0, -BEAM_KP_N_M, -BEAM_KV_NS_M] + [0] * 7,
                          ctrlrange=[0.0, travel], ctrllimited=True,
                          forcerange=[-BEAM_FORCE_N, BEAM_FORCE_N], forcelimited=True)
        spec.add_sensor(name=f"{joint}_pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS,
                        objname=joint, objtype=mujoco.mjtObj.mjOBJ_JOINT)
    return spec

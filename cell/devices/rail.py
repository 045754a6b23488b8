"""Floor track (rail) with a carriage: the mobile cell's seventh axis, built in code for a travel.

Root body `rail` (the track beam, fixed on the floor, origin at the track start, x along the
travel); child body `carriage` on the slide joint `track` (0 at the start, range = the travel),
driven by the position servo `track` (ctrl = carriage position, m) with sensors `track_pos` and
`track_vel`; the robot is attached at the carriage's `mount` site (the carriage top, z up, x
along the travel). Sites `start` and `end` mark the travel's ends on the beam.
"""

from __future__ import annotations

import mujoco

from cell.devices import new_device_spec

__all__ = ["build_rail", "RAIL_BRAKE_N", "RAIL_FORCE_N", "RAIL_KP_N_M", "RAIL_KV_NS_M",
           "RAIL_RATED_FORCE_N"]

# Track beam: a floor-mounted steel beam 0.30 m wide, 0.08 m high, running 0.30 m past each end
# of the travel (end stops and cable chain), chosen after the floor tracks sold for 6-10 kg arms.
BEAM_HALF_WIDTH_M = 0.15
BEAM_HEIGHT_M = 0.08
BEAM_OVERRUN_M = 0.30
# Carriage: a 0.50 m x 0.50 m plate carrying the robot, 40 kg (chosen; the arm adds its own 53 kg).
CARRIAGE_HALF_XY_M = 0.25
CARRIAGE_MASS_KG = 40.0
# Track servo: omega = 80 rad/s critically damped on about 95 kg (carriage, arm and gripper):
# kp = m omega^2 = 6e5 N/m, kv = 2 m omega = 1.5e4 N s/m; the drive's force limit 25 kN covers
# the damping force at 1.5 m/s and the carriage's acceleration with margin (chosen, not measured).
RAIL_KP_N_M = 6.0e5
RAIL_KV_NS_M = 1.5e4
RAIL_FORCE_N = 25_000.0
# Rated thrust the payload check allows on the track axis, N (the drive's continuous rating,
# chosen: 95 kg at 10 m/s^2 is 950 N).
RAIL_RATED_FORCE_N = 2_000.0
RAIL_DAMPING_NS_M = 50.0      # guide friction as viscous damping, chosen
# Holding brake of the track axis, applied with the drives' safe torque off (cell.sim.safety_power):
# rated at the drive's continuous thrust, as the arm's brakes are at its joints' torque ratings;
# it stops 95 kg from the 1 m/s of mobile_rail in 1 / (2000 / 95) = 0.05 s, N (chosen).
RAIL_BRAKE_N = RAIL_RATED_FORCE_N
BEAM_RGBA = (0.35, 0.36, 0.38, 1.0)
CARRIAGE_RGBA = (0.20, 0.35, 0.60, 1.0)


def build_rail(length_m: float = 3.0, carriage_height_m: float = 0.45) -> mujoco.MjSpec:
    """The rail device for a travel of `length_m` with the robot's base `carriage_height_m` up."""
    spec = new_device_spec("rail")
    collision, visual = spec.find_default("collision"), spec.find_default("visual")
    box = mujoco.mjtGeom.mjGEOM_BOX
    beam_len = length_m + 2 * BEAM_OVERRUN_M
    rail = spec.worldbody.add_body(name="rail")
    beam = dict(pos=[length_m / 2, 0.0, BEAM_HEIGHT_M / 2],
                size=[beam_len / 2, BEAM_HALF_WIDTH_M, BEAM_HEIGHT_M / 2], rgba=list(BEAM_RGBA))
    rail.add_geom(default=collision, name="beam", type=box, **beam)
    rail.add_geom(default=visual, type=box, **beam)
    rail.add_site(name="start", pos=[0.0, 0.0, BEAM_HEIGHT_M], size=[0.02, 0.0, 0.0],
                  rgba=[0.2, 0.8, 0.2, 1.0], group=4)
    rail.add_site(name="end", pos=[length_m, 0.0, BEAM_HEIGHT_M], size=[0.02, 0.0, 0.0],
                  rgba=[0.8, 0.2, 0.2, 1.0], group=4)
    carriage = rail.add_body(name="carriage")
    carriage.add_joint(name="track", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0],
                       range=[0.0, length_m], damping=RAIL_DAMPING_NS_M)
    half_h = (carriage_height_m - BEAM_HEIGHT_M) / 2
    plate = dict(pos=[0.0, 0.0, BEAM_HEIGHT_M + half_h],
                 size=[CARRIAGE_HALF_XY_M, CARRIAGE_HALF_XY_M, half_h], rgba=list(CARRIAGE_RGBA))
    carriage.add_geom(default=collision, name="carriage", type=box, mass=CARRIAGE_MASS_KG, **plate)
    carriage.add_geom(default=visual, type=box, **plate)
    carriage.add_site(name="mount", pos=[0.0, 0.0, carriage_height_m], size=[0.01, 0.0, 0.0],
                      group=4)
    spec.add_actuator(name="track", target="track", trntype=mujoco.mjtTrn.mjTRN_JOINT,
                      gaintype=mujoco.mjtGain.mjGAIN_FIXED, gainprm=[RAIL_KP_N_M] + [0] * 9,
                      biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                      biasprm=[0.0, -RAIL_KP_N_M, -RAIL_KV_NS_M] + [0] * 7,
                      ctrlrange=[0.0, length_m], ctrllimited=True,
                      forcerange=[-RAIL_FORCE_N, RAIL_FORCE_N], forcelimited=True)
    spec.add_sensor(name="track_pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objname="track",
                    objtype=mujoco.mjtObj.mjOBJ_JOINT)
    spec.add_sensor(name="track_vel", type=mujoco.mjtSensor.mjSENS_JOINTVEL, objname="track",
                    objtype=mujoco.mjtObj.mjOBJ_JOINT)
    return spec

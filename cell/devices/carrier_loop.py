"""Power-and-free carrier loop built in code with MjSpec: twin-strand belts, carriers, stop gates,
lift-and-locate units, transfer elevators, arrival / buffer-full / presence sensors, tag readers.

Root body `carrier_loop` (static, the loop's frame of `cell.devices.carrier_geometry`): the belt
strands `fwd_l`, `fwd_r` (forward lane, driven along +x by their `surfacevel`) and `ret_l`,
`ret_r` (return lane under it, along -x); side guides. Per stop `<s>` (load, stations, end,
return): body `gate_<s>` on the slide joint `gate_<s>` (0 = blade up, the stop closed;
-stroke = open), servo `gate_<s>`, sensors `gate_<s>_pos` and `arrival_<s>` (a proximity beam
looking up at the stop lug). Per station `<st>`: body `lift_<st>` on the slide joint `lift_<st>`
(0 = down, + = up) with its locating pin `pin_<st>`, servo `lift_<st>`, sensors `lift_<st>_pos`
and `full_<st>` (the buffer-full beam upstream), site `reader_<st>` (tag antenna); site
`reader_load` (the tag writer). Transfer units `unit_end` (down elevator) and `unit_start` (up
elevator): slide joint along z (0 = at the forward lane's level), servo, `unit_<u>_pos`,
strands `unit_<u>_l` / `_r` (their own surface velocity) and presence beams `unit_<u>_home`
(carrier against the end wall) and `unit_<u>_edge` (a carrier over the hand-over edge).
Presence beams `entry` (forward lane after the up elevator) and `landing` (return lane after the
down elevator). Carriers `carrier<k>` (free joints) with sites `tag<k>` (the tag, plate bottom
centre) and `part<k>` (the part's frame: the part box's centre) and the part's visual box `part<k>`.
Sources of the numbers: the constants of `cell.devices.carrier_geometry` and below.
"""

from __future__ import annotations

import mujoco

from cell.devices import new_device_spec
from cell.devices import carrier_geometry as G
from cell.devices.carrier_geometry import LoopGeometry

__all__ = ["build_carrier_loop", "build_default_carrier_loop", "DEFAULT_GEOMETRY", "GATE_STROKE_M",
           "LIFT_STROKE_M"]

GATE_STROKE_M = G.GATE_DOWN_TOP_BELOW_M - G.GATE_UP_TOP_BELOW_M
LIFT_STROKE_M = G.LIFT_DOWN_TOP_BELOW_M + G.LIFT_CLEAR_M
# Servos (position actuators, gravity compensated bodies), chosen for a critically damped
# response much faster than the motion ramps the block commands: omega = sqrt(kp / m).
GATE_MASS_KG, GATE_KP_N_M, GATE_KV_NS_M, GATE_FORCE_N = 0.3, 20_000.0, 160.0, 300.0
LIFT_MASS_KG, LIFT_KP_N_M, LIFT_KV_NS_M, LIFT_FORCE_N = 1.0, 150_000.0, 1_550.0, 1_500.0
UNIT_MASS_KG, UNIT_KP_N_M, UNIT_KV_NS_M, UNIT_FORCE_N = 4.0, 60_000.0, 1_300.0, 1_500.0
# Friction: acetal belt strands on the steel carrier 0.3 (belt makers' tables), UHMW-PE guides
# and the hardened blade 0.15 (as models/conveyor).
STRAND_FRICTION = 0.3
GUIDE_FRICTION = 0.15
STRAND_RGBA = (0.15, 0.15, 0.15, 1.0)
FRAME_RGBA = (0.35, 0.45, 0.55, 1.0)
GATE_RGBA = (0.85, 0.55, 0.10, 1.0)
LIFT_RGBA = (0.30, 0.60, 0.30, 1.0)
CARRIER_RGBA = (0.55, 0.55, 0.60, 1.0)
PART_RGBA = (0.80, 0.30, 0.20, 1.0)
PART_SIZE_M = (0.12, 0.10, 0.04)     # default part box, resized per part type by the block

# A rangefinder's data spec (intprm[0]): 1 = the distance only, as MJCF's default.
RANGEFINDER_DISTANCE = [1, 0, 0]

# Contact bits (contype / conaffinity), so that only the pairs that carry, stop or locate a
# carrier are tested (each box-box pair costs up to 4 contacts): the carrier's two runners ride on
# the strands, its bumpers meet the next carrier's and the units' end walls, its sides the
# guides, its lug the gate blades, its hole's walls the locating pin and the lift platform.
BIT_SUPPORT, BIT_CARRIER, BIT_PIN, BIT_LUG, BIT_GUIDE = 1, 2, 4, 8, 16
RUNNER_RADIUS_M = 0.004
# Bumpers: plates across each end, the plate's full thickness, so that a carrier lifted at a
# station still meets the next one face to face (round bumpers let the next one wedge under).
BUMPER_HALF_X_M = 0.004

_BOX = mujoco.mjtGeom.mjGEOM_BOX
_SLIDE = mujoco.mjtJoint.mjJNT_SLIDE


# The loop of models/carrier_loop/scene.xml: 4 m at 0.80 m, carriers 0.24 m at 0.20 m/s, the
# load station at 0.90 m, two stations with buffers of 2, eight carriers.
DEFAULT_GEOMETRY = LoopGeometry(length_m=4.0, height_m=0.8, pitch_m=0.24, speed_mps=0.2,
                                load_x_m=0.9, station_names=("st1", "st2"),
                                station_x_m=(1.9, 2.9), buffer_capacity=2, carriers=8)


def build_default_carrier_loop() -> mujoco.MjSpec:
    """The loop of `DEFAULT_GEOMETRY` (the device's scene)."""
    return build_carrier_loop(DEFAULT_GEOMETRY)


def build_carrier_loop(geo: LoopGeometry) -> mujoco.MjSpec:
    """The loop for `geo` as a standalone MjSpec (root body `carrier_loop`)."""
    spec = new_device_spec("carrier_loop")
    col, vis = spec.find_default("collision"), spec.find_default("visual")
    root = spec.worldbody.add_body(name="carrier_loop")

    def box(body: mujoco.MjsBody, name: str | None, lo: tuple[float, float, float],
            hi: tuple[float, float, float], rgba: tuple[float, ...], friction: float | None = None,
            mass: float | None = None, visual: bool = True,
            bits: tuple[int, int] = (BIT_SUPPORT, 0)) -> mujoco.MjsGeom:
        pos = [(a + b) / 2 for a, b in zip(lo, hi)]
        size = [(b - a) / 2 for a, b in zip(lo, hi)]
        kw = {} if name is None else {"name": name}
        g = body.add_geom(default=col, type=_BOX, pos=pos, size=size, rgba=list(rgba), **kw)
        g.contype, g.conaffinity = bits
        if friction is not None:
            g.friction = [friction, 0.005, 0.0001]
            g.priority = 1
        if mass is not None:
            g.mass = mass
        if visual:
            body.add_geom(default=vis, type=_BOX, pos=pos, size=size, rgba=list(rgba))
        return g

    sy, sw, st = G.STRAND_Y_M, G.STRAND_HALF_WIDTH_M, G.STRAND_HALF_THICK_M
    gy = G.CARRIER_WIDTH_M / 2 + G.GUIDE_GAP_M
    for lane, speed, prefix in (("forward", geo.speed_mps, "fwd"),
                                ("return", -geo.speed_mps, "ret")):
        z = geo.level(lane)
        for side, y in (("l", sy), ("r", -sy)):
            g = box(root, f"{prefix}_{side}", (0.0, y - sw, z - 2 * st), (geo.length_m, y + sw, z),
                    STRAND_RGBA, friction=STRAND_FRICTION)
            g.surfacevel = [speed, 0.0, 0.0, 0.0, 0.0, 0.0]
        for side, y in (("l", gy + 0.005), ("r", -gy - 0.005)):
            box(root, f"{prefix}_guide_{side}", (0.0, y - 0.005, z), (geo.length_m, y + 0.005, z + 0.03),
                FRAME_RGBA, friction=GUIDE_FRICTION, bits=(BIT_GUIDE, 0))
        box(root, f"{prefix}_frame", (0.0, -gy - 0.01, z - 0.10), (geo.length_m, gy + 0.01, z - 0.09),
            FRAME_RGBA, visual=True)

    for s in geo.stops():
        _add_gate(spec, root, geo, s, box)
        _add_beam(spec, root, f"arrival_{s.name}", s.sensor_x_m, geo.level(s.lane))
    for name, x in zip(geo.station_names, geo.station_x_m):
        _add_lift(spec, root, geo, name, x, box)
        _add_beam(spec, root, f"full_{name}", geo.full_sensor_x(name), geo.height_m)
        root.add_site(name=f"reader_{name}", pos=[x, 0.0, geo.height_m - 0.04], size=[0.01, 0, 0],
                      rgba=[0.2, 0.2, 0.9, 1.0], group=4)
    root.add_site(name="reader_load", pos=[geo.load_x_m, 0.0, geo.height_m - 0.04],
                  size=[0.01, 0, 0], rgba=[0.2, 0.2, 0.9, 1.0], group=4)
    _add_beam(spec, root, "entry", geo.pitch_m / 2, geo.height_m)
    _add_beam(spec, root, "landing", geo.length_m - geo.pitch_m / 2, geo.return_height_m)
    _add_unit(spec, root, geo, "end", geo.end_unit_x_m, wall_at_max=True, box=box)
    _add_unit(spec, root, geo, "start", geo.start_unit_x_m, wall_at_max=False, box=box)
    for k, (lane, x) in enumerate(geo.initial_carrier_x()):
        _add_carrier(spec, k, x, geo.level(lane), geo.pitch_m, box)
    return spec


def _servo(spec: mujoco.MjSpec, joint: str, kp: float, kv: float, force: float,
           lo: float, hi: float) -> None:
    spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                      gaintype=mujoco.mjtGain.mjGAIN_FIXED, gainprm=[kp] + [0] * 9,
                      biastype=mujoco.mjtBias.mjBIAS_AFFINE, biasprm=[0.0, -kp, -kv] + [0] * 7,
                      ctrlrange=[lo, hi], ctrllimited=True, forcerange=[-force, force],
                      forcelimited=True)
    spec.add_sensor(name=f"{joint}_pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS, objname=joint,
                    objtype=mujoco.mjtObj.mjOBJ_JOINT)


def _add_beam(spec: mujoco.MjSpec, root: mujoco.MjsBody, name: str, x: float, level: float) -> None:
    """A proximity beam looking up from under a lane's centreline (its own body: a rangefinder
    ignores the geoms of its site's body)."""
    eye = root.add_body(name=f"eye_{name}", pos=[x, 0.0, level - G.SENSOR_BELOW_M])
    eye.add_site(name=f"eye_{name}", zaxis=[0.0, 0.0, 1.0], size=[0.004, 0, 0],
                 rgba=[1.0, 0.0, 0.0, 1.0], group=4)
    spec.add_sensor(name=name, type=mujoco.mjtSensor.mjSENS_RANGEFINDER, objname=f"eye_{name}",
                    objtype=mujoco.mjtObj.mjOBJ_SITE, cutoff=G.SENSOR_CUTOFF_M,
                    intprm=RANGEFINDER_DISTANCE)


def _add_gate(spec, root, geo: LoopGeometry, s: G.Stop, box) -> None:  # type: ignore[no-untyped-def]
    level = geo.level(s.lane)
    body = root.add_body(name=f"gate_{s.name}", pos=[s.face_x_m, 0.0, level - G.GATE_UP_TOP_BELOW_M],
                         gravcomp=1.0)
    body.add_joint(name=f"gate_{s.name}", type=_SLIDE, axis=[0.0, 0.0, 1.0],
                   range=[-GATE_STROKE_M, 0.0])
    t, w = G.GATE_THICK_M, G.GATE_HALF_WIDTH_M
    x0, x1 = (0.0, t) if s.lane == "forward" else (-t, 0.0)
    box(body, f"blade_{s.name}", (x0, -w, -0.04), (x1, w, 0.0), GATE_RGBA, friction=GUIDE_FRICTION,
        mass=GATE_MASS_KG, bits=(BIT_LUG, 0))
    _servo(spec, f"gate_{s.name}", GATE_KP_N_M, GATE_KV_NS_M, GATE_FORCE_N, -GATE_STROKE_M, 0.0)


def _add_lift(spec, root, geo: LoopGeometry, name: str, x: float, box) -> None:  # type: ignore[no-untyped-def]
    body = root.add_body(name=f"lift_{name}", pos=[x, 0.0, geo.height_m - G.LIFT_DOWN_TOP_BELOW_M],
                         gravcomp=1.0)
    body.add_joint(name=f"lift_{name}", type=_SLIDE, axis=[0.0, 0.0, 1.0], range=[0.0, LIFT_STROKE_M])
    half, w = geo.pitch_m / 2, G.LIFT_HALF_WIDTH_M
    box(body, f"lift_{name}", (-half + 0.01, -w, -0.02), (half - 0.035, w, 0.0), LIFT_RGBA,
        friction=GUIDE_FRICTION, mass=LIFT_MASS_KG, bits=(BIT_PIN, 0))
    r = G.PIN_RADIUS_M
    body.add_geom(default=spec.find_default("collision"), name=f"pin_{name}",
                  type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0, 0, G.PIN_LENGTH_M - r],
                  size=[r, 0, 0], mass=0.05, rgba=[0.9, 0.9, 0.9, 1.0], contype=BIT_PIN,
                  conaffinity=0)
    body.add_geom(default=spec.find_default("visual"), type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                  fromto=[0, 0, 0, 0, 0, G.PIN_LENGTH_M - r], size=[r, 0, 0],
                  rgba=[0.9, 0.9, 0.9, 1.0])
    _servo(spec, f"lift_{name}", LIFT_KP_N_M, LIFT_KV_NS_M, LIFT_FORCE_N, 0.0, LIFT_STROKE_M)


def _add_unit(spec, root, geo: LoopGeometry, name: str, xr: tuple[float, float],  # type: ignore[no-untyped-def]
              wall_at_max: bool, box) -> None:
    """A transfer elevator: twin strands of a carrier length, an end wall, two presence beams."""
    x0, x1 = xr
    body = root.add_body(name=f"unit_{name}", pos=[0.0, 0.0, geo.height_m], gravcomp=1.0)
    body.add_joint(name=f"unit_{name}", type=_SLIDE, axis=[0.0, 0.0, 1.0], range=[-G.RETURN_DROP_M, 0.0])
    sy, sw, st = G.STRAND_Y_M, G.STRAND_HALF_WIDTH_M, G.STRAND_HALF_THICK_M
    for side, y in (("l", sy), ("r", -sy)):
        g = box(body, f"unit_{name}_{side}", (x0, y - sw, -2 * st), (x1, y + sw, 0.0), STRAND_RGBA,
                friction=STRAND_FRICTION, mass=UNIT_MASS_KG / 2)
        g.surfacevel = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    hy = G.CARRIER_WIDTH_M / 2 + G.GUIDE_GAP_M + 0.01
    wx = (x1, x1 + 0.01) if wall_at_max else (x0 - 0.01, x0)
    box(body, f"unit_{name}_wall", (wx[0], -hy, -0.03), (wx[1], hy, 0.05), FRAME_RGBA,
        friction=GUIDE_FRICTION, bits=(BIT_GUIDE, 0))
    for side, y in (("l", hy - 0.005), ("r", -hy + 0.005)):
        box(body, None, (x0, y - 0.005, 0.0), (x1, y + 0.005, 0.03), FRAME_RGBA,
            friction=GUIDE_FRICTION, bits=(BIT_GUIDE, 0))
    home_x = x1 - 0.02 if wall_at_max else x0 + 0.02
    edge_x = x0 + 0.02 if wall_at_max else x1 - 0.02
    for beam, x in (("home", home_x), ("edge", edge_x)):
        body.add_site(name=f"unit_{name}_{beam}", pos=[x, 0.0, -0.03], zaxis=[0.0, 0.0, 1.0],
                      size=[0.004, 0, 0], group=4)
        spec.add_sensor(name=f"unit_{name}_{beam}", type=mujoco.mjtSensor.mjSENS_RANGEFINDER,
                        objname=f"unit_{name}_{beam}", objtype=mujoco.mjtObj.mjOBJ_SITE,
                        cutoff=G.SENSOR_CUTOFF_M, intprm=RANGEFINDER_DISTANCE)
    _servo(spec, f"unit_{name}", UNIT_KP_N_M, UNIT_KV_NS_M, UNIT_FORCE_N, -G.RETURN_DROP_M, 0.0)


def _add_carrier(spec, k: int, x: float, level: float, pitch: float, box) -> None:  # type: ignore[no-untyped-def]
    """Carrier `k` centred at x on a lane (body frame at the plate's bottom centre)."""
    body = spec.worldbody.add_body(name=f"carrier{k}", pos=[x, 0.0, level])
    body.add_freejoint(name=f"carrier{k}")
    half, hw, t = pitch / 2, G.CARRIER_WIDTH_M / 2, G.PLATE_THICKNESS_M
    hx, hy = G.HOLE_HALF_X_M, G.HOLE_HALF_Y_M
    m_side = 0.4 * G.CARRIER_MASS_KG
    m_mid = 0.08 * G.CARRIER_MASS_KG
    for side, (y0, y1) in (("l", (hy, hw)), ("r", (-hw, -hy))):
        box(body, f"carrier{k}_{side}", (-half, y0, 0.0), (half, y1, t), CARRIER_RGBA, mass=m_side,
            visual=False, bits=(0, BIT_GUIDE | BIT_PIN))
    for end, (x0, x1) in (("front", (hx, half)), ("back", (-half, -hx))):
        box(body, f"carrier{k}_{end}", (x0, -hy, 0.0), (x1, hy, t), CARRIER_RGBA, mass=m_mid,
            visual=False, bits=(0, BIT_PIN))
    col = spec.find_default("collision")
    cap = mujoco.mjtGeom.mjGEOM_CAPSULE
    r, b = RUNNER_RADIUS_M, BUMPER_HALF_X_M
    for side, y in (("l", G.STRAND_Y_M), ("r", -G.STRAND_Y_M)):
        body.add_geom(default=col, name=f"carrier{k}_runner_{side}", type=cap, size=[r, 0, 0],
                      fromto=[-half + 0.01, y, r, half - 0.01, y, r], mass=0.0,
                      contype=0, conaffinity=BIT_SUPPORT)
    for end, x in (("nose", half - b), ("tail", -half + b)):
        body.add_geom(default=col, name=f"carrier{k}_{end}", type=_BOX, size=[b, hw, t / 2],
                      pos=[x, 0.0, t / 2], mass=0.0, contype=BIT_CARRIER,
                      conaffinity=BIT_CARRIER | BIT_GUIDE)
    lug = G.LUG_LENGTH_M
    box(body, f"carrier{k}_lug", (half - lug, -G.LUG_HALF_WIDTH_M, -G.LUG_DEPTH_M),
        (half, G.LUG_HALF_WIDTH_M, 0.0), GATE_RGBA, mass=0.04 * G.CARRIER_MASS_KG,
        bits=(0, BIT_LUG))
    vis = spec.find_default("visual")
    body.add_geom(default=vis, type=_BOX, pos=[0.0, 0.0, t / 2], size=[half, hw, t / 2],
                  rgba=list(CARRIER_RGBA))
    body.add_site(name=f"tag{k}", pos=[0.0, 0.0, 0.0], size=[0.005, 0, 0], group=4)
    body.add_site(name=f"part{k}", pos=[0.0, 0.0, t + PART_SIZE_M[2] / 2], size=[0.005, 0, 0],
                  group=4)
    px, py, pz = PART_SIZE_M
    body.add_geom(default=vis, name=f"part{k}", type=_BOX, pos=[0.0, 0.0, t + pz / 2],
                  size=[px / 2, py / 2, pz / 2], rgba=[*PART_RGBA[:3], 0.0])

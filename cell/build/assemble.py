"""Assemble the cell's MjSpec from device models placed by the scenario's layout.

Each device file in models/ is attached with a prefix per instance (`r1/`, `cv1/`, `mc1/`,
`mc2/`, ..., `pal1/`); the gripper is attached at the robot's flange site (`r1/gA/`). A layout
whose machining centres stand on each other, on the conveyor, on the pallet or across the safety
fence is an error naming the machine's key (`check_footprints`). Parts are a pool of
free bodies parked in a store outside the cell until the infeed releases them, so the model never
changes size during a run. Welds between each gripper and each part are declared inactive; the
plant activates one when a grasp is sensed.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import mujoco
import numpy as np

from cell.build.dh_model import robot_spec
from cell.build.frames import yaw_quat
from cell.build.safety_layout import add_safety
from cell.build.safety_track_layout import add_track_safety
from cell.devices import attach_device
from cell.devices.fence import POST_SIDE_M as FENCE_POST_M
from cell.devices.rail import BEAM_OVERRUN_M, CARRIAGE_HALF_XY_M, build_rail
from cell.errors import ModelError, ScenarioError
from cell.kinematics.robot_kinds import CONFIGURATIONS
from cell.paths import MODELS_DIR
from cell.scenario import PalletSpec, RailSpec, RobotSpec, Scenario


PEDESTAL_HALF_XY_M = 0.16        # robot pedestal footprint, chosen: wider than the arm6 base
PARK_ORIGIN_XY_M = (-2.5, 2.5)   # the parts store, outside every layout's reach
PARK_PITCH_M = 0.12
FLOOR_MARGIN_M = 1.0   # the drawn floor reaches this far past a mobile cell's guard and mats, m
SLOT_SENSOR_THICKNESS_M = 0.002  # slot marker: a thin box on the pallet board
WELD_SOLREF = (0.006, 1.0)       # MUJOCO-NOTES: 0.004-0.01 holds a part to < 0.6 mm at 3 m/s


@dataclass(frozen=True)
class ToolNames:
    """The names of one gripper's parts inside its model (before the instance prefix)."""
    tcp: str
    actuator: str
    sensors: tuple[str, ...]     # pad touch sensors, or the cup's touch sensor
    position: str | None         # finger jointpos sensor (None for a vacuum cup)
    vacuum: bool


GRIPPERS: dict[str, tuple[str, dict[str, ToolNames]]] = {
    "parallel": ("gripper_parallel", {
        "gA": ToolNames("tcp", "fingers", ("pad_l", "pad_r"), "finger_pos", False)}),
    "vacuum": ("gripper_vacuum", {
        "gA": ToolNames("tcp", "cup", ("cup_touch",), None, True)}),
    "double": ("gripper_double", {
        "gA": ToolNames("tcp_a", "a_fingers", ("a_pad_l", "a_pad_r"), "a_finger_pos", False),
        "gB": ToolNames("tcp_b", "b_fingers", ("b_pad_l", "b_pad_r"), "b_finger_pos", False)}),
}


def device_spec(kind: str) -> mujoco.MjSpec:
    """Load models/<kind>/<kind>.xml as an MjSpec."""
    path = MODELS_DIR / kind / f"{kind}.xml"
    if not path.exists():
        known = ", ".join(sorted(p.name for p in MODELS_DIR.iterdir() if p.is_dir()))
        raise ModelError(f"{path}: no such device model (known: {known})")
    try:
        return mujoco.MjSpec.from_file(str(path))
    except ValueError as exc:
        raise ModelError(f"{path}: {exc}") from None


def part_pool_size(scenario: Scenario) -> int:
    """Parts that can be in the cell at once: belt queue, pallet, robot, fixture, spares."""
    slots = sum(p.rows * p.cols for p in scenario.all_pallets)
    return scenario.arrivals.max_queue + slots + 6 * len(scenario.all_robots)


def park_position(i: int, half_height: float) -> np.ndarray:
    """Where pool part i rests in the store."""
    x0, y0 = PARK_ORIGIN_XY_M
    return np.array([x0 - (i % 10) * PARK_PITCH_M, y0 + (i // 10) * PARK_PITCH_M, half_height])


def part_half_extents(scenario: Scenario) -> np.ndarray:
    """Half extents (x, y, z) of the part's bounding box."""
    size = scenario.part.size_m
    if scenario.part.shape == "box":
        return np.array(size[:3], dtype=float) / 2
    d, h = size[0], size[1]
    return np.array([d / 2, d / 2, h / 2])


def build_spec(scenario: Scenario) -> mujoco.MjSpec:
    """The whole cell as an MjSpec (not yet compiled)."""
    check_footprints(scenario)
    run = scenario.run
    spec = mujoco.MjSpec()
    spec.modelname = scenario.name
    spec.option.timestep = run.physics_dt_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480
    world = spec.worldbody
    floor = world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4, 4, 0.05],
                           rgba=[0.55, 0.57, 0.6, 1])
    world.add_light(name="sun", pos=[0, 0, 4], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)

    carriage = _add_rail(spec, scenario.rail) if scenario.mobile else None
    for robot in scenario.all_robots:
        _add_robot(spec, robot, scenario.gripper.kind, carriage,
                   scenario.rail.yaw_deg if carriage is not None else 0.0)
    _add_device(spec, "conveyor", scenario.conveyor.name, scenario.conveyor.pick_xyz,
                scenario.conveyor.yaw_deg)
    for mc in scenario.all_machines:
        _add_device(spec, "machining_centre", mc.name, mc.xyz, mc.yaw_deg)
    for pallet in scenario.all_pallets:
        _add_pallet(spec, pallet, scenario)
    for mc in scenario.all_machines:
        _exclude_machine_internal(spec, mc.name)
    if scenario.safety.enabled and scenario.mobile:   # around the whole track
        guard = add_track_safety(spec, scenario, device_spec("operator"))
        half = max(4.0, guard.outer_half_m + FLOOR_MARGIN_M)   # the floor drawn under it all
        floor.size = [half, half, 0.05]
    elif scenario.safety.enabled:
        add_safety(spec, scenario, device_spec("operator"))
    _add_parts(spec, scenario)
    return spec


def _add_device(spec: mujoco.MjSpec, kind: str, name: str, xyz, yaw_deg: float) -> None:
    """Attach models/<kind> as instance `name` at `xyz`, turned `yaw_deg` about the vertical."""
    attach_device(spec, device_spec(kind), f"{name}/", pos=tuple(xyz),
                  quat=tuple(yaw_quat(np.radians(yaw_deg))))


def _add_rail(spec: mujoco.MjSpec, rail: RailSpec) -> mujoco.MjsBody:
    """The floor track `rail` (cell.devices.rail) at its start, turned along its travel; the
    carriage body the robot stands on."""
    x, y = rail.start_xy
    attach_device(spec, build_rail(rail.length_m, rail.carriage_height_m), f"{rail.name}/",
                  pos=(x, y, 0.0), quat=tuple(yaw_quat(np.radians(rail.yaw_deg))))
    return spec.body(f"{rail.name}/carriage")


def _add_robot(spec: mujoco.MjSpec, robot: RobotSpec, gripper_kind: str,
               carriage: mujoco.MjsBody | None = None, rail_yaw_deg: float = 0.0) -> None:
    """Robot `robot` on its pedestal (or at the `mount` of a rail's `carriage`, turned to its
    base yaw in the world), with the gripper at its flange (`<robot>/g/`)."""
    base = np.array(robot.base_xyz, dtype=float)
    if carriage is not None:
        mount = next(s for s in carriage.sites if s.name.endswith("mount"))
        attach_device(spec, device_spec(robot.model), f"{robot.name}/", body=carriage,
                      pos=tuple(mount.pos),
                      quat=tuple(yaw_quat(np.radians(robot.base_yaw_deg - rail_yaw_deg))))
    else:
        _add_pedestal_robot(spec, robot, base)
    kind, _ = GRIPPERS[gripper_kind]
    flange = spec.site(f"{robot.name}/flange")
    if flange is None:
        raise ModelError(f"models/{robot.model}: the robot has no 'flange' site")
    gripper = device_spec(kind)
    for body in gripper.bodies:
        body.gravcomp = 1.0   # the arm's servos carry the tool through actuator gravity compensation
    spec.attach(gripper, prefix=f"{robot.name}/g/", site=flange)


def _add_pedestal_robot(spec: mujoco.MjSpec, robot: RobotSpec, base: np.ndarray) -> None:
    """Robot `robot` at `base` on the floor, on a pedestal when it stands above the floor."""
    if robot.pedestal and base[2] > 0.0:
        h = base[2] / 2
        spec.worldbody.add_geom(name=f"{robot.name}/pedestal", type=mujoco.mjtGeom.mjGEOM_BOX,
                                pos=[base[0], base[1], h],
                                size=[PEDESTAL_HALF_XY_M, PEDESTAL_HALF_XY_M, h],
                                rgba=[0.3, 0.3, 0.32, 1])
    if robot.kind in CONFIGURATIONS:     # built from its DH table (cell.build.dh_model)
        attach_device(spec, robot_spec(robot.kind), f"{robot.name}/", pos=tuple(base),
                      quat=tuple(yaw_quat(np.radians(robot.base_yaw_deg))))
    else:
        _add_device(spec, robot.model, robot.name, base, robot.base_yaw_deg)


def _add_pallet(spec: mujoco.MjSpec, pal: PalletSpec, scenario: Scenario) -> None:
    _add_device(spec, "pallet", pal.name, pal.xyz, pal.yaw_deg)
    body = spec.body(f"{pal.name}/board")   # origin at the board's top centre (models/pallet)
    if body is None:
        raise ModelError("models/pallet/pallet.xml: no body 'board' to carry the slot sensors")
    half = part_half_extents(scenario)
    for k, (x, y) in enumerate(slot_offsets(pal)):
        # The site marks the deposit location; the plant casts its presence beam up through it
        # (cell/sim/slot_eyes.py).
        body.add_site(name=f"{pal.name}/slot{k}", type=mujoco.mjtGeom.mjGEOM_BOX, pos=[x, y, 0.0],
                      size=[half[0], half[1], SLOT_SENSOR_THICKNESS_M],
                      rgba=[0.2, 0.8, 0.2, 0.3], group=4)


def slot_offsets(pal: PalletSpec) -> list[tuple[float, float]]:
    """Slot centres in the pallet frame, row-major from the robot's side."""
    px, py = pal.pitch_m
    out = []
    for r in range(pal.rows):
        for c in range(pal.cols):
            out.append(((c - (pal.cols - 1) / 2) * px, (r - (pal.rows - 1) / 2) * py))
    return out


# The machining centre's moving bodies (models/machining_centre: door on its slide, clamp jaw,
# spindle) run on their joints with clearance to the enclosure and to each other, so no contact
# can arise between them and the machine's fixed bodies or the floor. Excluding those body pairs
# removes only collision tests that find nothing (about 30 box-box narrow-phase tests per step):
# the contact set, and so the simulation, stays the same. Checked: every step of 200 s of both
# robot_centred scenarios had no contact between two machine bodies (tests/test_speed_equivalence).
MACHINE_MOVING = ("door", "clamp_jaw", "spindle")
MACHINE_FIXED = ("machining_centre", "seat")


def _exclude_machine_internal(spec: mujoco.MjSpec, mc: str) -> None:
    moving = [f"{mc}/{b}" for b in MACHINE_MOVING if spec.body(f"{mc}/{b}") is not None]
    fixed = [f"{mc}/{b}" for b in MACHINE_FIXED if spec.body(f"{mc}/{b}") is not None] + ["world"]
    pairs = [(a, b) for a in moving for b in fixed]
    pairs += [(a, b) for i, a in enumerate(moving) for b in moving[i + 1:]]
    for a, b in pairs:
        spec.add_exclude(bodyname1=a, bodyname2=b)


# ---------------------------------------------------------------------------- floor footprints
@functools.cache
def device_footprint(kind: str) -> tuple[float, float, float, float]:
    """(x_lo, y_lo, x_hi, y_hi) in its own frame of models/<kind>'s geoms seen from above, m.

    The box that holds every geom's bounding box (MuJoCo's `geom_aabb`, placed by the geom's pose
    after kinematics at the model's reference configuration), projected on the floor.
    """
    model = device_spec(kind).compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for g in range(model.ngeom):
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            continue   # unbounded
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        world = (centre + signs * half) @ data.geom_xmat[g].reshape(3, 3).T + data.geom_xpos[g]
        lo, hi = np.minimum(lo, world[:, :2].min(axis=0)), np.maximum(hi, world[:, :2].max(axis=0))
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


def footprint_corners(kind: str, xyz, yaw_deg: float) -> np.ndarray:
    """World (x, y) of the four corners of the device's footprint placed at `xyz`, `yaw_deg`."""
    x0, y0, x1, y1 = device_footprint(kind)
    local = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    c, s = np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(xyz[:2], dtype=float)


def polygons_overlap(a: np.ndarray, b: np.ndarray, tol_m: float = 1e-9) -> bool:
    """Whether two convex polygons (corners in order, (n, 2), m) share more than a boundary.

    Separating axis theorem: they are apart when their projections on the normal of some edge of
    either polygon are disjoint.
    """
    for poly in (a, b):
        for ex, ey in np.roll(poly, -1, axis=0) - poly:
            n = np.array([-ey, ex]) / np.hypot(ex, ey)
            pa, pb = a @ n, b @ n
            if pa.max() <= pb.min() + tol_m or pb.max() <= pa.min() + tol_m:
                return False
    return True


def _clear_on_the_floor(file: str, key: str, device: str, xyz, yaw_deg: float, mine: np.ndarray,
                        others: list[tuple[str, np.ndarray]]) -> None:
    """ScenarioError naming `key` when footprint `mine` of `device` overlaps one of `others`."""
    for what, theirs in others:
        if polygons_overlap(mine, theirs):
            raise ScenarioError(f"{file}: {key}: {device} at {list(xyz)} (yaw {yaw_deg:g} deg) "
                                f"overlaps {what} on the floor; expected the footprints apart "
                                "(models/*/README.md)")


def check_footprints(scenario: Scenario) -> None:
    """Raise ScenarioError when a pallet's footprint overlaps the conveyor's, a robot's pedestal
    or another pallet's, or a machining centre's overlaps a pedestal, another machine's, the
    conveyor's or a pallet's, or stands across the safety fence; robots' pedestals apart too."""
    file = scenario.source or scenario.name
    cv = scenario.conveyor
    h = PEDESTAL_HALF_XY_M
    square = np.array([[-h, -h], [h, -h], [h, h], [-h, h]])
    several = bool(scenario.robots)
    pedestals: list[tuple[str, np.ndarray]] = []
    if scenario.mobile:     # the robot rides the track: its footprint is the track's
        pedestals.append((f"rail {scenario.rail.name}", rail_footprint(scenario.rail)))
    for k, rb in enumerate(() if scenario.mobile else scenario.all_robots):
        mine = square + np.asarray(rb.base_xyz[:2])
        key = f"robots[{k}].base_xyz" if several else "robot.base_xyz"
        _clear_on_the_floor(file, key, f"robot {rb.name}'s pedestal", rb.base_xyz, 0.0, mine,
                            pedestals)
        pedestals.append((f"robot {rb.name}'s pedestal", mine))
    others = [(f"conveyor {cv.name}", footprint_corners("conveyor", cv.pick_xyz, cv.yaw_deg))]
    for k, pal in enumerate(scenario.all_pallets):
        key = f"pallets[{k}].xyz" if scenario.pallets else "pallet.xyz"
        mine = footprint_corners("pallet", pal.xyz, pal.yaw_deg)
        _clear_on_the_floor(file, key, f"pallet {pal.name}", pal.xyz, pal.yaw_deg, mine,
                            [*others, *pedestals])
        others.append((f"pallet {pal.name}", mine))
    for k, mc in enumerate(scenario.all_machines):
        key = f"machines[{k}].xyz" if scenario.machines else "machine.xyz"
        mine = footprint_corners("machining_centre", mc.xyz, mc.yaw_deg)
        _clear_on_the_floor(file, key, f"machine {mc.name}", mc.xyz, mc.yaw_deg, mine,
                            [*others, *pedestals])
        # (a mobile cell's fence is laid out around its machines: cell.build.safety_track_layout)
        if scenario.safety.enabled and not scenario.mobile and _across_fence(scenario, mine):
            raise ScenarioError(f"{file}: {key}: machine {mc.name} at {list(mc.xyz)} stands across "
                                f"the safety fence (side {scenario.safety.fence_side_m:g} m around "
                                f"{list(scenario.safety.fence_centre_xy)}); expected it clear of "
                                "the fence line")
        others.append((f"machine {mc.name}", mine))


def rail_footprint(rail: RailSpec) -> np.ndarray:
    """World (x, y) corners of the floor the track and its carriage cover over the travel."""
    h = CARRIAGE_HALF_XY_M
    lo, hi = -max(BEAM_OVERRUN_M, h), rail.length_m + max(BEAM_OVERRUN_M, h)
    local = np.array([[lo, -h], [hi, -h], [hi, h], [lo, h]])
    c, s = np.cos(np.radians(rail.yaw_deg)), np.sin(np.radians(rail.yaw_deg))
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(rail.start_xy, dtype=float)


def _across_fence(scenario: Scenario, corners: np.ndarray) -> bool:
    """Whether a footprint meets the fence line: it overlaps the square out to the posts' outer
    faces but is not inside the square within their inner faces."""
    sf = scenario.safety
    h, t = sf.fence_side_m / 2.0, FENCE_POST_M / 2.0
    cx, cy = sf.fence_centre_xy
    outer = np.array([[cx - h - t, cy - h - t], [cx + h + t, cy - h - t],
                      [cx + h + t, cy + h + t], [cx - h - t, cy + h + t]])
    inside = bool(np.all(np.abs(corners - (cx, cy)) < h - t))
    return polygons_overlap(corners, outer) and not inside


def _add_parts(spec: mujoco.MjSpec, scenario: Scenario) -> None:
    part = scenario.part
    half = part_half_extents(scenario)
    _, tools = GRIPPERS[scenario.gripper.kind]
    robots = [r.name for r in scenario.all_robots]
    for i in range(part_pool_size(scenario)):
        body = spec.worldbody.add_body(name=f"part{i}", pos=park_position(i, half[2]).tolist())
        body.add_freejoint(name=f"part{i}")
        if part.shape == "box":
            geom = body.add_geom(name=f"part{i}", type=mujoco.mjtGeom.mjGEOM_BOX,
                                 size=half.tolist())
        else:
            geom = body.add_geom(name=f"part{i}", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                                 size=[half[0], half[2], 0])
        geom.mass = part.mass_kg
        geom.friction = [part.friction, 0.005, 0.0001]
        geom.rgba = RAW_RGBA
        geom.condim = 4
        for robot in robots:
            for tool in tools:
                spec.add_equality(type=mujoco.mjtEq.mjEQ_WELD, name=f"{robot}/{tool}/hold{i}",
                                  name1=f"{robot}/g/gripper", name2=f"part{i}",
                                  objtype=mujoco.mjtObj.mjOBJ_BODY, active=False,
                                  solref=list(WELD_SOLREF))


RAW_RGBA = [0.80, 0.55, 0.25, 1.0]       # raw part: bronze-coloured casting
FINISHED_RGBA = [0.75, 0.78, 0.82, 1.0]  # finished part: bright machined steel
SCRAP_RGBA = [0.7, 0.15, 0.15, 1.0]

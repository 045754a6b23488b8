"""The robot's program: taught points derived from the station poses, and the named jobs.

Points are tool-centre-point poses world_T_tcp, taught above and at each station (via points for
obstacle avoidance are written here, in the program, not hidden in the planner):
`pick_above`, `pick`, `mc_approach` (outside the machine door), `mc_above`, `mc_fixture`,
`slot<k>_above`, `slot<k>`, and the joint-space point `home`. A cell with several machining
centres has each machine's points and jobs once per machine, named by
`controllers.sequences.machine_job` (`mc_fixture.mc2`, `load.mc2`; one machine keeps the plain
names). Every point is checked with IK at load: a station out of reach is an error naming the
scenario key.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from cell.build.assemble import part_half_extents
from cell.build.cellmap import CellMap, MachineMap, site_pose
from cell.build.frames import pose, rot_x, rot_z
from cell.build.track_interlocks import with_station_waits
from cell.errors import ScenarioError, UnreachableError
from cell.kinematics import DHRobot
from cell.kinematics.robot_kinds import kind_robot, kind_spec
from cell.kinematics.track import TrackRobot
from cell.kinematics.work_volume import reach_text
from cell.scenario import Scenario
from controllers.robot_jobs import Job, Move
from controllers.sequences import machine_job

PLACE_GAP_M = 0.002         # release a part this far above the pallet board
SEAT_GAP_M = -0.001         # ... and pressed 1 mm onto the fixture seat, so it is sensed while held
# The DH-table robots (polar, cylindrical) press 0.1 mm: a vertical slide's servo (400 kN/m,
# models/cylindrical/README.md) would turn 1 mm into about 400 N on the grasp, beyond the fingers'
# 120 N hold; 0.1 mm is about 40 N, and the fixture still senses the part.
SEAT_GAP_STIFF_M = -0.0001
CARRY_CLEARANCE_M = 0.03    # a carried part's underside clears the fixture jaws by this
CUP_PRESS_M = 0.0           # a vacuum cup touches the part's top face (suction acts across a 2 mm gap)
FIXED_JAW_FACE_Y_M = -0.0255  # fixed jaw face in the machine frame (models/machining_centre)
JAW_CLEARANCE_M = 0.001       # set down 1 mm off the fixed jaw; the clamp pushes the part to it
# Robot zone of a machine, in the machine's frame: from just outside the door plane (x = 0.26 m,
# models/machining_centre) back through the enclosure. The approach point lies outside it.
ZONE_LOCAL_LO = np.array([-0.60, -0.45, 0.0])
ZONE_LOCAL_HI = np.array([0.30, 0.45, 2.0])
# Shared zone at the conveyor's pick position (a cell with several robots): a world box this far
# either side of the part stop and up to 2 m, chosen to hold the pick and the point above it
# with the gripper's size around them, and nothing a robot passes on its way elsewhere.
CONVEYOR_ZONE_HALF_XY_M = 0.20
CONVEYOR_ZONE_TOP_M = 2.0


@dataclass(frozen=True)
class Program:
    """Everything the robot controller is configured with."""
    robot: DHRobot                  # base in the world, tool = gA
    tools: dict[str, np.ndarray]    # flange_T_tcp per tool
    points: dict[str, np.ndarray]   # name -> world_T_tcp (4x4) or joint vector (6,)
    jobs: dict[str, Job]
    zones: dict[str, tuple[np.ndarray, np.ndarray]]


def _facing(axis_yaw: float, radial_yaw: float) -> float:
    """The tool x axis along `axis_yaw` or its opposite, whichever is nearer the radial direction
    from the robot (keeps J6 near zero)."""
    for cand in (axis_yaw, axis_yaw + np.pi):
        if np.cos(cand - radial_yaw) >= 0.0:
            return float(np.arctan2(np.sin(cand), np.cos(cand)))
    return axis_yaw


def _down(yaw: float) -> np.ndarray:
    """TCP z axis pointing down (approach from above), x axis at `yaw` about the world z."""
    return rot_z(yaw) @ rot_x(np.pi)


def cell_home(scenario: Scenario, cmap: CellMap) -> np.ndarray:
    """Home in the cell: the scenario's `robot.home_deg`, else the model's home keyframe turned
    about J1 by `robot.home_yaw_deg` (away from the stations, so home is clear of every device)."""
    prismatic = np.array(kind_spec(scenario.robot.kind).prismatic)
    track = [scenario.rail.home_m] if scenario.mobile else []   # a robot on a floor track
    if scenario.robot.home_deg:
        values = np.array(scenario.robot.home_deg, dtype=float)
        return np.concatenate([track, np.where(prismatic, values / 1000.0,   # mm for a slide
                                               np.radians(values))])
    q = cmap.home_q[len(track):].copy()
    if not prismatic[0]:     # J1 turns about the vertical (not a gantry's X slide)
        q[0] = np.radians(scenario.robot.home_yaw_deg)
    return np.concatenate([track, q])


def robot_base(cmap: CellMap, data: mujoco.MjData, robot_name: str,
               root: str = "arm6") -> np.ndarray:
    """world_T_base of the robot from the compiled model (its root body `root`, the mounting
    frame: frame 0 of arm6's DH table; of the others' tables through mount_T_frame0)."""
    body = mujoco.mj_name2id(cmap.model, mujoco.mjtObj.mjOBJ_BODY, f"{robot_name}/{root}")
    T = np.eye(4)
    T[:3, :3] = data.xmat[body].reshape(3, 3)
    T[:3, 3] = data.xpos[body]
    return T


def build_program(scenario: Scenario, cmap: CellMap) -> Program:
    """Taught points and jobs for the scenario's cell; raises ScenarioError when out of reach."""
    m = cmap.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    kind = scenario.robot.kind
    world_T_base = robot_base(cmap, data, scenario.robot.name, kind)
    world_T_flange = site_pose(data, cmap.flange_site)
    tools = {name: np.linalg.inv(world_T_flange) @ site_pose(data, t.tcp_site)
             for name, t in cmap.tools.items()}
    robot = kind_robot(kind, world_T_mount=world_T_base, tool=tools["gA"])
    if scenario.mobile:   # the arm on the floor track: the track is joint 1 of seven
        rail = cmap.rails[0]
        robot = TrackRobot.on_track(robot, data.xmat[rail.carriage_body].reshape(3, 3)[:, 0],
                                    rail.travel_m, name=f"{kind}_on_{rail.name}")
    half = part_half_extents(scenario)
    # Where the TCP holds the part, above its centre: fingers grip it at mid-height, a vacuum cup
    # at its top face, pressed on by CUP_PRESS_M.
    grip = np.array([0.0, 0.0, half[2] - CUP_PRESS_M if scenario.gripper.kind == "vacuum" else 0.0])
    base_xy = world_T_base[:2, 3]

    def yaw_to(p: np.ndarray) -> float:
        xy = base_xy if not isinstance(robot, TrackRobot) else \
            robot.arm_at(robot.track_position(p)).base[:2, 3]   # from the station's track position
        return float(np.arctan2(p[1] - xy[1], p[0] - xy[0]))

    points: dict[str, np.ndarray] = {"home": cell_home(scenario, cmap)}
    robot_key = scenario.robot_key(scenario.robot.name)
    keys: dict[str, str] = {"home": f"{robot_key}.home_deg"}
    lift = scenario.robot.approach_height_m

    pick_T = site_pose(data, cmap.pick_site)
    along = pick_T[:3, 0]                      # belt travel direction
    pick = pick_T[:3, 3] - along * half[0] + np.array([0, 0, half[2]]) + grip
    # Fingers close across the belt (tool y across it), clear of the part stop downstream.
    yaw = _facing(float(np.arctan2(along[1], along[0])), yaw_to(pick))
    points["pick"] = pose(_down(yaw), pick)
    points["pick_above"] = pose(_down(yaw), pick + [0, 0, lift])
    keys.update(pick="conveyor.pick_xyz", pick_above="conveyor.pick_xyz")

    n_mc = len(cmap.machines)
    specs = {mc.name: mc for mc in scenario.all_machines}
    for mmap in cmap.machines:
        clearance = specs[mmap.name].approach_clearance_m
        key = scenario.machine_key(mmap.name)
        names = {p: machine_job(p, mmap.name, n_mc)
                 for p in ("mc_fixture", "mc_above", "mc_approach")}
        seat, above, approach, yaw = _machine_points(m, data, mmap, clearance, half, grip,
                                                     scenario.gripper.kind, yaw_to,
                                                     SEAT_GAP_M if kind == "arm6" else SEAT_GAP_STIFF_M)
        points[names["mc_fixture"]] = pose(_down(yaw), seat)
        points[names["mc_above"]] = pose(_down(yaw), above)
        points[names["mc_approach"]] = pose(_down(yaw), approach)
        keys.update({names["mc_fixture"]: f"{key}.xyz", names["mc_above"]: f"{key}.xyz",
                     names["mc_approach"]: f"{key}.approach_clearance_m"})

    pallet_key = f"{scenario.pallet_key(cmap.pallets[0].name)}.xyz" if cmap.pallets else "pallet.xyz"
    for k, site in enumerate(cmap.slot_sites):
        top = data.site_xpos[site].copy()
        centre = top + [0, 0, half[2] + PLACE_GAP_M] + grip
        yaw = yaw_to(centre)
        points[f"slot{k}"] = pose(_down(yaw), centre)
        points[f"slot{k}_above"] = pose(_down(yaw), centre + [0, 0, lift])
        keys[f"slot{k}"] = keys[f"slot{k}_above"] = pallet_key

    machines = [mmap.name for mmap in cmap.machines]
    ref = REF_POSTURE if kind == "arm6" else cmap.home_q   # the kind's taught posture
    jobs = _jobs(scenario, len(cmap.slot_sites), machines)
    if scenario.mobile and not scenario.rail.coordinated:
        jobs = _track_first(jobs)
    jobs = _teach(jobs, robot, tools, points, keys, scenario, ref)
    if scenario.mobile:   # the station work waits for the carriage (cell.build.track_interlocks)
        jobs = with_station_waits(jobs, cmap.rails[0].name, scenario.rail.coordinated,
                                  scenario.conveyor.name,
                                  cmap.pallets[0].name if cmap.pallets else "")
    zones = {mmap.name: _machine_zone(cmap, data, mmap.name) for mmap in cmap.machines}
    if len(scenario.all_robots) > 1:   # robots share the conveyor's pick: a zone of its own
        zones[scenario.conveyor.name] = conveyor_zone(data, cmap)
    _check_approaches_clear(scenario, cmap, points, zones)
    return Program(robot=robot, tools=tools, points=points, jobs=jobs, zones=zones)


def track_stations(program: Program, cmap: CellMap,
                   conveyor: str) -> dict[str, tuple[float, float]]:
    """Each station's segment (lo, hi) of track positions, m, from its taught points: every
    machine, the conveyor's pick and the pallet's slots (empty for a robot on a fixed base)."""
    robot = program.robot
    if not isinstance(robot, TrackRobot):
        return {}
    n = len(cmap.machines)

    def span(names: list[str]) -> tuple[float, float]:
        s = [robot.track_position(program.points[p][:3, 3]) for p in names]
        return min(s), max(s)

    out = {mm.name: span([machine_job(p, mm.name, n) for p in ("mc_fixture", "mc_approach")])
           for mm in cmap.machines}
    out[conveyor] = span(["pick"])
    for pm in cmap.pallets:
        out[pm.name] = span([f"slot{k}" for k in range(len(cmap.slot_sites))])
    return out


def _check_approaches_clear(scenario: Scenario, cmap: CellMap, points: dict[str, np.ndarray],
                            zones: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
    """Each machine's approach point must be outside every machine's robot zone: the robot waits
    there with the door closing, and the machine closes its door only with the robot clear.

    A zone is the world-axis box around a machine's enclosure, so a machine turned off the world
    axes gets a larger box, which can swallow its approach point; the cell would then stop at
    `robot_clear`. Said at build, naming the key, instead.
    """
    n = len(cmap.machines)
    for mmap in cmap.machines:
        key = scenario.machine_key(mmap.name)
        p = points[machine_job("mc_approach", mmap.name, n)][:3, 3]
        for other, (lo, hi) in zones.items():
            if np.all(p >= lo) and np.all(p <= hi):
                raise ScenarioError(
                    f"{scenario.source or scenario.name}: {key}.approach_clearance_m: the approach "
                    f"point of {mmap.name} at {np.round(p, 3).tolist()} lies inside the robot zone "
                    f"of {other} (world box {np.round(lo, 3).tolist()} .. "
                    f"{np.round(hi, 3).tolist()}); expected it clear: raise the clearance, or turn "
                    "the machine to a multiple of 90 degrees (zones are boxes along the world axes)")


def _machine_points(m: mujoco.MjModel, data: mujoco.MjData, mmap: MachineMap, clearance_m: float,
                    half: np.ndarray, grip: np.ndarray, gripper: str, yaw_to,
                    seat_gap_m: float = SEAT_GAP_M) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """World positions of one machine's fixture seat, the point above it and the approach point
    outside its door (all at the carry height but the seat), and the tool yaw there."""
    fixture = data.site_xpos[mmap.fixture_site].copy()
    door = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{mmap.name}/door")
    mc_x = data.site_xmat[mmap.fixture_site].reshape(3, 3)[:, 0]   # out through the door
    door_plane = float((data.xpos[door] - fixture) @ mc_x)
    approach = fixture + mc_x * (door_plane + clearance_m)
    mc_R = data.site_xmat[mmap.fixture_site].reshape(3, 3)
    # The part is set against the fixed jaw (machine -y), not centred on the fixture site
    # (models/machining_centre/README.md); fingers close along the machine's x, clear of the jaws.
    jaw_y = FIXED_JAW_FACE_Y_M + half[1] + JAW_CLEARANCE_M
    press = seat_gap_m / 2 if gripper == "vacuum" else seat_gap_m   # a cup is stiff
    seat = fixture + mc_R[:, 1] * jaw_y + [0, 0, half[2] + press] + grip
    carry_z = seat[2] + 2 * half[2] + CARRY_CLEARANCE_M
    yaw = _facing(float(np.arctan2(mc_R[1, 1], mc_R[0, 1])), yaw_to(fixture))
    return (seat, np.array([seat[0], seat[1], carry_z]),
            np.array([approach[0], approach[1], carry_z]), yaw)


def _jobs(scenario: Scenario, n_slots: int, machines: list[str]) -> dict[str, Job]:
    move = scenario.robot.motion                 # "joint" or "slew" between stations
    double = scenario.gripper.kind == "double"
    raw, done = ("gA", "gB") if double else ("gA", "gA")
    jobs = [
        Job("home", (Move(move, "home"),), raw),
        Job("pick", (Move(move, "pick_above"), Move("linear", "pick")), raw),
        Job("pick_retract", (Move("linear", "pick_above"),), raw),
    ]
    n = len(machines)
    for mc in machines:
        fixture, above, approach = (machine_job(p, mc, n)
                                    for p in ("mc_fixture", "mc_above", "mc_approach"))
        jobs += [
            Job(machine_job("wait_machine", mc, n), (Move(move, approach),), done),
            Job(machine_job("load", mc, n), (Move(move, approach), Move("linear", above),
                                             Move("linear", fixture)), raw),
            Job(machine_job("load_retract", mc, n), (Move("linear", above),
                                                     Move("linear", approach)), raw),
            Job(machine_job("unload", mc, n), (Move(move, approach), Move("linear", above),
                                               Move("linear", fixture)), done),
            Job(machine_job("unload_retract", mc, n), (Move("linear", above),
                                                       Move("linear", approach)), done),
        ]
    for k in range(n_slots):
        jobs.append(Job(f"place.{k}", (Move(move, f"slot{k}_above"), Move("linear", f"slot{k}")), done))
        jobs.append(Job(f"place_retract.{k}", (Move("linear", f"slot{k}_above"),), done))
    return {j.name: j for j in jobs}


def _track_first(jobs: dict[str, Job]) -> dict[str, Job]:
    """Each joint move of a robot on a track split in two: the track alone to the point's track
    position, then the arm (rail.coordinated = false)."""
    out = {}
    for name, job in jobs.items():
        moves: list[Move] = []
        for mv in job.moves:
            if mv.kind != "linear":
                moves.append(Move("track", mv.point, mv.speed))
            moves.append(mv)
        out[name] = Job(job.name, tuple(moves), job.tool)
    return out


# Reference posture for teaching (rad, beside J1 facing the station): upper arm near vertical,
# forearm forward, wrist straight; weights favour keeping the arm configuration (J1-J3) over the
# wrist. This is the configuration data an industrial robot stores with a taught point.
REF_POSTURE = np.array([0.0, 0.3, 0.3, 0.0, 1.0, 0.0])
REF_WEIGHTS = np.array([3.0, 2.0, 2.0, 1.0, 0.5, 0.2])


def _teach(jobs: dict[str, Job], robot: DHRobot, tools: dict[str, np.ndarray],
           points: dict[str, np.ndarray], keys: dict[str, str], scenario: Scenario,
           ref: np.ndarray = REF_POSTURE) -> dict[str, Job]:
    """Teach every Cartesian point of every job as a joint vector `<point>@<tool>`.

    Of the IK solutions within the joint limits (for the pose and for the pose turned half a turn
    about the tool axis: the fingers are symmetric) the one nearest the reference posture facing
    the point is taught, so all moves between stations keep one arm configuration. A point with
    no solution is an error naming its scenario key.
    """
    out = {}
    base = robot.base
    for name, job in jobs.items():
        r = robot.with_tool(tools[job.tool])
        moves = []
        prev = None
        for mv in job.moves:
            target = points[mv.point]
            if target.shape == (4, 4):
                alias = f"{mv.point}@{job.tool}"
                if alias not in points:
                    # A straight line continues the configuration it starts from.
                    near = prev if mv.kind == "linear" else None
                    points[alias] = _taught(r, target, base, scenario, mv.point, job, keys, near,
                                            ref)
                    keys[alias] = keys[mv.point]
                mv = Move(mv.kind, alias, mv.speed)
            prev = points[mv.point]
            moves.append(mv)
        out[name] = Job(job.name, tuple(moves), job.tool)
    return out


def _taught(r: DHRobot, target: np.ndarray, base: np.ndarray, scenario: Scenario, point: str,
            job: Job, keys: dict[str, str], near: np.ndarray | None = None,
            posture: np.ndarray = REF_POSTURE) -> np.ndarray:
    ref = np.array(posture, dtype=float)
    weights = REF_WEIGHTS
    if isinstance(r, TrackRobot):     # taught at the station's track position (a line: the start's)
        s = float(near[0]) if near is not None else r.track_position(target[:3, 3])
        p_base = np.linalg.inv(r.arm_at(s).base) @ target[:, 3]
        ref = np.concatenate([[s], ref])
        ref[1] = np.arctan2(p_base[1], p_base[0]) - r.links[1].offset
        weights = np.concatenate([[1.0], REF_WEIGHTS])
    elif not r.links[0].prismatic:      # J1 turned to face the point
        p_base = np.linalg.inv(base) @ target[:, 3]
        ref[0] = np.arctan2(p_base[1], p_base[0]) - r.links[0].offset
    candidates, last_error = [], None
    for turn in (0.0, np.pi):
        try:
            candidates += r.ik(target @ pose(rot_z(turn), [0.0, 0.0, 0.0]), q_near=ref)
        except UnreachableError as exc:
            last_error = exc
    if not candidates:
        raise ScenarioError(
            f"{scenario.source or scenario.name}: {keys[point]}: point '{point}' of job "
            f"'{job.name}' ({job.tool}) is out of reach of {scenario.robot.name} "
            f"({scenario.robot.kind}, {reach_text(scenario.robot.kind)}): {last_error}")
    if near is not None:
        cost = [float(np.sum((q - near) ** 2)) for q in candidates]
    else:
        cost = [float(np.sum(weights * _wrap(q - ref) ** 2)) for q in candidates]
    return np.asarray(candidates[int(np.argmin(cost))], dtype=float)


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def _machine_zone(cmap: CellMap, data: mujoco.MjData, machine: str) -> tuple[np.ndarray, np.ndarray]:
    """World box of the machine's robot zone (the robot is 'clear' of the machine outside it)."""
    body = mujoco.mj_name2id(cmap.model, mujoco.mjtObj.mjOBJ_BODY, f"{machine}/machining_centre")
    R, p = data.xmat[body].reshape(3, 3), data.xpos[body]
    corners = np.array([[x, y, z] for x in (ZONE_LOCAL_LO[0], ZONE_LOCAL_HI[0])
                        for y in (ZONE_LOCAL_LO[1], ZONE_LOCAL_HI[1])
                        for z in (ZONE_LOCAL_LO[2], ZONE_LOCAL_HI[2])])
    world = corners @ R.T + p
    return world.min(axis=0), world.max(axis=0)


def conveyor_zone(data: mujoco.MjData, cmap: CellMap) -> tuple[np.ndarray, np.ndarray]:
    """World box of the shared zone at the conveyor's pick position (robots share it by request
    and grant: one picks while the others wait outside)."""
    p = data.site_xpos[cmap.pick_site]
    h = CONVEYOR_ZONE_HALF_XY_M
    return (np.array([p[0] - h, p[1] - h, 0.0]),
            np.array([p[0] + h, p[1] + h, CONVEYOR_ZONE_TOP_M]))

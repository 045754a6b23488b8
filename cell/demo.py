"""`workcell robot demo`: arm6 alone runs a small taught program and says what it did.

The robot of models/arm6/scene.xml (world frame = base frame) is driven by the cell's robot job
executor, `controllers.robot.RobotController`, exactly as in the cell: a PLC scan every 10 ms
starts the job and reads busy / done / fault, the path update at 250 Hz turns the planned
trajectory into servo setpoints, MuJoCo steps the position servos in between. The program: from
home, over two stations in front of the robot, down to each and back up through its via point,
then home; every move of the chosen motion type ("slew" | "joint" | "linear"). For each move the
demo prints the planned time, the simulated time (until the controller finds the joints in
position), the peak TCP speed planned (DH Jacobian along the trajectory) and measured at the
`tcp` site of the simulation (MuJoCo's site velocity, not the setpoint), and the final TCP
position error against the taught point.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from cell.errors import CellError
from cell.kinematics import arm6_robot
from cell.kinematics.arm6 import load_arm6
from cell.kinematics.transforms import rotx, trans
from cell.paths import MODELS_DIR, model_path
from cell.signals import SignalImage
from controllers.robot import RobotController
from controllers.robot_jobs import MOVE_KINDS, Job, Move

SCENE = model_path("arm6", "scene.xml")
SCAN_S = 0.010          # PLC scan, s (the scenario default)
PATH_RATE_HZ = 250.0    # robot path-update rate, Hz (issue 2 default)
TCP_SPEED_MPS = 1.0     # straight-line TCP speed limit, m/s (scenario default)
TCP_ACCEL_MPS2 = 4.0    # straight-line TCP acceleration limit, m/s^2 (scenario default)
DEMO_TIMEOUT_S = 60.0   # simulated time allowed for the whole program, s

# Stations in the base frame, m: two part positions 0.55 m in front of the robot, 0.25 m either
# side of its x axis, 0.20 m above the base (0.65 m above the floor of scene.xml), each with a
# via point 0.15 m above it. The TCP points straight down (tool z = -base z).
STATIONS_M = {"a": (0.55, -0.25, 0.20), "b": (0.55, 0.25, 0.20)}
VIA_HEIGHT_M = 0.15
PROGRAM = ("above_a", "a", "above_a", "above_b", "b", "above_b", "home")


@dataclass(frozen=True)
class MoveResult:
    """What one move of the demo did."""
    move: str
    planned_s: float
    simulated_s: float
    planned_peak_tcp_mps: float    # from the trajectory and the DH Jacobian, at full rate
    peak_tcp_mps: float            # measured at the tcp site of the simulation
    error_m: float


def taught_points(home: np.ndarray) -> dict[str, np.ndarray]:
    """home (joints, rad) and each station and via point as a pose world_T_tcp."""
    points: dict[str, np.ndarray] = {"home": np.asarray(home, dtype=float)}
    down = rotx(np.pi)
    for name, (x, y, z) in STATIONS_M.items():
        points[name] = trans(x, y, z) @ down
        points[f"above_{name}"] = trans(x, y, z + VIA_HEIGHT_M) @ down
    return points


def run_demo(motion: str) -> tuple[list[MoveResult], float]:
    """Run the program with every move of type `motion`; per-move results and total sim time."""
    if motion not in MOVE_KINDS:
        raise CellError(f"robot demo: motion {motion!r} is not one of {', '.join(MOVE_KINDS)}")
    model = mujoco.MjModel.from_xml_path(str(SCENE))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    arm, spec = arm6_robot(), load_arm6()
    points = taught_points(data.qpos[:6].copy())
    job = Job("demo", tuple(Move(motion, p) for p in PROGRAM))
    rc = RobotController("r1", arm, spec.vmax, spec.amax, points, {"demo": job},
                         tcp_speed_mps=TCP_SPEED_MPS, tcp_accel_mps2=TCP_ACCEL_MPS2,
                         path_rate_hz=PATH_RATE_HZ, q_initial=data.qpos[:6].copy())
    img = SignalImage()
    rc.declare(img)
    img["r1.job"] = "demo"
    img["r1.start"] = True
    dt = model.opt.timestep
    n_scan, n_path = round(SCAN_S / dt), round(1.0 / PATH_RATE_HZ / dt)
    tcp = model.site("tcp").id
    vel = np.zeros(6)
    index, t_move, peak = 0, 0.0, 0.0
    results: list[MoveResult] = []
    planned: list[tuple[float, float]] = []   # (duration s, peak TCP speed m/s) per move
    step = 0
    while data.time < DEMO_TIMEOUT_S:
        if step % n_scan == 0:
            img.set_time(data.time)
            rc.scan(data.time, img)
            if not planned and rc.plans:
                planned = [(p.trajectory.duration, p.peak_tcp_speed_mps) for p in rc.plans]
            if img["r1.fault"]:
                raise CellError(f"robot demo: the robot faulted: {img['r1.fault_reason']}")
        if step % n_path == 0:
            data.ctrl[:6] = rc.servo(data.time, data.qpos[:6].copy())
            now = len(PROGRAM) if not rc.busy else rc.move_index
            while index < min(now, len(PROGRAM)):     # move `index` is in position
                results.append(_result(rc, points, PROGRAM[index], motion, planned[index],
                                       data.time - t_move, peak, data.site_xpos[tcp]))
                index, t_move, peak = index + 1, data.time, 0.0
            if index >= len(PROGRAM):
                break
        mujoco.mj_step(model, data)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, tcp, vel, 0)
        peak = max(peak, float(np.linalg.norm(vel[3:])))
        step += 1
    else:
        raise CellError(f"robot demo: the program did not finish within {DEMO_TIMEOUT_S:g} s")
    return results, float(data.time)


def _result(rc: RobotController, points: dict[str, np.ndarray], point: str, motion: str,
            planned: tuple[float, float], simulated_s: float, peak: float,
            tcp_xyz: np.ndarray) -> MoveResult:
    target = points[point]
    goal = rc.robot.fk(target)[:3, 3] if target.shape == (6,) else target[:3, 3]
    return MoveResult(f"{motion} {point}", planned[0], simulated_s, planned[1], peak,
                      float(np.linalg.norm(tcp_xyz - goal)))


def robot_demo(motion: str = "joint") -> str:
    """Run the demo program and describe each move (see the module docstring)."""
    results, t_end = run_demo(motion)
    program = " -> ".join(("home", *PROGRAM))
    lines = [f"arm6 ({SCENE.relative_to(MODELS_DIR.parent)}): program {program}, {motion} moves, "
             f"PLC scan {SCAN_S * 1000:g} ms, path rate {PATH_RATE_HZ:g} Hz",
             f"{'move':<18}{'planned s':>10}{'simulated s':>13}{'planned peak TCP m/s':>22}"
             f"{'measured peak TCP m/s':>23}{'final error mm':>16}"]
    for r in results:
        lines.append(f"{r.move:<18}{r.planned_s:>10.3f}{r.simulated_s:>13.3f}"
                     f"{r.planned_peak_tcp_mps:>22.3f}{r.peak_tcp_mps:>23.3f}"
                     f"{r.error_m * 1000:>16.3f}")
    planned = sum(r.planned_s for r in results)
    lines.append(f"program: {planned:.3f} s planned, {t_end:.3f} s simulated (the servos settle "
                 "into the in-position band at the end of every move)")
    return "\n".join(lines)

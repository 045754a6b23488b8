"""A bench for the continuous-transfer pieces: a running belt, arm6 robots beside it (on a
pedestal, or on a rail parallel to the belt), plate parts riding the belt, a PLC loop.

Built here, not from a scenario, so the belt block, sync sensor, tracking servo, station and
probe are tested on their own against MuJoCo; the in-line cell's scenarios test them composed.
Geometry: the belt runs along world +x, centre line y = 0, surface z = BELT_TOP_M; the sync eye
at x = SYNC_M; robots stand at y = -ROBOT_Y_M facing the belt.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from cell.build.frames import yaw_quat
from cell.devices import attach_device
from cell.devices.rail import build_rail
from cell.kinematics.arm6 import arm6_robot
from cell.kinematics.track import TrackRobot
from cell.paths import model_path
from cell.signals import SignalImage
from cell.sim.blocks.tracking_belt import TrackingBeltIO
from cell.sim.tracking_probe import TrackingProbe
from controllers.belt_estimate import BeltEstimate
from controllers.tracking_path import WorkPath
from controllers.tracking_servo import BeltFrame, TrackingServo, tcp_down
from controllers.tracking_station import TrackingStation
from controllers.tracking_window import TrackingWindow

BELT_TOP_M = 0.80
BELT_HALF_WIDTH_M = 0.20
BELT_X_M = (-6.0, 6.0)
SYNC_M = -0.8
ROBOT_Y_M = 0.65
PEDESTAL_Z_M = 0.45
PART_HALF_M = (0.15, 0.10, 0.015)
PART_MASS_KG = 2.0
TORCH_M = 0.15
SEAM = np.array([[-0.10, 0.0, 0.015], [0.10, 0.0, 0.015]])
DT_S, SCAN_S, PATH_HZ = 0.002, 0.010, 250.0
RAIL_LENGTH_M = 2.0
RAIL_CARRIAGE_M = 0.45


@dataclass
class BenchStation:
    name: str
    x_m: float
    window: TrackingWindow
    process_speed_mps: float = 0.10
    approach_m: float = 0.05


@dataclass
class Bench:
    m: mujoco.MjModel
    d: mujoco.MjData
    belt: TrackingBeltIO
    image: SignalImage
    stations: list[TrackingStation]
    servos: list[TrackingServo]
    probes: list[TrackingProbe]
    parts: list[int]
    act: list[list[int]]
    qadr: list[list[int]]
    steps: int = 0
    on_scan: list = field(default_factory=list)

    def run(self, until_s: float) -> None:
        n_scan, n_path = round(SCAN_S / DT_S), round(1 / PATH_HZ / DT_S)
        m, d = self.m, self.d
        while d.time < until_s - 1e-12:
            t = float(d.time)
            if self.steps % n_scan == 0:
                self.image.set_time(t)
                self.belt.read(t, self.image)
                for st in self.stations:
                    st.scan(t, self.image)
                for p in self.probes:
                    p.sample(t)
                for hook in self.on_scan:
                    hook(self, t)
            if self.steps % n_path == 0:
                for servo, act, qadr in zip(self.servos, self.act, self.qadr):
                    d.ctrl[act] = servo.servo(t, d.qpos[qadr])
            mujoco.mj_step(m, d)
            self.steps += 1


def _tool() -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = TORCH_M
    return T


def build_bench(stations: list[BenchStation], *, speed_mps: float, pitch_m: float,
                n_parts: int, baseline: str = "stationary", resolution_m: float = 1e-4,
                sync_tolerance_m: float = 0.001, first_part_x_m: float = -1.2) -> Bench:
    spec = mujoco.MjSpec()
    spec.option.timestep = DT_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[10, 10, 0.1])
    length = BELT_X_M[1] - BELT_X_M[0]
    belt = spec.worldbody.add_geom(name="belt", type=mujoco.mjtGeom.mjGEOM_BOX,
                                   pos=[sum(BELT_X_M) / 2, 0, BELT_TOP_M - 0.01],
                                   size=[length / 2, BELT_HALF_WIDTH_M, 0.01],
                                   friction=[0.8, 0.005, 0.0001], priority=1)
    belt.surfacevel = [speed_mps, 0, 0, 0, 0, 0]   # compiled in: MuJoCo drives contacts only then
    robots = []
    for k, st in enumerate(stations):
        if baseline == "moving":
            rail_x = st.x_m - 0.5
            rail = build_rail(RAIL_LENGTH_M, RAIL_CARRIAGE_M)
            attach_device(spec, rail, f"{st.name}rail/", pos=(rail_x, -ROBOT_Y_M, 0.0))
            carriage = spec.body(f"{st.name}rail/carriage")
            arm = mujoco.MjSpec.from_file(str(model_path("arm6", "arm6.xml")))
            attach_device(spec, arm, f"r{k}/", body=carriage, pos=(0, 0, RAIL_CARRIAGE_M),
                          quat=tuple(yaw_quat(np.pi / 2)))
        else:
            arm = mujoco.MjSpec.from_file(str(model_path("arm6", "arm6.xml")))
            attach_device(spec, arm, f"r{k}/", pos=(st.x_m, -ROBOT_Y_M, PEDESTAL_Z_M),
                          quat=tuple(yaw_quat(np.pi / 2)))
        link6 = spec.body(f"r{k}/link6")
        flange = spec.site(f"r{k}/flange")
        link6.add_site(name=f"r{k}/torch_tcp", pos=[flange.pos[0], flange.pos[1],
                                                    flange.pos[2] + TORCH_M])
    parts = []
    for i in range(n_parts):
        body = spec.worldbody.add_body(name=f"part{i}", pos=[first_part_x_m - i * pitch_m, 0.0,
                                                            BELT_TOP_M + PART_HALF_M[2]])
        body.add_freejoint()
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=list(PART_HALF_M), mass=PART_MASS_KG,
                      friction=[0.8, 0.005, 0.0001])
    m = spec.compile()
    d = mujoco.MjData(m)
    parts = [m.body(f"part{i}").id for i in range(n_parts)]
    belt_io = TrackingBeltIO("tf1", m, d, belt_geoms=(m.geom("belt").id,), speed_mps=speed_mps,
                             encoder_resolution_m=resolution_m, world_x_dir=[1, 0, 0],
                             eye_origin=[SYNC_M, 0, BELT_TOP_M], half_width_m=BELT_HALF_WIDTH_M)
    image = SignalImage()
    belt_io.declare(image)
    estimate = BeltEstimate(resolution_m)
    frame = BeltFrame(np.array([0.0, 0.0, BELT_TOP_M + PART_HALF_M[2]]), np.array([1.0, 0, 0]),
                      np.eye(3))
    stations_c, servos, probes, acts, qadrs = [], [], [], [], []
    for k, st in enumerate(stations):
        base = np.eye(4)
        base[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
        if baseline == "moving":
            arm_base = base.copy()
            arm_base[:3, 3] = [st.x_m - 0.5, -ROBOT_Y_M, RAIL_CARRIAGE_M]
            arm = arm6_robot(base=arm_base, tool=_tool())
            robot = TrackRobot.on_track(arm, [1, 0, 0], (0.0, RAIL_LENGTH_M), name=f"r{k}")
        else:
            base[:3, 3] = [st.x_m, -ROBOT_Y_M, PEDESTAL_Z_M]
            robot = arm6_robot(base=base, tool=_tool())
        path = WorkPath(SEAM, approach_m=st.approach_m, process_speed_mps=st.process_speed_mps,
                        approach_speed_mps=0.5, accel_mps2=2.0)
        home = np.eye(4)
        home[:3, :3] = tcp_down()
        home[:3, 3] = frame.world_p(st.x_m + st.window.start_m, path.approach_point + [0, 0, 0.1])
        q_near = np.array([0.0, 0.3, 0.3, 0.0, 0.9, 0.0])
        if baseline == "moving":
            q_home = robot.ik(home, q_near=np.concatenate([[0.5], q_near]))[0]
        else:
            q_home = robot.ik(home, q_near=q_near)[0]
        servo = TrackingServo(f"r{k}", robot, q_home, path, frame, estimate,
                              part_R_tcp=tcp_down(), tcp_speed_mps=1.0, path_rate_hz=PATH_HZ,
                              baseline=baseline)
        u_latch = SYNC_M - PART_HALF_M[0] + 0.5 * speed_mps * SCAN_S
        station = TrackingStation(st.name, "tf1", st.x_m, st.window, servo, estimate, u_latch,
                                  owns_estimate=(k == 0))
        station.declare(image)
        names = ([f"{st.name}rail/track"] if baseline == "moving" else []) + \
            [f"r{k}/joint{j}" for j in range(1, 7)]
        acts.append([m.actuator(n.replace("joint", "act")).id if "joint" in n
                     else m.actuator(n).id for n in names])
        qadrs.append([int(m.jnt_qposadr[m.joint(n).id]) for n in names])
        d.qpos[qadrs[-1]] = q_home
        d.ctrl[acts[-1]] = q_home
        probes.append(TrackingProbe(m, d, m.site(f"r{k}/torch_tcp").id, servo,
                                    lambda i, parts=parts: parts[i], sync_tolerance_m))
        stations_c.append(station)
        servos.append(servo)
    mujoco.mj_forward(m, d)
    return Bench(m, d, belt_io, image, stations_c, servos, probes, parts, acts, qadrs)

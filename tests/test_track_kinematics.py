"""The seven-axis robot on a floor track (cell.kinematics.track) against MuJoCo's own kinematics.

A bare model of the rail device with arm6 on its carriage, as the mobile layout assembles it
(cell.build.assemble), at several directions of travel and arm yaws: the TrackRobot's FK against
the `flange` site at seeded random seven-joint configurations, its Jacobian against mj_jacSite,
and the IK (arm6's closed form at a track position) back to the configuration it came from.
"""

from __future__ import annotations

import functools

import mujoco
import numpy as np
import pytest

from cell.build.assemble import _add_rail, _add_robot
from cell.build.cellmap import site_pose
from cell.build.program import robot_base
from cell.errors import UnreachableError
from cell.kinematics.robot_kinds import kind_robot
from cell.kinematics.track import TrackRobot
from cell.scenario import RailSpec, RobotSpec

# (rail yaw, arm base yaw) in degrees: along x, at an angle, the arm turned on the carriage.
LAYOUTS = [(0.0, 0.0), (30.0, 120.0), (-90.0, 45.0)]
N_CONFIGS = 12


class _Names:
    """What robot_base needs of a CellMap: the model."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model


@functools.cache
def _model(rail_yaw: float, arm_yaw: float):
    spec = mujoco.MjSpec()
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST   # as the arm's model
    rail = RailSpec(start_xy=(0.4, -0.2), yaw_deg=rail_yaw, length_m=2.5, carriage_height_m=0.5)
    carriage = _add_rail(spec, rail)
    _add_robot(spec, RobotSpec(base_yaw_deg=arm_yaw, pedestal=False), "parallel", carriage,
               rail_yaw)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    arm = kind_robot("arm6", world_T_mount=robot_base(_Names(model), data, "r1", "arm6"))
    carriage_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "tr1/carriage")
    robot = TrackRobot.on_track(arm, data.xmat[carriage_id].reshape(3, 3)[:, 0], (0.0, 2.5))
    qadr = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]
            for j in ["tr1/track"] + [f"r1/joint{i}" for i in range(1, 7)]]
    dof = [model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j)]
           for j in ["tr1/track"] + [f"r1/joint{i}" for i in range(1, 7)]]
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "r1/flange")
    return model, data, robot, np.array(qadr), np.array(dof), site


def _configs(robot: TrackRobot, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(N_CONFIGS, robot.n))


@pytest.mark.parametrize("rail_yaw, arm_yaw", LAYOUTS)
def test_fk_matches_mujoco_flange(rail_yaw: float, arm_yaw: float) -> None:
    model, data, robot, qadr, _, site = _model(rail_yaw, arm_yaw)
    for q in _configs(robot, 7):
        data.qpos[qadr] = q
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(robot.fk(q), site_pose(data, site), atol=1e-9)


@pytest.mark.parametrize("rail_yaw, arm_yaw", LAYOUTS)
def test_track_moves_the_base_along_the_rail(rail_yaw: float, arm_yaw: float) -> None:
    """The first Jacobian column is the travel direction (a prismatic axis: [d; 0])."""
    _, _, robot, _, _, _ = _model(rail_yaw, arm_yaw)
    d = np.array([np.cos(np.radians(rail_yaw)), np.sin(np.radians(rail_yaw)), 0.0])
    J = robot.jacobian(_configs(robot, 3)[0])
    np.testing.assert_allclose(J[:, 0], np.concatenate([d, np.zeros(3)]), atol=1e-12)


@pytest.mark.parametrize("rail_yaw, arm_yaw", LAYOUTS)
def test_jacobian_matches_mj_jacsite(rail_yaw: float, arm_yaw: float) -> None:
    model, data, robot, qadr, dof, site = _model(rail_yaw, arm_yaw)
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for q in _configs(robot, 11)[:5]:
        data.qpos[qadr] = q
        mujoco.mj_forward(model, data)
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        np.testing.assert_allclose(robot.jacobian(q), np.vstack([jacp[:, dof], jacr[:, dof]]),
                                   atol=1e-9)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_ik_round_trip_at_the_track_position(seed: int) -> None:
    """IK of fk(q) near q gives q back (track position q[0] kept); without q_near the track
    goes to the target's projection on the travel, clipped, and the pose is reached there
    (where the arm's limits allow it from that position)."""
    _, _, robot, _, _, _ = _model(30.0, 120.0)
    reached = 0
    for q in _configs(robot, seed)[:6]:
        T = robot.fk(q)
        sols = robot.ik(T, q_near=q)
        assert sols, "a pose from FK within the limits must have a solution"
        np.testing.assert_allclose(sols[0], q, atol=1e-7)
        try:
            free = robot.ik(T)
        except UnreachableError:
            continue
        reached += 1
        for sol in free:
            np.testing.assert_allclose(robot.fk(sol), T, atol=1e-9)
            assert sol[0] == pytest.approx(robot.track_position(T[:3, 3]))
    assert reached >= 2


def test_track_position_is_the_projection_clipped_to_the_travel() -> None:
    _, _, robot, _, _, _ = _model(0.0, 0.0)
    start = robot.base[:3, 3]
    assert robot.track_position(start + [1.2, 0.7, 0.3]) == pytest.approx(1.2)
    assert robot.track_position(start + [-0.5, 0.0, 0.0]) == 0.0
    assert robot.track_position(start + [9.0, 0.0, 0.0]) == 2.5


@pytest.mark.parametrize("rail_yaw, arm_yaw", LAYOUTS)
def test_mount_at_is_the_arm_base_body_on_the_carriage(rail_yaw: float, arm_yaw: float) -> None:
    model, data, robot, qadr, _, _ = _model(rail_yaw, arm_yaw)
    q = np.zeros(robot.n)
    q[0] = 1.7
    data.qpos[qadr] = q
    mujoco.mj_kinematics(model, data)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "r1/arm6")
    world_T_body = np.eye(4)
    world_T_body[:3, :3] = data.xmat[body].reshape(3, 3)
    world_T_body[:3, 3] = data.xpos[body]
    np.testing.assert_allclose(robot.mount_at(1.7, 0.0), world_T_body, atol=1e-12)

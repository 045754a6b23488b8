"""DHRobot forward kinematics and Jacobian against the DH product and central finite differences."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from kinematics_cases import BASE, TOOL
from kinematics_cases import ROBOTS as TABLES

from cell.errors import ModelError
from cell.kinematics import DHLink, DHRobot, arm6_robot, load_arm6, rotation_log
from cell.kinematics.arm6 import DH_TOML
from cell.kinematics.arm_types import planar2_arm, puma560

H = 1e-6  # finite-difference step (rad or m): truncation ~h^2, rounding ~1e-16/h
ROBOTS = {name: TABLES[name] for name in ("arm6", "puma560", "cylindrical", "spherical")}


def _random_q(robot: DHRobot, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    if robot.qlim is None:
        return rng.uniform(-math.pi, math.pi, robot.n)
    return rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])


def _dh_matrix(d: float, a: float, alpha: float, theta: float) -> np.ndarray:
    """The notes' A_i^{i-1} written element by element."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]]
    )


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", range(5))
def test_fk_is_base_times_dh_product_times_tool(name: str, seed: int) -> None:
    robot = ROBOTS[name]()
    q = _random_q(robot, seed)
    T = robot.base.copy()
    for link, qi in zip(robot.links, q):
        if link.prismatic:
            T = T @ _dh_matrix(link.d + qi, link.a, link.alpha, link.offset)
        else:
            T = T @ _dh_matrix(link.d, link.a, link.alpha, qi + link.offset)
    np.testing.assert_allclose(robot.fk(q), T @ robot.tool, atol=1e-14)
    frames = robot.fk_all(q)
    assert frames.shape == (robot.n + 1, 4, 4)
    np.testing.assert_array_equal(frames[0], robot.base)
    np.testing.assert_allclose(frames[-1] @ robot.tool, robot.fk(q), atol=1e-14)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", range(5))
def test_jacobian_matches_central_differences(name: str, seed: int) -> None:
    robot = ROBOTS[name]()
    q = _random_q(robot, 100 + seed)
    J_fd = np.empty((6, robot.n))
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = H
        Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
        J_fd[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * H)
        J_fd[3:, i] = rotation_log(Tp[:3, :3] @ Tm[:3, :3].T) / (2 * H)
    np.testing.assert_allclose(robot.jacobian(q), J_fd, atol=1e-8)


def test_with_tool_and_with_base_copy_and_compose() -> None:
    robot = arm6_robot()
    q = _random_q(robot, 7)
    moved = robot.with_base(BASE).with_tool(TOOL)
    np.testing.assert_allclose(moved.fk(q), BASE @ robot.fk(q) @ TOOL, atol=1e-14)
    np.testing.assert_array_equal(robot.base, np.eye(4))
    np.testing.assert_array_equal(robot.tool, np.eye(4))


def test_link_transform_matches_robot_link_stack() -> None:
    robot = puma560()
    q = _random_q(robot, 3)
    stack = robot.link_transforms(q)
    for i, link in enumerate(robot.links):
        np.testing.assert_allclose(stack[i], link.transform(q[i]), atol=1e-15)


@pytest.mark.parametrize("th2", [-2.5, -1.0, -0.1, 0.0, 0.4, 1.3, 3.0])
def test_manipulability_of_two_link_arm_is_l1_l2_sin_th2(th2: float) -> None:
    L1, L2 = 0.7, 0.45
    robot = planar2_arm(L1, L2)
    w = robot.manipulability(np.array([0.3, th2]), axes=(0, 1))
    assert w == pytest.approx(abs(L1 * L2 * math.sin(th2)), abs=1e-14)


def test_arm6_wrist_singularity_at_q5_zero() -> None:
    robot = arm6_robot()
    q = np.array([0.3, -0.4, 0.6, 0.8, 0.0, -0.5])
    assert robot.is_singular(q)
    assert robot.manipulability(q) < 1e-12
    q[4] = 0.3
    assert not robot.is_singular(q)
    assert robot.singularity_measure(q) > 1e-2


def test_arm6_elbow_stretched_is_singular() -> None:
    robot = arm6_robot()
    a2, a3, d4 = robot.links[1].a, robot.links[2].a, robot.links[3].d
    # Upper arm and the elbow-to-wrist segment collinear: theta3 = atan2(-d4, a3) for alpha3 = -90 deg.
    q3 = math.atan2(-d4, a3) - robot.links[2].offset
    q = np.array([0.2, 0.3, q3, 0.5, 0.7, 0.1])
    frames = robot.fk_all(q)
    shoulder_to_wrist = np.linalg.norm(frames[4, :3, 3] - frames[1, :3, 3])
    assert shoulder_to_wrist == pytest.approx(a2 + math.hypot(a3, d4), abs=1e-12)
    assert robot.is_singular(q)
    q[2] += 0.3
    assert not robot.is_singular(q)


def test_within_limits_and_clip() -> None:
    robot = arm6_robot()
    q = robot.qlim.mean(axis=1)
    assert robot.within_limits(q)
    q[1] = robot.qlim[1, 1] + 1e-3
    assert not robot.within_limits(q)
    assert robot.within_limits(robot.clip_to_limits(q))
    assert arm6_robot().with_qlim(None).within_limits(np.full(6, 100.0))


def test_arm6_spec_matches_dh_toml_in_si_units() -> None:
    data = tomllib.loads(DH_TOML.read_text())
    spec = load_arm6()
    deg = math.pi / 180
    for i, row in enumerate(data["link"]):
        link = spec.links[i]
        assert (link.d, link.a) == (row["d"], row["a"])
        assert link.alpha == pytest.approx(row["alpha_deg"] * deg, abs=1e-15)
        assert link.offset == pytest.approx(row["offset_deg"] * deg, abs=1e-15)
        np.testing.assert_allclose(spec.qlim[i], np.array(row["qlim_deg"]) * deg, atol=1e-15)
        assert spec.vmax[i] == pytest.approx(row["vmax_deg_s"] * deg)
        assert spec.amax[i] == pytest.approx(row["amax_deg_s2"] * deg)
        assert spec.torque[i] == row["torque_nm"]
    assert spec.name == data["name"]
    np.testing.assert_array_equal(arm6_robot().qlim, spec.qlim)


def test_missing_dh_table_names_the_file(tmp_path) -> None:
    path = tmp_path / "absent.toml"
    with pytest.raises(ModelError, match="absent.toml"):
        load_arm6(path)


def test_unknown_key_in_dh_table_is_named(tmp_path) -> None:
    text = DH_TOML.read_text().replace("torque_nm = 300.0", "torque_nm = 300.0\nmass_kg = 3.0", 1)
    path = tmp_path / "dh.toml"
    path.write_text(text)
    with pytest.raises(ModelError, match=r"link\[0\].*mass_kg"):
        load_arm6(path)


def test_prismatic_link_uses_offset_as_fixed_theta() -> None:
    link = DHLink(d=0.1, a=0.2, alpha=0.3, offset=0.4, prismatic=True)
    np.testing.assert_allclose(link.transform(0.5), _dh_matrix(0.6, 0.2, 0.3, 0.4), atol=1e-15)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_fk_many_equals_fk_row_by_row(name: str) -> None:
    robot = ROBOTS[name]()
    qs = np.stack([_random_q(robot, 500 + k) for k in range(40)])
    np.testing.assert_allclose(robot.fk_many(qs), np.stack([robot.fk(q) for q in qs]), atol=1e-14)

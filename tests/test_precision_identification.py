"""Identification of DH parameter errors (cell.precision.identification).

The analytic identification Jacobian against central finite differences of DHRobot.fk; the
dependent columns of arm6 found by finite differences; Gauss-Newton recovering injected errors
exactly without noise and within the predicted standard deviation with it.
"""

from __future__ import annotations

import numpy as np
import pytest

from cell.errors import CellError
from cell.kinematics import DHLink, DHRobot, arm6_robot
from cell.kinematics.arm_types import cylindrical_arm
from cell.kinematics.transforms import rotation_log, roty, trans
from cell.precision.identification import (
    dh_parameters,
    identifiable_columns,
    identification_jacobian,
    identify,
    parameter_names,
    stacked_jacobian,
    with_dh_parameters,
)

TOOL = trans(0.05, 0.0, 0.10)   # the measuring point of models/arm6/precision.toml
STEP = 1e-6                     # finite-difference step, m or rad

ROBOTS = {
    "arm6": lambda: arm6_robot(tool=TOOL),
    "cylindrical": lambda: cylindrical_arm().with_tool(trans(0.02, 0.03, 0.1) @ roty(0.4)),
    "RPRP": lambda: DHRobot(
        [DHLink(0.2, 0.1, 0.4, offset=0.3), DHLink(0.1, -0.2, -1.1, offset=-0.5, prismatic=True),
         DHLink(-0.1, 0.3, 0.9, offset=1.2), DHLink(0.05, 0.0, 0.0, offset=0.2, prismatic=True)],
        tool=TOOL, name="RPRP"),
}


def _random_q(robot: DHRobot, rng: np.random.Generator) -> np.ndarray:
    if robot.qlim is None:
        return rng.uniform(-1.5, 1.5, robot.n)
    return robot.qlim[:, 0] + rng.random(robot.n) * np.ptp(robot.qlim, axis=1)


def _finite_difference(robot: DHRobot, q: np.ndarray) -> np.ndarray:
    zeta = dh_parameters(robot).ravel()
    out = np.empty((6, zeta.size))
    for j in range(zeta.size):
        plus, minus = zeta.copy(), zeta.copy()
        plus[j] += STEP
        minus[j] -= STEP
        Tp = with_dh_parameters(robot, plus.reshape(-1, 4)).fk(q)
        Tm = with_dh_parameters(robot, minus.reshape(-1, 4)).fk(q)
        out[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * STEP)
        out[3:, j] = rotation_log(Tp[:3, :3] @ Tm[:3, :3].T) / (2 * STEP)
    return out


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_identification_jacobian_matches_finite_differences(name: str, seed: int) -> None:
    robot = ROBOTS[name]()
    q = _random_q(robot, np.random.default_rng(seed))
    fd = _finite_difference(robot, q)
    assert identification_jacobian(robot, q) == pytest.approx(fd[:3], abs=1e-8)
    assert identification_jacobian(robot, q, orientation=True) == pytest.approx(fd, abs=1e-8)


def test_arm6_dependent_parameters_from_positions() -> None:
    # From finite differences: d2 and d3 both shift the arm along the parallel axes z1 = z2
    # (alpha2 = 0), and with the measuring point 0.05 m along x6 and 0.1 m along z6, offset6 moves
    # it by 0.05 y6 per rad and alpha6 by -0.1 y6: offset6 = -alpha6 / 2. So d3 and offset6 are
    # the columns dependent on earlier ones.
    robot = ROBOTS["arm6"]()
    names = parameter_names(6)
    rng = np.random.default_rng(3)
    qs = [_random_q(robot, rng) for _ in range(30)]
    fd = np.vstack([_finite_difference(robot, q)[:3] for q in qs])
    col = {n: fd[:, i] for i, n in enumerate(names)}
    assert col["d3"] == pytest.approx(col["d2"], abs=1e-8)
    assert col["offset6"] == pytest.approx(-0.5 * col["alpha6"], abs=1e-8)
    keep = identifiable_columns(stacked_jacobian(robot, qs))
    assert [n for n, k in zip(names, keep) if not k] == ["d3", "offset6"]
    assert np.linalg.matrix_rank(fd, tol=1e-6 * np.linalg.norm(fd, 2)) == 22


def _injected(robot: DHRobot, seed: int) -> np.ndarray:
    """Errors of 0.3 mm and 0.03 deg (standard deviations) on the identifiable parameters only."""
    rng = np.random.default_rng(seed)
    error = rng.standard_normal((robot.n, 4)) * np.array([3e-4, 3e-4, 5.2e-4, 5.2e-4])
    error[2, 0] = 0.0    # d3
    error[5, 3] = 0.0    # offset6
    return error


def _measure(robot: DHRobot, error: np.ndarray, count: int, noise_m: float,
             seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    real = with_dh_parameters(robot, dh_parameters(robot) + error)
    qs = np.array([_random_q(robot, rng) for _ in range(count)])
    return qs, real.fk_many(qs)[:, :3, 3] + rng.standard_normal((count, 3)) * noise_m


def test_noise_free_identification_recovers_the_injected_errors() -> None:
    robot = ROBOTS["arm6"]()
    error = _injected(robot, 11)
    qs, measured = _measure(robot, error, 30, 0.0, 12)
    result = identify(robot, qs, measured)
    assert result.error == pytest.approx(error, abs=1e-10)
    assert result.residual_rms_after_m < 1e-10
    assert result.residual_rms_before_m > 1e-4


@pytest.mark.parametrize("seed", [21, 22, 23])
def test_noisy_identification_is_within_its_standard_deviation(seed: int) -> None:
    robot = ROBOTS["arm6"]()
    noise = 2e-5
    error = _injected(robot, seed)
    qs, measured = _measure(robot, error, 60, noise, seed + 100)
    result = identify(robot, qs, measured)
    keep = result.identifiable
    deviation = np.abs(result.error - error)[keep]
    assert np.all(deviation <= 4.5 * noise * result.std_per_noise[keep])
    # the residual is the measurement noise (3 l equations, 22 parameters)
    assert result.residual_rms_after_m == pytest.approx(noise * np.sqrt(1 - 22 / 180), rel=0.25)


def test_too_few_measurements_is_an_error() -> None:
    robot = ROBOTS["arm6"]()
    qs, measured = _measure(robot, np.zeros((6, 4)), 7, 0.0, 1)
    with pytest.raises(CellError, match="at least 8"):
        identify(robot, qs, measured)


def test_with_dh_parameters_keeps_everything_else() -> None:
    link = DHLink(0.1, 0.2, 0.3, offset=0.4, m=2.0, r=(0.1, 0.0, 0.0))
    robot = DHRobot([link, DHLink(0.0, 0.5, 0.0, prismatic=True)], base=trans(1, 2, 3), tool=TOOL,
                    qlim=[[-1, 1], [0, 0.5]], name="two")
    other = with_dh_parameters(robot, [[1, 2, 3, 4], [5, 6, 7, 8]])
    assert dh_parameters(other).tolist() == [[1, 2, 3, 4], [5, 6, 7, 8]]
    assert other.links[0].m == 2.0 and other.links[1].prismatic
    assert np.array_equal(other.base, robot.base) and np.array_equal(other.tool, robot.tool)
    assert np.array_equal(other.qlim, robot.qlim) and other.name == "two"

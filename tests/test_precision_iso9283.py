"""ISO 9283 formulas (cell.precision.iso9283) against figures worked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cell.kinematics.transforms import rotation_exp, rotx, trans
from cell.precision.iso9283 import (
    CYCLE_ORDER,
    cube_corners,
    cube_positions,
    pose_accuracy_m,
    pose_characteristics,
    pose_repeatability_m,
)

# Four attained positions along x at 0, 0, 0 and 4 mm from the commanded (0, 0, 0):
# barycentre (1, 0, 0) mm, AP = 1 mm; l = 1, 1, 1, 3 mm, lbar = 1.5 mm,
# S_l = sqrt((3 * 0.5^2 + 1.5^2) / 3) = 1 mm, RP = 1.5 + 3 * 1 = 4.5 mm.
LINE_MM = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [4.0, 0.0, 0.0]])


def test_accuracy_and_repeatability_of_points_on_a_line() -> None:
    ap, ap_xyz = pose_accuracy_m([0.0, 0.0, 0.0], LINE_MM)
    assert ap == pytest.approx(1.0)
    assert ap_xyz == pytest.approx([1.0, 0.0, 0.0])
    rp, l_mean, s_l = pose_repeatability_m(LINE_MM)
    assert (rp, l_mean, s_l) == pytest.approx((4.5, 1.5, 1.0))


def test_points_on_a_circle_around_an_offset_barycentre() -> None:
    # Six points on a circle of radius 2 about (1, 2, 2), commanded at the origin:
    # AP = |(1, 2, 2)| = 3; every l = 2, S_l = 0, RP = 2.
    angles = np.arange(6) * np.pi / 3
    points = np.stack([1 + 2 * np.cos(angles), 2 + 2 * np.sin(angles), np.full(6, 2.0)], axis=1)
    assert pose_accuracy_m([0, 0, 0], points)[0] == pytest.approx(3.0)
    rp, l_mean, s_l = pose_repeatability_m(points)
    assert (rp, l_mean) == pytest.approx((2.0, 2.0))
    assert s_l == pytest.approx(0.0, abs=1e-12)


def test_repeatability_needs_two_positions() -> None:
    with pytest.raises(ValueError, match="at least 2"):
        pose_repeatability_m([[1.0, 2.0, 3.0]])


def test_orientation_accuracy_and_repeatability() -> None:
    # Attained orientations turned from the commanded one by the rotation vectors (0.5, 0, c) mrad
    # in the base frame, c = 1, 2, 3: AP_a = 0.5 mrad, AP_c = 2 mrad, RP_c = 3 S_c = 3 mrad.
    commanded = trans(0.1, 0.2, 0.3) @ rotx(np.pi)
    attained = np.tile(commanded, (3, 1, 1))
    for k, c in enumerate((1e-3, 2e-3, 3e-3)):
        attained[k, :3, :3] = rotation_exp([5e-4, 0.0, c]) @ commanded[:3, :3]
    pc = pose_characteristics(commanded, attained)
    assert pc.ap_m == pytest.approx(0.0, abs=1e-15)
    assert pc.ap_abc_rad == pytest.approx([5e-4, 0.0, 2e-3], abs=2e-9)
    assert pc.rp_abc_rad == pytest.approx([0.0, 0.0, 3e-3], abs=2e-9)


def test_test_cube_poses() -> None:
    # Cube of 0.3 m about (0.55, 0, 0.3): the plane C1-C2-C7-C8 holds the bottom edge at y = -0.15
    # and the top edge at y = +0.15; P2..P5 lie 10 % of the space diagonal (0.3 sqrt 3) in from
    # the corners, i.e. 0.12 m from the centre along each axis.
    centre = [0.55, 0.0, 0.3]
    corners = cube_corners(centre, 0.3)
    assert corners == pytest.approx(np.array([[0.40, -0.15, 0.15], [0.70, -0.15, 0.15],
                                              [0.70, 0.15, 0.45], [0.40, 0.15, 0.45]]))
    p = cube_positions(centre, 0.3)
    assert p == pytest.approx(np.array([[0.55, 0.0, 0.3], [0.43, -0.12, 0.18], [0.67, -0.12, 0.18],
                                        [0.67, 0.12, 0.42], [0.43, 0.12, 0.42]]))
    for k in range(1, 5):
        assert np.linalg.norm(p[k] - corners[k - 1]) == pytest.approx(0.1 * 0.3 * math.sqrt(3))
    assert sorted(CYCLE_ORDER) == [0, 1, 2, 3, 4] and CYCLE_ORDER[0] == 0

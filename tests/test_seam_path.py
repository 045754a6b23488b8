"""The seam's geometry (cell.trajectory.seam_path) against closed forms: a line's and an arc's
length, points on the circle through the three given points, the tangent, and each point's
distance to the path worked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cell.trajectory.seam_path import SeamPath

R_M = 0.05


def _quarter_then_line() -> SeamPath:
    """A line along +x from (-0.1, 0, 0) to (0.1, 0, 0), then a half circle of radius 0.05 m
    about (0.1, 0.05, 0) through (0.15, 0.05, 0) to (0.1, 0.1, 0)."""
    return SeamPath([-0.1, 0.0, 0.0], [("line", [0.1, 0.0, 0.0], None),
                                       ("arc", [0.1, 0.1, 0.0], [0.15, 0.05, 0.0])])


def test_length_is_the_line_plus_half_the_circumference():
    assert _quarter_then_line().length == pytest.approx(0.2 + math.pi * R_M, abs=1e-12)


@pytest.mark.parametrize("s_m, point, tangent", [
    (0.0, (-0.1, 0.0, 0.0), (1, 0, 0)),
    (0.2, (0.1, 0.0, 0.0), (1, 0, 0)),
    (0.2 + math.pi * R_M / 2, (0.15, 0.05, 0.0), (0, 1, 0)),
    (0.2 + math.pi * R_M, (0.1, 0.1, 0.0), (-1, 0, 0)),
])
def test_points_and_tangents_at_hand_worked_arc_lengths(s_m, point, tangent):
    p, t = _quarter_then_line().at([s_m])
    assert p[0] == pytest.approx(point, abs=1e-12)
    assert t[0] == pytest.approx(tangent, abs=1e-12)


def test_every_arc_point_lies_on_the_circle_at_its_arc_length():
    seam = _quarter_then_line()
    s = np.linspace(0.2, seam.length, 37)
    p, _ = seam.at(s)
    r = np.linalg.norm(p - [0.1, 0.05, 0.0], axis=1)
    assert r == pytest.approx(np.full(s.size, R_M), abs=1e-12)
    # the angle swept from the arc's start is (s - 0.2) / R
    angle = np.arctan2(p[:, 1] - 0.05, p[:, 0] - 0.1) + math.pi / 2
    assert angle == pytest.approx((s - 0.2) / R_M, abs=1e-9)


@pytest.mark.parametrize("point, distance", [
    ((0.0, 0.01, 0.0), 0.01),                    # above the line
    ((-0.13, 0.0, 0.04), 0.05),                  # beyond the start: 3-4-5 to the end point
    ((0.2, 0.05, 0.003), math.hypot(0.003, 0.05)),   # off the circle's plane and radius
    ((0.1, 0.05, 0.0), R_M),                     # the arc's centre
])
def test_deviation_is_the_distance_to_the_nearest_point(point, distance):
    assert _quarter_then_line().deviation([point])[0] == pytest.approx(distance, abs=1e-12)


def test_the_arc_turns_the_way_its_via_point_says():
    ccw = SeamPath([0.05, 0.0, 0.0], [("arc", [-0.05, 0.0, 0.0], [0.0, 0.05, 0.0])])
    cw = SeamPath([0.05, 0.0, 0.0], [("arc", [-0.05, 0.0, 0.0], [0.0, -0.05, 0.0])])
    assert ccw.at([math.pi * R_M / 2])[0][0] == pytest.approx([0.0, 0.05, 0.0], abs=1e-12)
    assert cw.at([math.pi * R_M / 2])[0][0] == pytest.approx([0.0, -0.05, 0.0], abs=1e-12)
    assert ccw.length == pytest.approx(math.pi * R_M, abs=1e-12)

"""The recording's 3D view opens on the cell's working area, not on the whole scene.

The stations' points are read here from MuJoCo by name (body and site positions of the compiled
cell); the eye in the .rrd's blueprint must look at the centre of their bounding box and see
every one of them inside Rerun's field of view.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.build.cellmap import compile_cell
from cell.recording.blueprint import EYE_FOV_Y_RAD
from cell.recording.readback import read_recording
from cell.runner import run_scenario
from cell.scenario import load

RUN_S = 0.5
FLOAT32_TOL_M = 1e-5   # blueprint vectors are stored as float32


def _station_points(name: str) -> np.ndarray:
    """Robot base, conveyor, machines and pallet: root bodies and their named sites."""
    model = compile_cell(load(name)).model
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    machines = [model.body(b).name.split("/")[0] for b in range(model.nbody)
                if model.body(b).name.endswith("/machining_centre")]
    assert machines
    bodies = ["r1/arm6", "cv1/conveyor", "pal1/pallet", *(f"{mc}/machining_centre" for mc in machines)]
    sites = ["cv1/pick", "cv1/infeed", *(f"pal1/slot{i}" for i in range(6)),
             *(f"{mc}/{s}" for mc in machines for s in ("fixture", "approach"))]
    return np.array([data.body(b).xpos for b in bodies] + [data.site(s).xpos for s in sites])


@pytest.mark.parametrize("name", ["robot_centred", "robot_centred_2mc"])
def test_the_3d_view_looks_at_the_working_area(name: str, tmp_path: Path) -> None:
    rrd = tmp_path / f"{name}.rrd"
    run_scenario(name, duration_s=RUN_S, rrd=str(rrd))
    eye = read_recording(rrd).eye_controls()
    points = _station_points(name)
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    np.testing.assert_allclose(eye["look_target"], centre, atol=FLOAT32_TOL_M)
    assert eye["eye_up"] == [0.0, 0.0, 1.0]
    position = np.array(eye["position"])
    axis = (centre - position) / np.linalg.norm(centre - position)
    to_points = points - position
    off_axis = np.arccos(np.clip(to_points @ axis / np.linalg.norm(to_points, axis=1), -1, 1))
    assert np.all(off_axis < 0.5 * EYE_FOV_Y_RAD)
    assert position[2] > points[:, 2].max()   # the eye looks down on the cell
    assert math.dist(position, centre) < 10.0 * np.linalg.norm(points.max(0) - points.min(0))

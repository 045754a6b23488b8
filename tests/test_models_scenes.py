"""Every models/**/scene.xml loads, and 1 s of random in-range controls raises no MuJoCo warning.

As in MuJoCo Menagerie's model tests: the scene is stepped from its reference configuration under
seeded random controls (a new draw every CONTROL_PERIOD_S, uniform in each actuator's ctrlrange);
any count in `data.warning` or a non-finite qpos/qvel/qacc fails the test.
"""

from __future__ import annotations

import zlib
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.paths import MODELS_DIR

SCENES: list[Path] = sorted(MODELS_DIR.glob("**/scene.xml"))

SIM_TIME_S = 1.0  # issue 2: "steps it 1 s under random in-range controls"
CONTROL_PERIOD_S = 0.1  # a new random control vector ten times a second
UNLIMITED_CTRL = 1.0  # bound of the draw for an actuator that declares no ctrlrange (chosen)


def _scene_id(path: Path) -> str:
    return str(path.relative_to(MODELS_DIR).parent)


def _random_ctrl(model: mujoco.MjModel, rng: np.random.Generator) -> np.ndarray:
    """One control vector, uniform in ctrlrange (or +-UNLIMITED_CTRL where none is declared)."""
    lo = np.where(model.actuator_ctrllimited, model.actuator_ctrlrange[:, 0], -UNLIMITED_CTRL)
    hi = np.where(model.actuator_ctrllimited, model.actuator_ctrlrange[:, 1], UNLIMITED_CTRL)
    return rng.uniform(lo, hi)


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    """The MuJoCo warnings raised so far, by name, with their counts."""
    return {
        mujoco.mjtWarning(i).name: int(data.warning[i].number)
        for i in range(mujoco.mjtWarning.mjNWARNING.value)
        if data.warning[i].number > 0
    }


def test_arm6_scene_is_found() -> None:
    assert MODELS_DIR / "arm6" / "scene.xml" in SCENES


@pytest.mark.parametrize("scene", SCENES, ids=_scene_id)
def test_scene_steps_without_warnings(scene: Path) -> None:
    model = mujoco.MjModel.from_xml_path(str(scene))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(zlib.crc32(_scene_id(scene).encode()))
    steps_per_control = max(1, round(CONTROL_PERIOD_S / model.opt.timestep))
    n_controls = round(SIM_TIME_S / (steps_per_control * model.opt.timestep))
    mujoco.mj_resetData(model, data)
    for _ in range(n_controls):
        if model.nu:
            data.ctrl[:] = _random_ctrl(model, rng)
        mujoco.mj_step(model, data, nstep=steps_per_control)
        warnings = _warnings(data)
        assert not warnings, f"{scene}: MuJoCo warnings {warnings} by t = {data.time:.3f} s"
        for name in ("qpos", "qvel", "qacc"):
            assert np.all(np.isfinite(getattr(data, name))), f"{scene}: non-finite {name}"
    assert data.time == pytest.approx(SIM_TIME_S, abs=model.opt.timestep * steps_per_control)

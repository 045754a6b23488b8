"""Light curtain: beams are broken by bodies in the simulation (MuJoCo rangefinders), not by a
position check; the count of broken beams matches the body's extent over the resolution."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from cell.devices.light_curtain import (
    LightCurtainGeometry,
    add_light_curtain,
    broken_beams,
    curtain_clear,
)
from cell.paths import MODELS_DIR

MODELS = MODELS_DIR
DEFAULT = LightCurtainGeometry()
# The curtain is placed turned 90 degrees about z at (2, 1): beams then run along world -x.
CURTAIN_POS = (2.0, 1.0, 0.0)
CURTAIN_QUAT = (math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4))


def _scene(geometry: LightCurtainGeometry, probe: str) -> tuple[mujoco.MjModel, str]:
    """World with a curtain of `geometry` and a mocap probe geom."""
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    add_light_curtain(spec, "lc1/", geometry, pos=CURTAIN_POS, quat=CURTAIN_QUAT)
    body = spec.worldbody.add_body(name="probe", mocap=True, pos=[10.0, 10.0, 0.0])
    if probe == "box":
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.05, 0.5])
    else:  # a test rod lying across the curtain plane (IEC 61496-2 test piece)
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[float(probe) / 2.0, 0.1],
                      zaxis=[0.0, 1.0, 0.0])
    return spec.compile(), "lc1/"


def _readings(m: mujoco.MjModel, d: mujoco.MjData, n: int) -> np.ndarray:
    mujoco.mj_forward(m, d)
    return np.array([d.sensor(f"lc1/beam{k}").data[0] for k in range(n)])


def _curtain_point(u: float, z: float) -> list[float]:
    """World point at distance u along the beams from the emitter, height z."""
    return [CURTAIN_POS[0] - u, CURTAIN_POS[1], z]


def test_clear_curtain_reads_its_width_on_every_beam() -> None:
    m, _ = _scene(DEFAULT, "box")
    d = mujoco.MjData(m)
    r = _readings(m, d, DEFAULT.n_beams)
    np.testing.assert_allclose(r, DEFAULT.width_m, atol=1e-9)
    assert curtain_clear(r, DEFAULT.width_m)


RNG = np.random.default_rng(20240413)
BOX_CASES = [tuple(float(v) for v in (RNG.uniform(0.0, 1.3), RNG.uniform(0.05, 0.5),
                                      RNG.uniform(0.15, 0.85))) for _ in range(8)]


@pytest.mark.parametrize(("z_lo", "height", "u"), BOX_CASES)
def test_a_box_breaks_exactly_the_beams_it_covers(z_lo: float, height: float, u: float) -> None:
    m, _ = _scene(DEFAULT, "box")
    d = mujoco.MjData(m)
    z_hi = z_lo + height
    m.geom_size[m.body("probe").geomadr[0]] = [0.05, 0.05, height / 2.0]
    d.mocap_pos[0] = _curtain_point(u, (z_lo + z_hi) / 2.0)
    broken = broken_beams(_readings(m, d, DEFAULT.n_beams), DEFAULT.width_m)
    z = DEFAULT.beam_heights_m
    expected = (z > z_lo) & (z < z_hi)
    np.testing.assert_array_equal(broken, expected)
    # the count is the extent over the resolution, give or take the beam at an end
    covered = (min(z_hi, DEFAULT.top_m + DEFAULT.pitch_m / 2) - max(z_lo, DEFAULT.bottom_m))
    assert abs(int(broken.sum()) - covered / DEFAULT.pitch_m) <= 1.0


@pytest.mark.parametrize("resolution_mm", [14.0, 30.0, 40.0])
@pytest.mark.parametrize("z", [float(v) for v in np.random.default_rng(7).uniform(0.2, 0.5, 5)])
def test_a_rod_of_the_resolution_is_always_detected(resolution_mm: float, z: float) -> None:
    g = LightCurtainGeometry(width_m=0.8, height_m=0.6, resolution_mm=resolution_mm, bottom_m=0.15)
    diameter = 1.01 * resolution_mm / 1000.0  # the test rod, 1 % over d (rays have no width)
    m, _ = _scene(g, str(diameter))
    d = mujoco.MjData(m)
    d.mocap_pos[0] = _curtain_point(0.4, z)
    r = _readings(m, d, g.n_beams)
    assert 1 <= int(broken_beams(r, g.width_m).sum()) <= 2
    assert not curtain_clear(r, g.width_m)


def test_no_return_counts_as_broken() -> None:
    assert broken_beams(np.array([-1.0, 1.0]), 1.0).tolist() == [True, False]


def test_operator_walking_through_breaks_every_beam_then_clears() -> None:
    spec = mujoco.MjSpec.from_file(str(MODELS / "operator" / "scene.xml"))
    add_light_curtain(spec, "lc1/", DEFAULT, pos=(0.0, -0.5, 0.0))  # curtain plane x = 0
    m = spec.compile()
    d = mujoco.MjData(m)
    qx = m.joint("x").qposadr[0]
    counts = {}
    for x in (-1.0, 0.0, 1.0):
        d.qpos[qx] = x
        r = _readings(m, d, DEFAULT.n_beams)
        counts[x] = int(broken_beams(r, DEFAULT.width_m).sum())
    assert counts == {-1.0: 0, 0.0: DEFAULT.n_beams, 1.0: 0}

"""Gripper models (the cell specification, Models): grasps sensed by the model's own sensors, measured in MuJoCo.

References: a closed parallel gripper's aperture sensor must equal the part width (set in the
scene); each pad's touch sensor must read the actuator's force limit (60 N, the file's
forcerange) once the fingers stall on the part; the vacuum cup holds a part while
m (g + a) < F = dp A (42.4 N) and loses it above; touch reads F - m g while hanging still.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cell.paths import MODELS_DIR

PREFIX = "gA/"
GRIP_FORCE_N = 60.0              # gripper_parallel.xml: forcerange of `fingers`
CUP_FORCE_N = 42.4               # gripper_vacuum.xml: adhesion gain, 60 kPa x pi (0.015 m)^2
OPEN_APERTURE_M = 0.09
CLOSE_RAMP_S = 0.12              # closing ramp, s: an instant close penetrated the part 11 mm (measured)
G = 9.81                         # m/s^2, MuJoCo default gravity (the scenes keep it)
O_ACT = mujoco.mjtObj.mjOBJ_ACTUATOR
O_SENSOR = mujoco.mjtObj.mjOBJ_SENSOR
O_TENDON = mujoco.mjtObj.mjOBJ_TENDON
O_EQ = mujoco.mjtObj.mjOBJ_EQUALITY


def _scene(gripper: str, part_width: float = 0.05, part_mass: float = 0.2,
           flip_b: bool = False) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The gripper's scene with the part resized (resting on the table) and the fingers open."""
    spec = mujoco.MjSpec.from_file(str(MODELS_DIR / gripper / "scene.xml"))
    part = spec.body("part")
    half = part_width / 2
    spec.geom("part").size = [half, half, half]
    spec.geom("part").mass = part_mass
    part.pos = [0.0, 0.0, 0.40 + half]
    if gripper == "gripper_vacuum":      # cup face 1 mm above the part's top face
        spec.body("mount").pos = [0.0, 0.0, 0.40 + part_width + 0.101]
    if flip_b:                           # turn the flange 180 deg about its axis: b points down
        spec.body("mount").quat = [0.0, 0.70710678, 0.0, 0.70710678]   # Ry(90 deg) Rz(180 deg)
        spec.joint("lift").axis = [1.0, 0.0, 0.0]                      # still world +z
    model = spec.compile()
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, model.key("open").id)
    mujoco.mj_step(model, data, nstep=100)
    return model, data


def _sensor(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> float:
    return float(data.sensordata[model.sensor_adr[model.sensor(PREFIX + name).id]])


def _part_z(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    return float(data.qpos[model.jnt_qposadr[model.joint("part").id] + 2])


def _close(model: mujoco.MjModel, data: mujoco.MjData, actuator: str, ramp_s: float,
           duration_s: float = 0.5) -> None:
    """Ramps the aperture command from open to 0 over ramp_s, then holds it."""
    act = model.actuator(PREFIX + actuator).id
    t0 = data.time
    while data.time - t0 < duration_s:
        frac = min(1.0, (data.time - t0) / ramp_s) if ramp_s > 0 else 1.0
        data.ctrl[act] = OPEN_APERTURE_M * (1.0 - frac)
        mujoco.mj_step(model, data)


def _lift(model: mujoco.MjModel, data: mujoco.MjData, accel: float, height: float = 0.2
          ) -> float:
    """Moves the stand up `height` with a bang-bang profile of `accel` (m/s^2); returns the
    part's peak upward acceleration, from its velocity over 10 ms windows."""
    act = model.actuator("lift").id
    dof = model.jnt_dofadr[model.joint("part").id] + 2
    t_total = 2.0 * np.sqrt(height / accel)
    t0 = data.time
    vz = []
    while data.time - t0 < t_total + 0.3:
        t = data.time - t0
        if t < t_total / 2:
            ref = 0.5 * accel * t * t
        elif t < t_total:
            ref = height - 0.5 * accel * (t_total - t) ** 2
        else:
            ref = height
        data.ctrl[act] = ref
        mujoco.mj_step(model, data)
        vz.append(data.qvel[dof])
    v = np.asarray(vz)[::2]
    return float(np.max(np.diff(v)) / (2 * model.opt.timestep))


@pytest.mark.parametrize("width", [0.04, 0.05, 0.06])
def test_parallel_closes_on_the_part_and_measures_its_width(width: float) -> None:
    model, data = _scene("gripper_parallel", part_width=width)
    assert _sensor(model, data, "finger_pos") == pytest.approx(OPEN_APERTURE_M, abs=1e-4)
    assert _sensor(model, data, "pad_l") == 0.0 and _sensor(model, data, "pad_r") == 0.0
    _close(model, data, "fingers", CLOSE_RAMP_S)
    assert _sensor(model, data, "finger_pos") == pytest.approx(width, abs=2e-3)
    for pad in ("pad_l", "pad_r"):
        assert _sensor(model, data, pad) == pytest.approx(GRIP_FORCE_N, rel=0.05)
    # the coupled fingers keep the part on the tcp
    adr = model.jnt_qposadr[model.joint("part").id]
    assert abs(data.qpos[adr + 1] - data.site(PREFIX + "tcp").xpos[1]) < 1e-3


def test_parallel_closing_without_ramp_still_stops_at_the_part() -> None:
    model, data = _scene("gripper_parallel")
    _close(model, data, "fingers", ramp_s=0.0)
    assert _sensor(model, data, "finger_pos") == pytest.approx(0.05, abs=2e-3)


def test_parallel_lifts_the_gripped_part_and_releases_it() -> None:
    model, data = _scene("gripper_parallel")
    z0 = _part_z(model, data)
    _close(model, data, "fingers", CLOSE_RAMP_S)
    _lift(model, data, accel=0.5 * G, height=0.1)
    assert _part_z(model, data) - z0 == pytest.approx(0.1, abs=3e-3)
    data.ctrl[model.actuator(PREFIX + "fingers").id] = OPEN_APERTURE_M
    mujoco.mj_step(model, data, nstep=200)
    assert _part_z(model, data) == pytest.approx(z0, abs=1e-3)
    assert _sensor(model, data, "finger_pos") == pytest.approx(OPEN_APERTURE_M, abs=2e-3)


def test_parallel_closed_empty_reaches_its_stroke_end() -> None:
    model, data = _scene("gripper_parallel", part_width=0.05)
    data.qpos[model.jnt_qposadr[model.joint("part").id]] = 0.3   # move the part away
    _close(model, data, "fingers", CLOSE_RAMP_S)
    assert _sensor(model, data, "finger_pos") < 2e-3


@pytest.mark.parametrize("module", ["a", "b"])
def test_double_gripper_modules_grasp_when_pointing_down(module: str) -> None:
    model, data = _scene("gripper_double", flip_b=module == "b")
    tcp = data.site(f"{PREFIX}tcp_{module}")
    np.testing.assert_allclose(tcp.xmat.reshape(3, 3)[:, 2], [0, 0, -1], atol=1e-9)
    _close(model, data, f"{module}_fingers", CLOSE_RAMP_S)
    assert _sensor(model, data, f"{module}_finger_pos") == pytest.approx(0.05, abs=2e-3)
    for pad in ("pad_l", "pad_r"):
        assert _sensor(model, data, f"{module}_{pad}") == pytest.approx(GRIP_FORCE_N, rel=0.05)
    other = "b" if module == "a" else "a"
    assert _sensor(model, data, f"{other}_pad_l") == 0.0


def test_double_gripper_tcps_swap_under_a_half_turn() -> None:
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / "gripper_double" / "gripper_double.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    a, b = data.site("tcp_a"), data.site("tcp_b")
    rz180 = np.diag([-1.0, -1.0, 1.0])
    np.testing.assert_allclose(rz180 @ a.xpos, b.xpos, atol=1e-9)
    np.testing.assert_allclose(rz180 @ a.xmat.reshape(3, 3), b.xmat.reshape(3, 3), atol=1e-8)
    np.testing.assert_allclose(a.xmat.reshape(3, 3)[:, 2], [1, 0, 0], atol=1e-8)


@pytest.mark.parametrize("mass, accel_g", [(0.2, 3.0), (0.5, 2.0), (0.5, 3.0)])
def test_vacuum_lifts_the_part_when_on(mass: float, accel_g: float) -> None:
    assert mass * G * (1 + accel_g) < CUP_FORCE_N
    model, data = _scene("gripper_vacuum", part_mass=mass)
    assert _sensor(model, data, "cup_touch") == 0.0
    z0 = _part_z(model, data)
    data.ctrl[model.actuator(PREFIX + "cup").id] = 1.0
    mujoco.mj_step(model, data, nstep=20)
    peak = _lift(model, data, accel=accel_g * G)
    assert peak >= 0.9 * accel_g * G
    assert _part_z(model, data) - z0 == pytest.approx(0.2, abs=2e-3)
    assert _sensor(model, data, "cup_touch") == pytest.approx(CUP_FORCE_N - mass * G, rel=0.02)


def test_vacuum_drops_the_part_when_off() -> None:
    model, data = _scene("gripper_vacuum", part_mass=0.5)
    z0 = _part_z(model, data)
    cup = model.actuator(PREFIX + "cup").id
    data.ctrl[cup] = 1.0
    mujoco.mj_step(model, data, nstep=20)
    _lift(model, data, accel=G)
    data.ctrl[cup] = 0.0
    mujoco.mj_step(model, data, nstep=200)
    assert _part_z(model, data) == pytest.approx(z0, abs=1e-3)
    assert _sensor(model, data, "cup_touch") == 0.0


def test_vacuum_loses_a_part_heavier_than_its_holding_force() -> None:
    mass = 1.5 * CUP_FORCE_N / G      # m g alone exceeds F = dp A by half
    model, data = _scene("gripper_vacuum", part_mass=mass)
    z0 = _part_z(model, data)
    data.ctrl[model.actuator(PREFIX + "cup").id] = 1.0
    mujoco.mj_step(model, data, nstep=20)
    _lift(model, data, accel=G)
    assert _part_z(model, data) == pytest.approx(z0, abs=1e-3)


@pytest.mark.parametrize("gripper", ["gripper_parallel", "gripper_vacuum", "gripper_double"])
def test_gripper_attaches_at_a_flange_site_with_everything_prefixed(gripper: str) -> None:
    """As the cell attaches it: onto a site of a moving wrist body, prefix `r1/g/`; the tool
    centre points move with the flange (reference: the file's own site poses)."""
    path = str(MODELS_DIR / gripper / f"{gripper}.xml")
    alone = mujoco.MjModel.from_xml_path(path)
    alone_data = mujoco.MjData(alone)
    mujoco.mj_forward(alone, alone_data)
    parent = mujoco.MjSpec()
    wrist = parent.worldbody.add_body(name="link6", pos=[0.3, -0.2, 1.0], quat=[0.0, 1.0, 0.0, 0.0])
    wrist.add_joint(name="j6", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0.0, 0.0, 1.0])
    wrist.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.04, 0.02, 0.0])
    flange = wrist.add_site(name="flange", pos=[0.0, 0.0, 0.02])
    parent.attach(mujoco.MjSpec.from_file(path), prefix="r1/g/", site=flange)
    model = parent.compile()
    data = mujoco.MjData(model)
    data.qpos[model.joint("j6").qposadr[0]] = 0.7
    mujoco.mj_forward(model, data)
    for obj, count in ((O_ACT, alone.nu), (O_SENSOR, alone.nsensor), (O_TENDON, alone.ntendon),
                       (O_EQ, alone.neq)):
        for i in range(count):
            assert mujoco.mj_name2id(model, obj, "r1/g/" + mujoco.mj_id2name(alone, obj, i)) >= 0
    f = data.site("flange")
    for i in range(alone.nsite):
        expected = f.xpos + f.xmat.reshape(3, 3) @ alone_data.site_xpos[i]
        np.testing.assert_allclose(data.site("r1/g/" + alone.site(i).name).xpos, expected,
                                   atol=1e-9)

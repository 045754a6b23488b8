"""Device models (issue 3, Models): every file compiles alone and attached with a prefix, and the
conveyor, machining centre and pallet behave as their READMEs say, measured in MuJoCo itself.

References: the belt speed is the surface velocity written into the model; the clear photo-eye
reading is the eye-to-reflector distance of the drawing (0.250 m); the seat touch sensor must read
the part's weight m g from the model's own mass and gravity; door and clamp limits are the joint
ranges of the files.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.paths import MODELS_DIR

DEVICES: tuple[str, ...] = ("conveyor", "machining_centre", "pallet", "gripper_parallel",
                            "gripper_vacuum", "gripper_double")
ROOT_BODY: dict[str, str] = {"conveyor": "conveyor", "machining_centre": "machining_centre",
                             "pallet": "pallet", "gripper_parallel": "gripper",
                             "gripper_vacuum": "gripper", "gripper_double": "gripper"}
O = mujoco.mjtObj
# CONTRACT.md "Device model conventions": names the lead looks up, by object type.
REQUIRED: dict[str, dict[mujoco.mjtObj, tuple[str, ...]]] = {
    "conveyor": {O.mjOBJ_GEOM: ("belt", "stop"), O.mjOBJ_SITE: ("pick", "infeed", "eye"),
                 O.mjOBJ_SENSOR: ("part_present",)},
    "machining_centre": {
        O.mjOBJ_JOINT: ("door", "clamp", "spindle"),
        O.mjOBJ_ACTUATOR: ("door", "clamp", "spindle"),
        O.mjOBJ_SENSOR: ("door_pos", "clamp_pos", "part_present", "spindle_vel"),
        O.mjOBJ_SITE: ("fixture", "approach"), O.mjOBJ_GEOM: ("lamp",)},
    "pallet": {O.mjOBJ_BODY: ("board",), O.mjOBJ_SITE: ("board_top",)},
    "gripper_parallel": {O.mjOBJ_JOINT: ("finger_l", "finger_r"), O.mjOBJ_ACTUATOR: ("fingers",),
                         O.mjOBJ_SENSOR: ("pad_l", "pad_r", "finger_pos"), O.mjOBJ_SITE: ("tcp",)},
    "gripper_vacuum": {O.mjOBJ_ACTUATOR: ("cup",), O.mjOBJ_GEOM: ("cup",),
                       O.mjOBJ_SENSOR: ("cup_touch",), O.mjOBJ_SITE: ("tcp",)},
    "gripper_double": {
        O.mjOBJ_ACTUATOR: ("a_fingers", "b_fingers"),
        O.mjOBJ_SENSOR: ("a_pad_l", "a_pad_r", "a_finger_pos", "b_pad_l", "b_pad_r",
                         "b_finger_pos"),
        O.mjOBJ_SITE: ("tcp_a", "tcp_b")},
}
# Photo-eye (conveyor README): clear beam = eye (y = +0.125) to reflector face (y = -0.125).
EYE_CLEAR_M = 0.250
EYE_THRESHOLD_M = 0.200          # part_present = 0 <= reading < threshold
DOOR_OPEN_M, DOOR_CLOSED_M = 0.615, 0.005   # door limit switches (machining_centre README)
STOP_FACE_X_M = 0.0
FIXED_JAW_FACE_Y_M = -0.0255     # machining_centre README: the part's reference face


def _device_file(device: str) -> Path:
    return MODELS_DIR / device / f"{device}.xml"


def _names(model: mujoco.MjModel, obj: mujoco.mjtObj, count: int) -> set[str]:
    return {mujoco.mj_id2name(model, obj, i) or "" for i in range(count)}


def _all_names(model: mujoco.MjModel) -> set[str]:
    """Every named body, joint, geom, site, actuator, sensor, tendon and equality."""
    groups = [(O.mjOBJ_BODY, model.nbody), (O.mjOBJ_JOINT, model.njnt), (O.mjOBJ_GEOM, model.ngeom),
              (O.mjOBJ_SITE, model.nsite), (O.mjOBJ_ACTUATOR, model.nu),
              (O.mjOBJ_SENSOR, model.nsensor), (O.mjOBJ_TENDON, model.ntendon),
              (O.mjOBJ_EQUALITY, model.neq)]
    return set().union(*(_names(model, obj, n) for obj, n in groups)) - {"", "world"}


def _sensor(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> float:
    return float(data.sensordata[model.sensor_adr[model.sensor(name).id]])


@pytest.mark.parametrize("device", DEVICES)
def test_device_compiles_alone_with_contract_names(device: str) -> None:
    model = mujoco.MjModel.from_xml_path(str(_device_file(device)))
    assert model.body(1).name == ROOT_BODY[device]
    assert model.body_parentid[1] == 0 and model.nbody == 1 + np.sum(model.body_rootid == 1)
    for obj, names in REQUIRED[device].items():
        for name in names:
            assert mujoco.mj_name2id(model, obj, name) >= 0, f"{device}: {obj.name} {name}"


@pytest.mark.parametrize("device", DEVICES)
def test_geom_classes_follow_visual_collision_convention(device: str) -> None:
    model = mujoco.MjModel.from_xml_path(str(_device_file(device)))
    visual = (model.geom_contype == 0) & (model.geom_conaffinity == 0)
    assert np.all(model.geom_group[visual] == 2)
    assert np.all(model.geom_group[~visual] == 3)


def _two_of_everything() -> tuple[mujoco.MjSpec, dict[str, mujoco.MjSpec]]:
    """A parent spec with two prefixed instances of every device, side by side."""
    parent = mujoco.MjSpec()
    children: dict[str, mujoco.MjSpec] = {}
    for i, device in enumerate(DEVICES):
        for k in (1, 2):
            child = mujoco.MjSpec.from_file(str(_device_file(device)))
            children[f"{device}{k}/"] = mujoco.MjSpec.from_file(str(_device_file(device)))
            frame = parent.worldbody.add_frame(pos=[3.0 * i, 2.0 * k, 0.0])
            parent.attach(child, prefix=f"{device}{k}/", frame=frame)
    return parent, children


def test_two_instances_of_every_device_attach_into_one_spec() -> None:
    parent, children = _two_of_everything()
    model = parent.compile()
    names = _all_names(model)
    expected = set()
    for prefix, child in children.items():
        expected |= {prefix + n for n in _all_names(child.compile())}
    assert names == expected
    for prefix in children:
        for cls in ("visual", "collision"):
            assert parent.find_default(prefix + cls) is not None, prefix + cls


@pytest.mark.parametrize("device", DEVICES)
def test_attached_instance_keeps_its_own_defaults(device: str) -> None:
    """A parent with clashing class names and different defaults does not leak into the child."""
    parent = mujoco.MjSpec.from_string("""
      <mujoco><default>
        <default class="visual"><geom group="0" contype="1" conaffinity="1" rgba="1 0 0 1"/></default>
        <default class="collision"><geom group="1" friction="2 0 0"/></default>
      </default><worldbody/></mujoco>""")
    alone = mujoco.MjModel.from_xml_path(str(_device_file(device)))
    parent.attach(mujoco.MjSpec.from_file(str(_device_file(device))), prefix="x/",
                  frame=parent.worldbody.add_frame(pos=[1.0, 0.0, 0.0]))
    model = parent.compile()
    for g in range(alone.ngeom):
        attached = model.geom("x/" + alone.geom(g).name)
        assert attached.group == alone.geom_group[g]
        assert attached.contype == alone.geom_contype[g]
        np.testing.assert_allclose(attached.friction, alone.geom_friction[g])


@pytest.fixture(scope="module")
def conveyor_run() -> dict[str, np.ndarray]:
    """The conveyor scene with the belt at 0.20 m/s: part velocity and eye reading over 8 s."""
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / "conveyor" / "scene.xml"))
    data = mujoco.MjData(model)
    belt_speed = 0.20
    model.geom_surfacevel[model.geom("belt").id, 0] = belt_speed
    dof = model.jnt_dofadr[model.joint("part").id]
    adr = model.jnt_qposadr[model.joint("part").id]
    rows = []
    while data.time < 8.0:
        mujoco.mj_step(model, data)
        rows.append((data.time, data.qvel[dof], data.qpos[adr], _sensor(model, data, "part_present")))
    t, vx, x, eye = np.array(rows).T
    mujoco.mj_resetData(model, data)
    mujoco.mj_forward(model, data)
    return {"t": t, "vx": vx, "x": x, "eye": eye, "speed": np.array(belt_speed),
            "clear": np.array(_sensor(model, data, "part_present")),
            "half": np.array(model.geom("part").size[0])}


def test_belt_carries_part_at_belt_speed(conveyor_run: dict[str, np.ndarray]) -> None:
    r = conveyor_run
    travelling = (r["t"] > 1.0) & (r["x"] < -0.3)
    assert travelling.sum() > 100
    mean_v = r["vx"][travelling].mean()
    assert mean_v == pytest.approx(float(r["speed"]), rel=0.02)


def test_part_stops_against_the_stop_face(conveyor_run: dict[str, np.ndarray]) -> None:
    r = conveyor_run
    final = r["t"] > r["t"][-1] - 1.0
    np.testing.assert_allclose(r["x"][final], STOP_FACE_X_M - r["half"], atol=1e-3)
    assert np.abs(r["vx"][final]).mean() < 0.05 * float(r["speed"])


def test_photo_eye_goes_from_clear_to_blocked_when_the_part_arrives(
        conveyor_run: dict[str, np.ndarray]) -> None:
    r = conveyor_run
    assert float(r["clear"]) == pytest.approx(EYE_CLEAR_M, abs=1e-9)
    blocked = (r["eye"] >= 0) & (r["eye"] < EYE_THRESHOLD_M)
    first = int(np.argmax(blocked))
    assert blocked[first] and not blocked[:first].any() and blocked[first:].all()
    # the beam sits 3 mm upstream of the stop: the part's front face is past it at the switch
    # (mj_step evaluates sensors before it integrates: the reading of step k sees qpos of k-1)
    front = r["x"][first - 1] + r["half"]
    assert -0.003 <= front <= -0.003 + float(r["speed"]) * 0.005 + 1e-9
    # blocked reading = eye to the part's near face (part centred on the belt)
    assert r["eye"][-1] == pytest.approx(0.125 - float(r["half"]), abs=1e-3)


@pytest.fixture()
def machine() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / "machining_centre" / "scene.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=100)      # the part settles on the seat
    return model, data


def _run_until(model: mujoco.MjModel, data: mujoco.MjData, sensor: str, done, limit_s: float
               ) -> float:
    """Steps until done(sensor reading) holds; returns the elapsed time (s), inf if never."""
    t0 = data.time
    while data.time - t0 < limit_s:
        mujoco.mj_step(model, data)
        if done(_sensor(model, data, sensor)):
            return data.time - t0
    return float("inf")


def test_door_opens_and_closes_through_its_limit_switches(machine) -> None:
    model, data = machine
    data.ctrl[model.actuator("door").id] = model.jnt_range[model.joint("door").id, 1]
    t_open = _run_until(model, data, "door_pos", lambda q: q >= DOOR_OPEN_M, 3.0)
    data.ctrl[model.actuator("door").id] = 0.0
    t_close = _run_until(model, data, "door_pos", lambda q: q <= DOOR_CLOSED_M, 3.0)
    # travel 0.40 m at v_max = 100 N / 300 N s/m (README): 1.0 .. 1.5 s each way
    assert 0.9 <= t_open <= 1.4 and 0.9 <= t_close <= 1.4


@pytest.mark.parametrize("width", [0.04, 0.05, 0.06])
def test_clamp_holds_a_seated_part_without_moving_it(width: float) -> None:
    """The part is set down against the fixed jaw's reference, as the README says."""
    spec = mujoco.MjSpec.from_file(str(MODELS_DIR / "machining_centre" / "scene.xml"))
    half = width / 2
    spec.geom("part").size = [half, half, half]
    spec.body("part").pos = [0.0, FIXED_JAW_FACE_Y_M + half + 0.0005, 0.85 + half]
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=100)
    adr = model.jnt_qposadr[model.joint("part").id]
    before = data.qpos[adr:adr + 3].copy()
    weight = model.body("part").mass[0] * -model.opt.gravity[2]
    assert _sensor(model, data, "part_present") == pytest.approx(weight, rel=0.05)
    data.ctrl[model.actuator("clamp").id] = model.jnt_range[model.joint("clamp").id, 1]
    mujoco.mj_step(model, data, nstep=200)
    assert np.linalg.norm(data.qpos[adr:adr + 3] - before) < 1e-3
    assert _sensor(model, data, "part_present") == pytest.approx(weight, rel=0.05)
    # clamp_closed window of the README: the jaw stalls at 0.071 - w
    assert _sensor(model, data, "clamp_pos") == pytest.approx(0.071 - width, abs=1e-3)


def test_spindle_reaches_commanded_speed(machine) -> None:
    model, data = machine
    target = model.actuator("spindle").ctrlrange[1]
    data.ctrl[model.actuator("spindle").id] = target
    mujoco.mj_step(model, data, nstep=400)
    assert _sensor(model, data, "spindle_vel") == pytest.approx(target, rel=1e-3)


def test_fixture_approach_and_opening_geometry() -> None:
    model = mujoco.MjModel.from_xml_path(str(_device_file("machining_centre")))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.site("fixture").xpos, [0.0, 0.0, 0.85], atol=1e-12)
    np.testing.assert_allclose(data.site("approach").xpos, [0.45, 0.0, 0.90], atol=1e-12)
    # a ray along -x through the opening centre at the approach height reaches the fixture's
    # column: nothing of the machine is in the way but the closed door
    geomid = np.zeros(1, dtype=np.int32)
    origin = np.array([0.45, 0.0, 0.90])
    hit = mujoco.mj_ray(model, data, origin, np.array([-1.0, 0.0, 0.0]), None, 1, -1, geomid)
    assert model.geom(geomid[0]).name in {"door", "door_visual", "door_window"}
    assert hit == pytest.approx(0.45 - 0.265, abs=1e-9)


def test_pallet_board_top_is_at_the_contract_height() -> None:
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / "pallet" / "scene.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=200)
    adr = model.jnt_qposadr[model.joint("part").id]
    assert data.qpos[adr + 2] - model.geom("part").size[2] == pytest.approx(0.80, abs=5e-4)
    board = model.geom("board")
    np.testing.assert_allclose(2 * board.size[:2], [0.40, 0.30])

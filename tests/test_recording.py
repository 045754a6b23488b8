"""The Rerun recorder, checked by reading the .rrd back with Rerun's own reader.

References: MuJoCo itself (geom sizes, colours, xpos/xquat, geom_xpos/geom_xmat of the same run)
and the inputs handed to the recorder (signal changes, events, cycles).
"""

from __future__ import annotations

import math
import subprocess
import uuid
from collections import Counter
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.recording import Recorder, recording_id
from cell.recording.readback import Recording, read_recording
from cell.recording.replay import rerun_binary

DT_S = 0.002
DURATION_S = 2.0
RATE_HZ = 30.0
SEED = 20260
# Rerun stores positions and quaternions as float32: ~1.2e-7 relative.
F32_TOL = 2e-6

CELL_XML = """
<mujoco model="recording test">
  <option timestep="0.002"/>
  <asset>
    <mesh name="wedge" vertex="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1  0.1 0.1 0.05"/>
    <material name="green" rgba="0.1 0.8 0.2 1"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" rgba="0.3 0.3 0.3 1"/>
    <geom name="stand" type="box" pos="0 0 0.2" size="0.1 0.1 0.2" rgba="0.5 0.4 0.3 1"/>
    <body name="arm" pos="0 0 0.4">
      <joint name="j1" type="hinge" axis="0 0 1" damping="0.01"/>
      <geom name="upper" type="capsule" fromto="0 0 0 0.4 0 0.1" size="0.04" rgba="1 0.5 0 1"/>
      <geom name="hub" type="cylinder" size="0.06 0.03" rgba="0.2 0.2 0.2 1"/>
      <body name="fore" pos="0.4 0 0.1" quat="0.9238795 0 0.3826834 0">
        <joint name="j2" type="hinge" axis="0 1 0" damping="0.01"/>
        <geom name="fore_link" type="ellipsoid" size="0.15 0.04 0.03" pos="0.15 0 0"/>
        <geom name="tool" type="mesh" mesh="wedge" pos="0.3 0 0" material="green"/>
        <geom name="fore_collision" type="box" size="0.16 0.05 0.04" pos="0.15 0 0"
              group="3" rgba="0.5 0.5 0.9 0.4"/>
      </body>
    </body>
    <body name="cv1/part" pos="0.8 0.3 0.06">
      <freejoint/>
      <geom name="cv1/part_geom" type="sphere" size="0.05" rgba="0.7 0.7 0.7 1"/>
    </body>
    <body name="marker" mocap="true" pos="-0.5 0.5 0.5">
      <geom name="marker_geom" type="sphere" size="0.02" rgba="1 0 0 1" contype="0"
            conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>
"""

EXPECTED_KINDS = Counter({"plane": 1, "box": 2, "capsule": 1, "cylinder": 1, "ellipsoid": 1,
                          "mesh": 1, "sphere": 2})
# Each kind is drawn by this Rerun archetype (component prefix).
KIND_COMPONENT = {"plane": "Mesh3D", "mesh": "Mesh3D", "box": "Boxes3D", "capsule": "Capsules3D",
                  "cylinder": "Cylinders3D", "ellipsoid": "Ellipsoids3D", "sphere": "Ellipsoids3D"}
MUJOCO_KIND = {0: "plane", 2: "sphere", 3: "capsule", 4: "ellipsoid", 5: "cylinder", 6: "box",
               7: "mesh"}

SIGNALS = {"mc1.door_open": bool, "cv1.run": bool, "mc1.lamp": int, "r1.speed_override": float,
           "safety.state": str, "r1.in_zone.mc1": bool, "cycle_start": bool}
EVENTS = [(0.25, "INFO", "cycle_start", "part 1"), (0.5, "WARN", "interlock_wait", "mc1.door_open"),
          (1.1, "ERROR", "fault", "r1 gripper lost part"), (1.7, "INFO", "cycle_complete", "part 1")]
STATES = [(0.0, "idle"), (0.25, "pick"), (0.25, "pick"), (0.9, "load"), (1.6, "idle")]
LIMIT_FROM_S, LIMIT_TO_S = 1.0, 1.5   # a reduced-speed limit of 0.25 m/s is active in between
RECOLOUR_T_S, RECOLOUR_RGBA = 1.2, (0.2, 0.3, 0.9, 1.0)


def signal_changes(rng: np.random.Generator) -> list[tuple[float, str, object]]:
    """Seeded random changes of each signal, on the 2 ms step grid, sorted by time."""
    changes = []
    for k, (name, kind) in enumerate(SIGNALS.items()):
        times = np.sort(rng.choice(int(DURATION_S / DT_S), size=3 + k, replace=False)) * DT_S
        for i, t in enumerate(times):
            value = {bool: bool(i % 2 == 0), int: int(rng.integers(0, 4)),
                     float: float(rng.uniform(0, 1)), str: ["run", "slow", "stop"][i % 3]}[kind]
            changes.append((float(t), name, value))
    return sorted(changes, key=lambda c: c[0])


def run_cell(path: Path, *, seed: int = SEED, block_rows: int = 2048, model_xml: str = CELL_XML,
             duration_s: float = DURATION_S) -> dict:
    """Simulate the test cell with seeded random joint velocities and record it at RATE_HZ.

    Returns the model and MuJoCo's own poses at every recorded frame (the reference).
    """
    rng = np.random.default_rng(seed)
    model = mujoco.MjModel.from_xml_string(model_xml)
    data = mujoco.MjData(model)
    data.qvel[:2] = rng.uniform(-3.0, 3.0, size=2)
    rec = Recorder(model, recording_id_seed=f"test-cell:{seed}", rate_hz=RATE_HZ,
                   block_rows=block_rows)
    rec.log_static_geometry()
    rec.declare_states("cell", ["idle", "pick", "load", "unload"])
    reference = {"t": [], "xpos": [], "xquat": [], "geom_xpos": [], "geom_xmat": [], "qvel": []}
    all_changes = signal_changes(rng)
    changes = list(all_changes)
    events, states = list(EVENTS), list(STATES)
    recoloured = False
    part_geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "cv1/part_geom")
    while data.time <= duration_s + 1e-9:
        t = data.time
        if rec.due(t):
            mujoco.mj_forward(model, data)
            rec.frame(t, data)
            tcp = data.geom_xpos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "tool")]
            rec.robot(t, data.qpos[:2], data.qvel[:2], data.qfrc_passive[:2], tcp,
                      float(abs(data.qvel[0])), 0.25 if LIMIT_FROM_S <= t < LIMIT_TO_S else math.inf)
            for key in ("xpos", "xquat", "geom_xpos", "geom_xmat", "qvel"):
                reference[key].append(np.array(getattr(data, key)))
            reference["t"].append(t)
        while changes and changes[0][0] <= t + 1e-9:
            rec.signals([changes.pop(0)])
        while events and events[0][0] <= t + 1e-9:
            rec.event(*events.pop(0))
        while states and states[0][0] <= t + 1e-9:
            rec.state(states[0][0], "cell", states.pop(0)[1])
        if not recoloured and t >= RECOLOUR_T_S - 1e-9:
            rec.part_appearance(t, [part_geom], RECOLOUR_RGBA)
            recoloured = True
        mujoco.mj_step(model, data)
    rec.cycle_complete(1.7, 1, 1.45)
    rec.cycle_complete(1.9, 2, 0.2)
    rec.save(path)
    return {"model": model, "rec": rec, "ref": {k: np.array(v) for k, v in reference.items()},
            "changes": all_changes}


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> dict:
    path = tmp_path_factory.mktemp("rec") / "cell.rrd"
    out = run_cell(path)
    out["path"] = path
    out["recording"] = read_recording(path)
    return out


def body_id(model: mujoco.MjModel, name: str) -> int:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)


def geom_id(model: mujoco.MjModel, name: str) -> int:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)


# ---- the entity tree ----------------------------------------------------------------------------
EXPECTED_ENTITIES = [
    "/world/arm", "/world/fore", "/world/cv1\\/part", "/world/marker",
    "/world/world/floor", "/world/world/stand", "/world/arm/upper", "/world/arm/hub",
    "/world/fore/fore_link", "/world/fore/tool", "/world/fore/fore_collision",
    "/world/cv1\\/part/part_geom", "/world/marker/marker_geom",
    "/robot/r1/joint/q/0", "/robot/r1/joint/q/1", "/robot/r1/joint/qd/0", "/robot/r1/joint/qd/1",
    "/robot/r1/joint/tau/0", "/robot/r1/joint/tau/1", "/robot/r1/tcp/path",
    "/robot/r1/tcp/speed", "/robot/r1/tcp/speed_limit",
    "/signals/mc1/door_open", "/signals/cv1/run", "/signals/mc1/lamp",
    "/signals/r1/speed_override", "/signals/safety/state", "/signals/r1/in_zone.mc1",
    "/signals/cell/cycle_start", "/state/cell", "/events", "/cycles",
]


@pytest.mark.parametrize("entity", EXPECTED_ENTITIES)
def test_entity_tree_has(run: dict, entity: str) -> None:
    assert entity in run["recording"].entities


def test_entity_tree_has_nothing_else(run: dict) -> None:
    assert run["recording"].entities == set(EXPECTED_ENTITIES) | {"/"}


def test_only_the_sim_time_timeline(run: dict) -> None:
    timelines = {tuple(c.timeline_names) for chunks in run["recording"].chunks.values()
                 for c in chunks}
    assert timelines == {(), ("sim_time",)}


def test_recording_id_is_uuid5_of_the_seed(run: dict) -> None:
    rec: Recording = run["recording"]
    assert rec.recording_id == recording_id(f"test-cell:{SEED}")
    assert uuid.UUID(rec.recording_id).version == 5
    assert rec.application_id == "workcell"


def test_default_blueprint_views(run: dict) -> None:
    classes = Counter(run["recording"].view_classes())
    assert classes["3D"] == 1 and classes["TextLog"] >= 1 and classes["TimeSeries"] >= 4


# ---- static geometry against the model ----------------------------------------------------------
def test_geometry_kinds_match_the_model(run: dict) -> None:
    model, rec = run["model"], run["recording"]
    kinds = Counter(rec.static(run["rec"].geom_entity(g), "mujoco_geom_type")[0]
                    for g in range(model.ngeom))
    assert kinds == Counter(MUJOCO_KIND[int(k)] for k in model.geom_type) == EXPECTED_KINDS


@pytest.mark.parametrize("name", ["floor", "stand", "upper", "hub", "fore_link", "tool",
                                  "fore_collision", "cv1/part_geom", "marker_geom"])
def test_geom_shape_matches_the_model(run: dict, name: str) -> None:
    model, rec = run["model"], run["recording"]
    g = geom_id(model, name)
    kind = MUJOCO_KIND[int(model.geom_type[g])]
    entity = run["rec"].geom_entity(g)
    arch = KIND_COMPONENT[kind]
    assert any(c.startswith(arch + ":") for c in rec.components(entity))
    size = model.geom_size[g]
    if kind == "box":
        np.testing.assert_allclose(rec.static(entity, "Boxes3D:half_sizes")[0], size, rtol=F32_TOL)
    elif kind in ("sphere", "ellipsoid"):
        expected = [size[0]] * 3 if kind == "sphere" else size
        np.testing.assert_allclose(rec.static(entity, "Ellipsoids3D:half_sizes")[0], expected,
                                   rtol=F32_TOL)
    elif kind in ("capsule", "cylinder"):
        np.testing.assert_allclose(rec.static(entity, f"{arch}:lengths")[0], 2 * size[1],
                                   rtol=F32_TOL)
        np.testing.assert_allclose(rec.static(entity, f"{arch}:radii")[0], size[0], rtol=F32_TOL)
    elif kind == "mesh":
        mesh = int(model.geom_dataid[g])
        assert len(rec.static(entity, "Mesh3D:vertex_positions")) == model.mesh_vertnum[mesh]
        assert len(rec.static(entity, "Mesh3D:triangle_indices")) == model.mesh_facenum[mesh]
    elif kind == "plane":
        assert len(rec.static(entity, "Mesh3D:vertex_positions")) == 4


@pytest.mark.parametrize("name", ["floor", "stand", "upper", "tool", "cv1/part_geom"])
def test_geom_colour_matches_the_model(run: dict, name: str) -> None:
    model, rec = run["model"], run["recording"]
    g = geom_id(model, name)
    mat = int(model.geom_matid[g])
    rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g]
    component = "Mesh3D:albedo_factor" if model.geom_type[g] in (0, 7) else None
    component = component or next(c for c in rec.components(run["rec"].geom_entity(g))
                                  if c.endswith(":colors"))
    packed = int(rec.latest_at(run["rec"].geom_entity(g), component, 0.0))
    got = [(packed >> s) & 0xFF for s in (24, 16, 8, 0)]
    np.testing.assert_array_equal(got, np.round(np.asarray(rgba, dtype=float) * 255))


def test_part_changes_colour_when_told(run: dict) -> None:
    rec, model = run["recording"], run["model"]
    entity = run["rec"].geom_entity(geom_id(model, "cv1/part_geom"))
    t, values = rec.series(entity, "Ellipsoids3D:colors")
    assert len(t) == 2 and t[0] == 0.0 and abs(t[1] - RECOLOUR_T_S) <= DT_S
    assert [(int(values[1]) >> s) & 0xFF for s in (24, 16, 8, 0)] == \
        [round(c * 255) for c in RECOLOUR_RGBA]


# ---- poses on the timeline against MuJoCo -------------------------------------------------------
def test_frame_count_is_duration_times_rate(run: dict) -> None:
    expected = math.floor(DURATION_S * RATE_HZ) + 1
    assert run["rec"].frame_count == expected == len(run["ref"]["t"])
    t, _ = run["recording"].series("/world/arm", "Transform3D:translation")
    assert len(t) == expected
    # each frame is the first 2 ms step at or after k / rate
    np.testing.assert_allclose(t, np.ceil(np.arange(expected) / RATE_HZ / DT_S - 1e-6) * DT_S,
                               atol=1e-9)


FRAMES = [0, 1, 17, 33, 60]


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("body", ["arm", "fore", "cv1/part", "marker"])
def test_body_pose_equals_mujoco(run: dict, body: str, frame: int) -> None:
    model, rec, ref = run["model"], run["recording"], run["ref"]
    b = body_id(model, body)
    t = ref["t"][frame]
    entity = run["rec"].body_entity(b)
    pos = rec.latest_at(entity, "Transform3D:translation", t)
    quat_xyzw = np.asarray(rec.latest_at(entity, "Transform3D:quaternion", t))
    np.testing.assert_allclose(pos, ref["xpos"][frame, b], atol=F32_TOL)
    np.testing.assert_allclose(quat_xyzw[[3, 0, 1, 2]], ref["xquat"][frame, b], atol=F32_TOL)


def test_resting_body_is_sent_once(run: dict) -> None:
    t, _ = run["recording"].series("/world/marker", "Transform3D:translation")
    assert len(t) == 1


def quat_to_mat(xyzw: np.ndarray) -> np.ndarray:
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(xyzw, dtype=float)[[3, 0, 1, 2]])
    return m.reshape(3, 3)


@pytest.mark.parametrize("frame", [5, 44])
@pytest.mark.parametrize("name", ["upper", "hub", "fore_link", "tool"])
def test_geom_world_pose_composes_like_mujoco(run: dict, name: str, frame: int) -> None:
    """world_T_body (timeline) @ body_T_geom (static) == MuJoCo's geom_xpos / geom_xmat."""
    model, rec, ref = run["model"], run["recording"], run["ref"]
    g = geom_id(model, name)
    t = ref["t"][frame]
    body = run["rec"].body_entity(int(model.geom_bodyid[g]))
    geom = run["rec"].geom_entity(g)
    w_R_b = quat_to_mat(rec.latest_at(body, "Transform3D:quaternion", t))
    w_p_b = np.asarray(rec.latest_at(body, "Transform3D:translation", t))
    b_R_g = quat_to_mat(rec.static(geom, "Transform3D:quaternion")[0])
    b_p_g = np.asarray(rec.static(geom, "Transform3D:translation")[0])
    np.testing.assert_allclose(w_p_b + w_R_b @ b_p_g, ref["geom_xpos"][frame, g], atol=1e-5)
    np.testing.assert_allclose(w_R_b @ b_R_g, ref["geom_xmat"][frame, g].reshape(3, 3), atol=1e-5)
    if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE:
        # Rerun's capsule runs from its translation along +z for `length`: MuJoCo's end caps.
        start = np.asarray(rec.static(geom, "Capsules3D:translations")[0])
        length = rec.static(geom, "Capsules3D:lengths")[0]
        ends = [w_p_b + w_R_b @ (b_p_g + b_R_g @ (start + [0, 0, s])) for s in (0.0, length)]
        axis = ref["geom_xmat"][frame, g].reshape(3, 3)[:, 2] * model.geom_size[g][1]
        np.testing.assert_allclose(ends[0], ref["geom_xpos"][frame, g] - axis, atol=1e-5)
        np.testing.assert_allclose(ends[1], ref["geom_xpos"][frame, g] + axis, atol=1e-5)


@pytest.mark.parametrize("entity, component", [
    ("/robot/r1/joint/q/0", "Scalars:scalars"), ("/robot/r1/joint/tau/1", "Scalars:scalars"),
    ("/robot/r1/tcp/speed", "Scalars:scalars"), ("/robot/r1/tcp/path", "Points3D:positions")])
def test_robot_series_one_row_per_frame(run: dict, entity: str, component: str) -> None:
    t, _ = run["recording"].series(entity, component)
    np.testing.assert_allclose(t, run["ref"]["t"], atol=1e-9)


def test_robot_series_values(run: dict) -> None:
    rec, ref = run["recording"], run["ref"]
    _, qd = rec.series("/robot/r1/joint/qd/1", "Scalars:scalars")
    np.testing.assert_allclose(qd, [v for v in ref["qvel"][:, 1]], rtol=1e-12)
    t, limit = rec.series("/robot/r1/tcp/speed_limit", "Scalars:scalars")
    active = (ref["t"] >= LIMIT_FROM_S) & (ref["t"] < LIMIT_TO_S)
    np.testing.assert_allclose(t, ref["t"][active], atol=1e-9)
    assert all(v == 0.25 for v in limit)
    # the limit ends: one Clear (a hole in the plot) at the first frame without it
    t_clear, _ = rec.series("/robot/r1/tcp/speed_limit", "Clear:is_recursive")
    np.testing.assert_allclose(t_clear, [ref["t"][ref["t"] >= LIMIT_TO_S][0]])
    _, path = rec.series("/robot/r1/tcp/path", "Points3D:positions")
    g = geom_id(run["model"], "tool")
    np.testing.assert_allclose(path, ref["geom_xpos"][:, g], atol=F32_TOL)


# ---- change-driven series against the inputs ----------------------------------------------------
@pytest.mark.parametrize("name", sorted(SIGNALS))
def test_signal_rows_equal_changes(run: dict, name: str) -> None:
    device, _, rest = name.partition(".") if "." in name else ("cell", "", name)
    entity = f"/signals/{device}/{rest}"
    expected = [(t, v) for t, n, v in run["changes"] if n == name]
    component = "TextLog:text" if SIGNALS[name] is str else "Scalars:scalars"
    t, values = run["recording"].series(entity, component)
    assert len(t) == len(expected)
    np.testing.assert_allclose(t, [e[0] for e in expected], atol=1e-9)
    if SIGNALS[name] is str:
        assert values == [e[1] for e in expected]
    else:
        np.testing.assert_allclose(values, [float(e[1]) for e in expected])


@pytest.mark.parametrize("event", EVENTS)
def test_every_event_is_in_the_text_log(run: dict, event: tuple) -> None:
    t, level, kind, detail = event
    rec = run["recording"]
    times, texts = rec.series("/events", "TextLog:text")
    _, levels = rec.series("/events", "TextLog:level")
    rows = [(round(ti, 9), lv, tx) for ti, lv, tx in zip(times, levels, texts)]
    assert (round(t, 9), level, f"{kind}: {detail}") in rows
    assert len(rows) == len(EVENTS)


def test_state_changes_with_index(run: dict) -> None:
    t, text = run["recording"].series("/state/cell", "TextLog:text")
    _, index = run["recording"].series("/state/cell", "Scalars:scalars")
    assert text == ["idle", "pick", "load", "idle"]
    assert list(index) == [0, 1, 2, 0]
    np.testing.assert_allclose(t, [0.0, 0.25, 0.9, 1.6])


def test_cycle_markers(run: dict) -> None:
    t, cycle = run["recording"].series("/cycles", "Scalars:scalars")
    _, part = run["recording"].series("/cycles", "part_id")
    np.testing.assert_allclose(t, [1.7, 1.9])
    np.testing.assert_allclose(cycle, [1.45, 0.2])
    assert list(part) == [1, 2]


# ---- determinism --------------------------------------------------------------------------------
def rrd_compare(a: Path, b: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(rerun_binary()), "rrd", "compare", str(a), str(b)],
                          capture_output=True, text=True, timeout=60)


def test_same_run_gives_the_same_recording(run: dict, tmp_path: Path) -> None:
    again = tmp_path / "again.rrd"
    run_cell(again, block_rows=2048)
    result = rrd_compare(run["path"], again)
    assert result.returncode == 0, result.stderr[-2000:]


def test_different_run_gives_a_different_recording(run: dict, tmp_path: Path) -> None:
    other = tmp_path / "other.rrd"
    run_cell(other, seed=SEED + 1)
    assert rrd_compare(run["path"], other).returncode != 0


def test_small_blocks_give_the_same_rows(run: dict, tmp_path: Path) -> None:
    chunked = tmp_path / "chunked.rrd"
    run_cell(chunked, block_rows=7)
    small, big = read_recording(chunked), run["recording"]
    assert len(small.chunks["/world/arm"]) > len(big.chunks["/world/arm"])
    for entity, component in [("/world/fore", "Transform3D:quaternion"),
                              ("/world/marker", "Transform3D:translation"),
                              ("/robot/r1/joint/qd/1", "Scalars:scalars")]:
        t_small, v_small = small.series(entity, component)
        t_big, v_big = big.series(entity, component)
        np.testing.assert_array_equal(t_small, t_big)
        np.testing.assert_array_equal(np.asarray(v_small), np.asarray(v_big))

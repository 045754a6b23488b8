"""Recording the arm6 scene under seeded random servo targets, read back with Rerun's reader.

Reference: MuJoCo's own poses of the same run (xpos/xquat of every link, the `tcp` site).
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cell.errors import RecordingError
from cell.paths import MODELS_DIR
from cell.recording import Recorder
from cell.recording.readback import read_recording

SCENE = MODELS_DIR / "arm6" / "scene.xml"
DURATION_S = 1.0
RATE_HZ = 30.0
TARGET_PERIOD_S = 0.25     # a new random servo target every quarter second
SEED = 7
F32_TOL = 2e-6
KIND = {0: "plane", 2: "sphere", 3: "capsule", 4: "ellipsoid", 5: "cylinder", 6: "box", 7: "mesh"}


def run_arm6(path: Path, seed: int = SEED, spool: bool = False) -> dict:
    model = mujoco.MjModel.from_xml_path(str(SCENE))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(seed)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    tcp = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "tcp")
    rec = Recorder(model, recording_id_seed=f"arm6:{seed}", rate_hz=RATE_HZ,
                   block_rows=8 if spool else 2048, path=path if spool else None)
    rec.log_static_geometry()
    ref: dict[str, list] = {"t": [], "xpos": [], "xquat": [], "tcp": []}
    next_target = 0.0
    while data.time <= DURATION_S + 1e-9:
        if data.time >= next_target - 1e-9:
            data.ctrl[:] = rng.uniform(0.3 * lo, 0.3 * hi)
            next_target += TARGET_PERIOD_S
        if rec.due(data.time):
            mujoco.mj_forward(model, data)
            speed = float(np.linalg.norm(data.site_xpos[tcp]))
            rec.frame(data.time, data)
            rec.robot(data.time, data.qpos, data.qvel, data.actuator_force, data.site_xpos[tcp],
                      speed, 0.25)
            for key, value in (("t", data.time), ("xpos", data.xpos), ("xquat", data.xquat),
                               ("tcp", data.site_xpos[tcp])):
                ref[key].append(np.array(value))
        mujoco.mj_step(model, data)
    rec.save(None if spool else path)
    return {"model": model, "rec": rec, "ref": {k: np.array(v) for k, v in ref.items()}}


@pytest.fixture(scope="module")
def arm6(tmp_path_factory: pytest.TempPathFactory) -> dict:
    if not SCENE.exists():
        pytest.fail(f"{SCENE} is missing")
    path = tmp_path_factory.mktemp("arm6") / "arm6.rrd"
    out = run_arm6(path)
    out["recording"] = read_recording(path)
    return out


def test_every_geom_is_logged_once_with_its_kind(arm6: dict) -> None:
    model, rec = arm6["model"], arm6["recording"]
    entities = [arm6["rec"].geom_entity(g) for g in range(model.ngeom)]
    assert len(set(entities)) == model.ngeom
    logged = Counter(rec.static(e, "mujoco_geom_type")[0] for e in entities)
    assert logged == Counter(KIND[int(k)] for k in model.geom_type)


@pytest.mark.parametrize("body", ["link1", "link2", "link3", "link4", "link5", "link6"])
@pytest.mark.parametrize("frame", [3, 17, 30])
def test_link_pose_equals_mujoco(arm6: dict, body: str, frame: int) -> None:
    model, rec, ref = arm6["model"], arm6["recording"], arm6["ref"]
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
    entity = arm6["rec"].body_entity(b)
    t = ref["t"][frame]
    np.testing.assert_allclose(rec.latest_at(entity, "Transform3D:translation", t),
                               ref["xpos"][frame, b], atol=F32_TOL)
    xyzw = np.asarray(rec.latest_at(entity, "Transform3D:quaternion", t))
    np.testing.assert_allclose(xyzw[[3, 0, 1, 2]], ref["xquat"][frame, b], atol=F32_TOL)


def test_static_base_has_one_static_pose(arm6: dict) -> None:
    model, rec = arm6["model"], arm6["recording"]
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "arm6")
    entity = arm6["rec"].body_entity(b)
    assert rec.series(entity, "Transform3D:translation")[0].size == 0
    np.testing.assert_allclose(rec.static(entity, "Transform3D:translation")[0],
                               arm6["ref"]["xpos"][0, b], atol=F32_TOL)


def content(rec) -> dict[tuple[str, str], tuple[list, list, list | None]]:
    """Every (entity, component): its times, its values and its static value."""
    return {(e, c): (rec.series(e, c)[0].tolist(), rec.series(e, c)[1], rec.static(e, c))
            for e in rec.entities for c in rec.components(e)}


def test_streamed_recording_has_the_same_content(arm6: dict, tmp_path: Path) -> None:
    """Streaming to the file as small blocks fill gives the rows of the in-memory recording."""
    streamed = tmp_path / "streamed.rrd"
    run_arm6(streamed, spool=True)
    a, b = read_recording(streamed), arm6["recording"]
    assert a.recording_id == b.recording_id
    assert Counter(a.view_classes()) == Counter(b.view_classes())
    assert content(a) == content(b)


def test_save_path_must_match_the_streamed_one(tmp_path: Path) -> None:
    rec = Recorder(mujoco.MjModel.from_xml_path(str(SCENE)), recording_id_seed="x",
                   path=tmp_path / "a.rrd")
    with pytest.raises(RecordingError, match="streams to"):
        rec.save(tmp_path / "b.rrd")


@pytest.mark.parametrize("quantity", ["q", "qd", "tau"])
@pytest.mark.parametrize("joint", range(6))
def test_joint_series_rows(arm6: dict, quantity: str, joint: int) -> None:
    t, _ = arm6["recording"].series(f"/robot/r1/joint/{quantity}/{joint}", "Scalars:scalars")
    assert len(t) == math.floor(DURATION_S * RATE_HZ) + 1


def test_tcp_path_is_the_tcp_site(arm6: dict) -> None:
    _, path = arm6["recording"].series("/robot/r1/tcp/path", "Points3D:positions")
    np.testing.assert_allclose(path, arm6["ref"]["tcp"], atol=F32_TOL)


def test_collision_geoms_hidden_in_the_default_view(arm6: dict) -> None:
    """Group-3 geoms get an EntityBehavior(visible=False) override, as MuJoCo hides them."""
    model, rec = arm6["model"], arm6["recording"]
    hidden = {chunk.entity_path.split("/overrides", 1)[1].removesuffix("/visualizers")
              for chunk in rec.blueprint_chunks
              if "EntityBehavior:visible" in chunk.to_record_batch().schema.names}
    expected = {arm6["rec"].geom_entity(g) for g in range(model.ngeom) if model.geom_group[g] >= 3}
    assert hidden == expected and expected


# ---- errors -------------------------------------------------------------------------------------
@pytest.fixture
def fresh() -> Recorder:
    rec = Recorder(mujoco.MjModel.from_xml_path(str(SCENE)), recording_id_seed="errors")
    rec.log_static_geometry()
    return rec


def test_static_geom_cannot_change_colour(fresh: Recorder) -> None:
    pedestal = mujoco.mj_name2id(fresh.model, mujoco.mjtObj.mjOBJ_GEOM, "pedestal")
    with pytest.raises(RecordingError, match="static body"):
        fresh.part_appearance(0.1, [pedestal], (1, 0, 0, 1))


def test_declared_static_geom_can_change_colour(tmp_path: Path) -> None:
    model = mujoco.MjModel.from_xml_path(str(SCENE))
    pedestal = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "pedestal")
    rec = Recorder(model, recording_id_seed="lamp")
    rec.log_static_geometry(changing_colour=[pedestal])
    rec.part_appearance(0.5, [pedestal], (1.0, 0.0, 0.0, 1.0))
    recording = read_recording(rec.save(tmp_path / "lamp.rrd"))
    t, colours = recording.series(rec.geom_entity(pedestal), "Boxes3D:colors")
    np.testing.assert_allclose(t, [0.0, 0.5])
    assert int(colours[1]) == 0xFF0000FF
    assert recording.static(rec.geom_entity(pedestal), "Boxes3D:half_sizes") is not None


def test_unknown_geom_cannot_change_colour(fresh: Recorder) -> None:
    with pytest.raises(RecordingError, match="not a drawable geom"):
        fresh.part_appearance(0.1, [fresh.model.ngeom + 5], (1, 0, 0, 1))


def test_geometry_logged_twice(fresh: Recorder) -> None:
    with pytest.raises(RecordingError, match="already called"):
        fresh.log_static_geometry()


def test_unknown_event_level_names_the_valid_ones(fresh: Recorder) -> None:
    with pytest.raises(RecordingError, match="INFO, WARN, ERROR"):
        fresh.event(0.0, "LOUD", "x", "y")


def test_save_into_missing_folder(fresh: Recorder, tmp_path: Path) -> None:
    with pytest.raises(RecordingError, match="does not exist"):
        fresh.save(tmp_path / "no" / "such" / "run.rrd")


def test_no_logging_after_save(fresh: Recorder, tmp_path: Path) -> None:
    fresh.save(tmp_path / "done.rrd")
    with pytest.raises(RecordingError, match="already saved"):
        fresh.event(0.0, "INFO", "x", "y")


@pytest.mark.parametrize("rate", [0.0, -30.0, math.inf, math.nan])
def test_bad_rate(rate: float) -> None:
    with pytest.raises(RecordingError, match="rate_hz"):
        Recorder(mujoco.MjModel.from_xml_path(str(SCENE)), recording_id_seed="x", rate_hz=rate)

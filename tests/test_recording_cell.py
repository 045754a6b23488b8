"""The recording of a whole cell run (`run_scenario(..., rrd=PATH)`), read back with Rerun's reader.

References: the compiled MuJoCo model (geoms and their kinds), the run's signal image (every
change), the JSON report (events, cycle times), the plant's colour constants, finite differences
of the recorded TCP path, and Rerun's own `rerun rrd compare` for determinism.
"""

from __future__ import annotations

import subprocess
from collections import Counter
from pathlib import Path

import mujoco
import numpy as np
import pytest

import cell.recording.session as session
from cell.build.assemble import FINISHED_RGBA, RAW_RGBA
from cell.cli import EXIT_BAD_INPUT, main
from cell.recording import recording_id
from cell.recording.geometry import GEOM_KIND
from cell.recording.readback import Recording, read_recording
from cell.recording.replay import rerun_binary
from cell.report import cycle_times
from cell.runner import run_scenario
from cell.sim.plant import LAMP_RGBA

PARTS = 2
DURATION_S = 60.0          # enough for 2 parts of the default scenario (done at ~43 s)
SHORT_S = 3.0              # the determinism runs
SEED = 1
RATE_HZ = 30.0             # the recording specification: default frame rate
SERVO_PERIOD_S = 1.0 / 250.0   # scenario run.path_rate_hz: frames fall on servo ticks
SCALARS, TEXT = "Scalars:scalars", "TextLog:text"


def recorded_run(path: Path, **kwargs) -> tuple[dict, object]:
    """run_scenario with rrd=path; also returns the cell (caught on its way to the recorder)."""
    caught: dict = {}
    real = session.finish_recording

    def finish(cell, recorder, report, rrd):
        caught["cell"] = cell
        return real(cell, recorder, report, rrd)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(session, "finish_recording", finish)
        report = run_scenario(kwargs.pop("name", None), rrd=str(path), **kwargs)
    return report, caught["cell"]


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> dict:
    path = tmp_path_factory.mktemp("cellrec") / "run.rrd"
    report, cell = recorded_run(path, parts=PARTS, duration_s=DURATION_S, seed=SEED)
    return {"path": path, "report": report, "cell": cell, "rec": read_recording(path)}


def changes_of(cell, name: str) -> list:
    return [(t, v) for t, n, v in cell.image.changes if n == name]


def signal_rows(rec: Recording, name: str, is_text: bool) -> tuple[np.ndarray, list]:
    from cell.recording.paths import signal_entity
    return rec.series(signal_entity(name), TEXT if is_text else SCALARS)


# ---- the run itself -------------------------------------------------------------------------------
def test_the_run_made_parts(run: dict) -> None:
    assert run["report"]["parts_completed"] == PARTS


# ---- entity tree ----------------------------------------------------------------------------------
def expected_entities(cell) -> set[str]:
    from cell.recording import paths
    m = cell.cmap.model
    world = {paths.geom_entity(m, g) for g in range(m.ngeom)}
    world |= {paths.body_entity(m, int(m.geom_bodyid[g])) for g in range(m.ngeom)
              if m.geom_bodyid[g] != 0}
    robot = {paths.joint_entity("r1", q, i) for q in ("q", "qd", "tau") for i in range(6)}
    robot |= {paths.tcp_entity("r1", w) for w in ("path", "speed", "speed_limit")}
    world.add(paths.work_volume_entity("r1"))
    signals = {paths.signal_entity(n) for n in cell.image.names()}
    states = {paths.state_entity(c) for c in ("cv1", "mc1", "robot_centred",
                                              "robot_centred.pallet")}
    return {"/", "/events", "/cycles", "/run"} | world | robot | signals | states


def test_entity_tree(run: dict) -> None:
    assert run["rec"].entities == expected_entities(run["cell"])


def test_work_volume_is_around_the_robot_base(run: dict) -> None:
    """The envelope points lie within arm6's reach (a1 + a2 + |(a3, d4)|, dh.toml) of the J1
    axis through the base in the model (MuJoCo's body position)."""
    from cell.recording.paths import work_volume_entity
    pts = np.asarray(run["rec"].static(work_volume_entity("r1"), "Points3D:positions"),
                     dtype=float).reshape(-1, 3)
    m = run["cell"].cmap.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    base = data.xpos[m.body("r1/arm6").id]
    radial = np.hypot(pts[:, 0] - base[0], pts[:, 1] - base[1])
    assert len(pts) > 1000 and radial.max() <= 0.05 + 0.45 + np.hypot(0.04, 0.42) + 1e-6
    assert radial.max() > 0.9


def test_speed_limit_only_when_reduced_speed(run: dict) -> None:
    """No reduced speed in this run: the limit series holds no value (inf is not a point)."""
    assert not any(v for _, v in changes_of(run["cell"], "r1.reduced_speed"))
    assert len(run["rec"].series("/robot/r1/tcp/speed_limit", SCALARS)[0]) == 0


def test_only_the_sim_time_timeline(run: dict) -> None:
    names = {tuple(c.timeline_names) for chunks in run["rec"].chunks.values() for c in chunks}
    assert names == {(), ("sim_time",)}


def test_recording_id_from_scenario_and_seed(run: dict) -> None:
    assert run["rec"].recording_id == recording_id(f"workcell run robot_centred seed={SEED}")


def test_default_blueprint_views(run: dict) -> None:
    classes = Counter(run["rec"].view_classes())
    assert classes["3D"] == 1 and classes["TextLog"] >= 2 and classes["TextDocument"] == 1
    assert classes["TimeSeries"] >= 4 + 5   # robot q, qd, tau, speed + signals of 5 devices


# ---- static geometry -------------------------------------------------------------------------------
def test_geometry_number_and_kinds_match_the_model(run: dict) -> None:
    m = run["cell"].cmap.model
    rec: Recording = run["rec"]
    recorded = Counter()
    ids = set()
    for entity in rec.entities:
        kind = rec.static(entity, "mujoco_geom_type")
        if kind is not None:
            recorded[kind[0]] += 1
            ids.add(rec.static(entity, "mujoco_geom_id")[0])
    assert recorded == Counter(GEOM_KIND[int(t)] for t in m.geom_type)
    assert ids == set(range(m.ngeom))


# ---- frames and robot series ----------------------------------------------------------------------
def test_frame_count_is_duration_times_rate(run: dict) -> None:
    sim_t = run["report"]["sim_time_s"]
    t, _ = run["rec"].series("/robot/r1/joint/q/0", SCALARS)
    assert len(t) == int(np.floor(sim_t * RATE_HZ + 1e-6)) + 1
    k = np.arange(len(t))
    lag = t - k / RATE_HZ           # each frame at the first servo tick at or after k / rate
    assert lag.min() >= -1e-6 and lag.max() < SERVO_PERIOD_S + 1e-6


@pytest.mark.parametrize("joint", range(6))
def test_joint_rows_match_mujoco_q_at_the_end(run: dict, joint: int) -> None:
    """The last frame (the run's end state) holds MuJoCo's q of that joint."""
    cell = run["cell"]
    q_end = cell.plant.d.qpos[cell.cmap.robot_qpos[joint]]
    _, q = run["rec"].series(f"/robot/r1/joint/q/{joint}", SCALARS)
    assert q[-1] == pytest.approx(q_end, abs=1e-9)


def test_tcp_speed_matches_the_recorded_path(run: dict) -> None:
    """Measured speed (instantaneous, from MuJoCo) vs the recorded TCP positions: its integral
    equals the path length (sum of chords, Richardson-extrapolated), and pointwise it agrees with
    the central difference except where the servo accelerates hard within a frame."""
    rec: Recording = run["rec"]
    t, p = rec.series("/robot/r1/tcp/path", "Points3D:positions")
    _, speed = rec.series("/robot/r1/tcp/speed", SCALARS)
    p, speed = np.asarray(p, dtype=float), np.asarray(speed)
    chords = np.linalg.norm(np.diff(p, axis=0), axis=1).sum()
    chords_2 = np.linalg.norm(np.diff(p[::2], axis=0), axis=1).sum()
    length = chords + (chords - chords_2) / 3.0      # chord error ~ h^2: Richardson
    assert speed.max() > 0.3 and length > 1.0        # the robot did move
    assert np.trapezoid(speed, t) == pytest.approx(length, rel=0.02)
    fd = np.linalg.norm(p[2:] - p[:-2], axis=1) / (t[2:] - t[:-2])
    err = np.abs(speed[1:-1] - fd)
    assert np.median(err) < 0.002 and np.percentile(err, 95) < 0.04   # m/s


# ---- change-driven series -------------------------------------------------------------------------
def test_every_signal_has_one_row_per_change_plus_initial(run: dict) -> None:
    cell, rec = run["cell"], run["rec"]
    img = cell.image
    want = {n: len(changes_of(cell, n)) + 1 for n in img.names()}
    got = {n: len(signal_rows(rec, n, img.type_of(n) is str)[0]) for n in img.names()}
    assert got == want


@pytest.mark.parametrize("name", ["cv1.run", "mc1.door_open", "mc1.lamp", "r1.busy",
                                  "robot_centred.state", "robot_centred.waiting_for"])
def test_signal_values_and_times(run: dict, name: str) -> None:
    cell = run["cell"]
    is_text = cell.image.type_of(name) is str
    t, values = signal_rows(run["rec"], name, is_text)
    changes = changes_of(cell, name)
    assert t[0] == 0.0
    np.testing.assert_allclose(t[1:], [c[0] for c in changes], atol=1e-9)
    expected = [v if is_text else float(v) for _, v in changes]
    assert values[1:] == expected
    assert values[-1] == (cell.image[name] if is_text else float(cell.image[name]))


@pytest.mark.parametrize("controller", ["cv1", "mc1", "robot_centred"])
def test_controller_state_series(run: dict, controller: str) -> None:
    cell = run["cell"]
    changes = changes_of(cell, f"{controller}.state")
    t, states = run["rec"].series(f"/state/{controller}", TEXT)
    assert len(states) == len(changes) + 1 and len(changes) > 2
    assert states[1:] == [v for _, v in changes]
    _, index = run["rec"].series(f"/state/{controller}", SCALARS)
    assert len(set(index)) == len(set(states))


def test_every_report_event_in_the_text_log_once(run: dict) -> None:
    t, text = run["rec"].series("/events", TEXT)
    _, levels = run["rec"].series("/events", "TextLog:level")
    logged = Counter(zip(np.round(t, 6), levels, text))
    events = run["report"]["events"]
    want = Counter((e["t"], e["level"], f"{e['kind']}: {e['detail']}") for e in events)
    assert {e["kind"] for e in events} >= {"part_released", "part_machined", "part_completed"}
    assert logged == want


def test_a_cycle_marker_per_completed_part(run: dict) -> None:
    ledger = run["cell"].plant.ledger
    t, ct = run["rec"].series("/cycles", SCALARS)
    done = sorted(p.completed_s for p in ledger.parts if p.completed_s is not None)
    np.testing.assert_allclose(t, done, atol=1e-9)
    np.testing.assert_allclose(ct, cycle_times(ledger), atol=1e-9)
    assert ct[0] == pytest.approx(run["report"]["first_part_s"])


def test_parts_change_colour_when_machined(run: dict) -> None:
    """At each part_machined event its geom turns from the raw to the finished colour."""
    cell, rec = run["cell"], run["rec"]
    from cell.recording.paths import geom_entity
    machined = [e for e in run["report"]["events"] if e["kind"] == "part_machined"]
    assert len(machined) >= PARTS
    for e in machined[:1]:
        part = cell.plant.ledger.parts[int(e["detail"].split()[1])]
        entity = geom_entity(cell.cmap.model, int(cell.cmap.part_geoms[part.body]))
        before = rec.latest_at(entity, "Boxes3D:colors", e["t"] - 0.05)
        after = rec.latest_at(entity, "Boxes3D:colors", e["t"])
        assert before == _u32(RAW_RGBA) and after == _u32(FINISHED_RGBA)


def test_lamp_colour_follows_the_lamp_signal(run: dict) -> None:
    """The lamp geom shows the plant's colour for `mc1.lamp` from the next frame on."""
    cell, rec = run["cell"], run["rec"]
    from cell.recording.paths import geom_entity
    lamp = int(cell.cmap.machines[0].lamp_geom)
    component = {"box": "Boxes3D:colors", "cylinder": "Cylinders3D:colors",
                 "sphere": "Ellipsoids3D:colors"}[GEOM_KIND[int(cell.cmap.model.geom_type[lamp])]]
    entity = geom_entity(cell.cmap.model, lamp)
    changes = changes_of(cell, "mc1.lamp")
    ends = [t for t, _ in changes[1:]] + [run["report"]["sim_time_s"]]
    held = [(t, v) for (t, v), end in zip(changes, ends) if end - t > 2.0 / RATE_HZ]
    assert len({v for _, v in held}) >= 2
    lag = 1.0 / RATE_HZ + SERVO_PERIOD_S
    got = [rec.latest_at(entity, component, t + lag) for t, _ in held]
    assert got == [_u32(LAMP_RGBA[v]) for _, v in held]


def _u32(rgba) -> int:
    """Rerun's packed colour (0xRRGGBBAA) of a 0..1 RGBA."""
    r, g, b, a = np.clip(np.round(np.asarray(rgba, dtype=float) * 255.0), 0, 255).astype(int)
    return int((r << 24) | (g << 16) | (b << 8) | a)


# ---- determinism ----------------------------------------------------------------------------------
def rrd_compare(a: Path, b: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(rerun_binary()), "rrd", "compare", str(a), str(b)],
                          capture_output=True, text=True, timeout=60)


@pytest.fixture(scope="module")
def short_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("determinism")
    out = {}
    for key, seed in (("a", SEED), ("b", SEED), ("other", SEED + 1)):
        out[key] = folder / f"{key}.rrd"
        run_scenario(None, duration_s=SHORT_S, parts=0, seed=seed, rrd=str(out[key]))
    return out


def test_same_scenario_and_seed_give_the_same_recording(short_runs: dict[str, Path]) -> None:
    result = rrd_compare(short_runs["a"], short_runs["b"])
    assert result.returncode == 0, result.stderr[-2000:]


def test_another_seed_gives_another_recording(short_runs: dict[str, Path]) -> None:
    assert rrd_compare(short_runs["a"], short_runs["other"]).returncode != 0
    assert read_recording(short_runs["other"]).recording_id != \
        read_recording(short_runs["a"]).recording_id


# ---- command line ---------------------------------------------------------------------------------
def test_replay_without_display_says_what_to_do(run: dict, monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["replay", str(run["path"])]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "--web" in err and "display" in err and "Traceback" not in err


def test_run_with_rrd_in_a_missing_folder_fails_before_running(
        tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    target = tmp_path / "no_such_folder" / "run.rrd"
    assert main(["run", "--duration", "1", "--quiet", "--rrd", str(target)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "no_such_folder" in err and "Traceback" not in err


# ---- the speed limit under reduced speed -----------------------------------------------------------
REDUCED_SCENARIO = "safety_warning_zone"   # operator on the floor mat from ~4 s to ~13 s
REDUCED_RUN_S = 15.0
REDUCED_SPEED_MPS = 0.25                   # ISO 10218-1 5.6.3 reduced speed, the contract's limit
BRAKING_GRACE_S = 1.0                      # time allowed to slow down to the limit


@pytest.fixture(scope="module")
def reduced(tmp_path_factory: pytest.TempPathFactory) -> dict:
    path = tmp_path_factory.mktemp("reduced") / "run.rrd"
    report, cell = recorded_run(path, name=REDUCED_SCENARIO, duration_s=REDUCED_RUN_S, parts=0)
    return {"report": report, "cell": cell, "rec": read_recording(path)}


def test_speed_limit_rows_where_reduced_speed_is_on(reduced: dict) -> None:
    """The limit is 0.25 m/s at every frame where r1.reduced_speed holds, and absent elsewhere:
    a Clear at the first frame after it ends (a hole in the plotted line)."""
    rec: Recording = reduced["rec"]
    frames, _ = rec.series("/robot/r1/tcp/speed", SCALARS)
    sig_t, sig_v = signal_rows(rec, "r1.reduced_speed", False)
    on = np.asarray(sig_v)[np.searchsorted(sig_t, frames + 1e-9, side="right") - 1] > 0.5
    limit_t, limit = rec.series("/robot/r1/tcp/speed_limit", SCALARS)
    assert on.sum() > RATE_HZ and not on.all()
    np.testing.assert_allclose(limit_t, frames[on], atol=1e-9)
    assert np.all(np.asarray(limit) == REDUCED_SPEED_MPS)
    clear_t, _ = rec.series("/robot/r1/tcp/speed_limit", "Clear:is_recursive")
    ends = frames[1:][on[:-1] & ~on[1:]]
    np.testing.assert_allclose(clear_t, ends, atol=1e-9)


def test_measured_speed_respects_the_limit(reduced: dict) -> None:
    rec: Recording = reduced["rec"]
    t, speed = rec.series("/robot/r1/tcp/speed", SCALARS)
    limit_t, _ = rec.series("/robot/r1/tcp/speed_limit", SCALARS)
    held = (t >= limit_t[0] + BRAKING_GRACE_S) & (t <= limit_t[-1])
    assert held.sum() > RATE_HZ
    assert np.asarray(speed)[held].max() <= REDUCED_SPEED_MPS * 1.02
    assert "/state/safety" in rec.entities

"""The Rerun recording of one cell run: the glue between `cell.runner` and `Recorder`.

`cell.runner.run_scenario(..., rrd=PATH)` calls, in this order:

1. `make_recorder(scenario, path)` before the cell is built: a `CellRecorder` that knows the
   scenario but not yet the model (the model is compiled by `build_cell`). It is what the runner's
   event log and the `Simulation` see as their recorder.
2. `attach_recorder(cell, recorder)` once the cell exists: the `Recorder` is created on the
   compiled model, the static geometry and the robot's work volume (`/world/work_volume/<robot>`,
   a point cloud of its envelope) are logged, and the initial value of every signal is kept.
3. `Simulation.advance` calls `recorder.due(t)` and `recorder.frame(t, data)` at each servo tick:
   body poses, the robot's joints, torques, TCP position and measured TCP speed with the active
   limit, and any geom colour that changed (parts machined, the machines' status lamps).
4. `finish_recording(cell, recorder, report, path)` after the run: every signal change (with its
   initial value at t = 0), each controller's state, every event of the report, a marker per
   completed cycle, the run's summary, then the .rrd is written with the default blueprint.

The recording id is derived from the scenario name and seed (`recording_seed`), so the same
scenario and seed give the same file content.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import rerun as rr

from cell.errors import RecordingError
from cell.kinematics.robot_kinds import kind_spec
from cell.kinematics.track import TrackRobot
from cell.recording.recorder import DEFAULT_RATE_HZ, Recorder
from cell.report import cycle_times
from cell.scenario import Scenario
from cell.recording.paths import work_volume_entity
from cell.workvolume import envelope_archetype
from controllers.statemachine import StateMachine

# Contract (controllers/robot.py): `<robot>.reduced_speed` limits the TCP to 0.25 m/s, the
# reduced speed of ISO 10218-1:2011, 5.6.3 (250 mm/s).
REDUCED_SPEED_MPS = 0.25
# Events after which the plant has just changed a part's colour (cell.sim.plant): the colour is
# logged at the event's time instead of at the next frame.
COLOUR_EVENTS = frozenset({"part_machined", "part_scrapped"})
# Signals mirroring a controller's state: `<controller>.state`, and sub-machines such as
# `<cell>.pallet_state` (shown as controller `<cell>.pallet`).
STATE_SUFFIXES = (".state", "_state")
# Entity of the run's summary (scenario, seed, counts, cycle times) as static data.
RUN_ENTITY = "/run"
# How deep `state_machines` looks into a controller's attributes for its state machines
# (CellController -> PalletHandler -> StateMachine is two levels).
STATE_MACHINE_DEPTH = 2


def recording_seed(scenario: Scenario) -> str:
    """The seed string of the recording id: scenario name and run seed."""
    return f"workcell run {scenario.name} seed={scenario.run.seed}"


def state_controller(signal: str) -> str | None:
    """The controller a state signal belongs to (`mc1.state` -> `mc1`), or None."""
    for suffix in STATE_SUFFIXES:
        if signal.endswith(suffix) and len(signal) > len(suffix):
            return signal[: -len(suffix)]
    return None


def state_machines(items: list[Any], depth: int = STATE_MACHINE_DEPTH) -> list[StateMachine]:
    """Every StateMachine held by the controllers (attributes up to `depth` levels down)."""
    found: list[StateMachine] = []
    seen: set[int] = set()

    def walk(obj: Any, level: int) -> None:
        if id(obj) in seen:
            return
        seen.add(id(obj))
        if isinstance(obj, StateMachine):
            found.append(obj)
            return
        if level >= depth or not hasattr(obj, "__dict__"):
            return
        for value in vars(obj).values():
            if hasattr(value, "__dict__") and not isinstance(value, type):
                walk(value, level + 1)

    for item in items:
        walk(item, 0)
    return found


def station_points(cmap: Any) -> np.ndarray:
    """World positions (m) of the cell's stations, at the model's initial pose.

    The root body of the robot, the conveyor, every machine and the pallet; the conveyor's pick
    and infeed points, each machine's fixture and approach point, the pallet's slots (an in-line
    cell's map gives its own: `working_points`). The 3D view opens on their bounding box.
    """
    if hasattr(cmap, "working_points"):
        return cmap.working_points()
    m = cmap.model
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    slots = [int(s) for s in cmap.slot_sites]
    bodies = set(cmap.robot_bodies) | set(cmap.conveyor_bodies) | set(cmap.machine_bodies)
    bodies |= {int(m.site_bodyid[s]) for s in slots}
    roots = sorted({int(m.body_rootid[b]) for b in bodies} - {0})
    sites = [int(cmap.pick_site), int(cmap.infeed_site), *slots]
    sites += [int(s) for mc in cmap.machines for s in (mc.fixture_site, mc.approach_site)]
    return np.vstack([d.xpos[roots], d.site_xpos[sites]])


class CellRecorder:
    """What the runner and the simulation loop record into; see the module docstring."""

    def __init__(self, scenario: Scenario, path: str | Path | None = None,
                 rate_hz: float = DEFAULT_RATE_HZ) -> None:
        if path is not None:
            target = Path(path)
            if not target.parent.is_dir():
                raise RecordingError(f"cannot write recording {target}: folder {target.parent} "
                                     "does not exist")
            if target.is_dir():
                raise RecordingError(f"cannot write recording {target}: it is a folder")
        if not (rate_hz > 0.0 and math.isfinite(rate_hz)):
            raise RecordingError(f"recording rate_hz must be a positive number, got {rate_hz!r}")
        self.scenario = scenario
        self.path = None if path is None else Path(path)
        self.rate_hz = float(rate_hz)
        self.recorder: Recorder | None = None
        self._last_frame_t = -math.inf

    # ---- set-up --------------------------------------------------------------------------------
    def due(self, t: float) -> bool:
        """False until attached; then the Recorder's own `due` (rebound in `attach`)."""
        return False

    def attach(self, cell: Any) -> None:
        """Create the Recorder on the compiled model and log the cell's static geometry."""
        if self.recorder is not None:
            raise RecordingError("this recording is already attached to a cell")
        cmap, image = cell.cmap, cell.image
        model = cmap.model
        rec = Recorder(model, recording_id_seed=recording_seed(self.scenario),
                       rate_hz=self.rate_hz)
        self.recorder = rec
        # Per robot: name, joint, velocity and actuator indices, TCP site, reduced-speed signal.
        self._robots = []
        for rm in cmap.robots:
            reduced = f"{rm.name}.reduced_speed"
            self._robots.append((rm.name, _index(rm.qpos), _index(rm.dof), _index(rm.act),
                                 int(rm.tcp_site), reduced if reduced in image else None))
        self._image = image
        self._vel = np.zeros(6)
        self._model = model
        # Geoms whose colour the plant changes at run time: the parts and every machine's lamp.
        lamps = [int(mc.lamp_geom) for mc in cmap.machines]
        self._watched = np.array(sorted({int(g) for g in cmap.part_geoms} | set(lamps)),
                                 dtype=np.intp)
        rec.log_static_geometry(changing_colour=lamps)
        rec.frame_working_area(station_points(cmap))
        # Each robot's work volume (envelope of its wrist centre) in world coordinates.
        programs = getattr(cell, "programs", None) or [cell.program]
        for rs, program in zip(self.scenario.all_robots, programs):
            spec = kind_spec(rs.kind)
            base = program.robot.base
            if isinstance(program.robot, TrackRobot):   # on a floor track: where it stands at home
                base = program.robot.mount_at(float(program.points["home"][0]),
                                              spec.links[0].offset)
            world_T_mount = base @ np.linalg.inv(spec.mount_T_frame0)
            rec.log_static(work_volume_entity(rs.name), [envelope_archetype(rs.kind, world_T_mount)])
        self._all_rgba = model.geom_rgba
        self._rgba = np.array(model.geom_rgba[self._watched])
        self._rgba_bytes = model.geom_rgba.tobytes()
        self._initial = image.snapshot()
        self._first_change = len(image.changes)
        for sm in state_machines(cell.controllers.items):
            controller = state_controller(sm.state_signal) if sm.state_signal else None
            if controller is not None:
                rec.declare_states(controller, [s.name for s in sm.table.states])
        self.due = rec.due   # the hot loop calls the Recorder's method directly

    # ---- the hot loop --------------------------------------------------------------------------
    def frame(self, t: float, d: mujoco.MjData) -> None:
        """One frame at sim time `t` (s): body poses, the robot's series, colour changes."""
        rec = self.recorder
        rec.frame(t, d)
        m = self._model
        v = self._vel        # [angular; linear] velocity of the TCP site, world orientation
        for name, qpos, qvel, act, tcp, reduced in self._robots:
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, tcp, v, 0)
            limit = REDUCED_SPEED_MPS if reduced is not None and self._image[reduced] else math.inf
            rec.robot(t, d.qpos[qpos], d.qvel[qvel], d.actuator_force[act], d.site_xpos[tcp],
                      math.hypot(v[3], v[4], v[5]), limit, robot=name)
        self._sync_colours(t)
        self._last_frame_t = t

    def event(self, t: float, level: str, kind: str, detail: str) -> None:
        """A live event from the run's log: colour changes it announces are logged at once.

        The text log itself is written from the report's `events` in `finish`, so every event
        of the report is in it exactly once.
        """
        if kind in COLOUR_EVENTS and self.recorder is not None:
            self._sync_colours(t)

    def _sync_colours(self, t: float) -> None:
        """Log the watched geoms whose model.geom_rgba changed since the last check."""
        # Comparing the raw bytes of all geoms' colours (2 KB) costs well under a microsecond;
        # the watched rows are gathered only when something changed.
        raw = self._all_rgba.tobytes()
        if raw == self._rgba_bytes:
            return
        self._rgba_bytes = raw
        rgba = self._all_rgba[self._watched]
        changed = np.flatnonzero(np.any(rgba != self._rgba, axis=1))
        for i in changed:
            self.recorder.part_appearance(t, [int(self._watched[i])], np.array(rgba[i]))
        self._rgba = rgba

    # ---- after the run -------------------------------------------------------------------------
    def finish(self, cell: Any, report: dict[str, Any], path: str | Path | None = None) -> Path:
        """Log what the run produced (see the module docstring) and write the .rrd."""
        rec = self.recorder
        if rec is None:
            raise RecordingError("finish before attach: attach_recorder(cell, recorder) first")
        target = Path(path) if path is not None else self.path
        if target is None:
            raise RecordingError("finish needs a path: where to write the .rrd")
        d = cell.plant.d
        t_end = float(d.time)
        if t_end > self._last_frame_t and rec.due(t_end):
            self.frame(t_end, d)          # the state the run ended in
        else:
            self._sync_colours(t_end)
        image = cell.image
        changes = image.changes[self._first_change:]
        initial = [(0.0, name, self._initial[name]) for name in image.names()]
        rec.signals(initial)
        rec.signals(changes)
        for name in image.names():
            controller = state_controller(name)
            if controller is None or image.type_of(name) is not str:
                continue
            rec.state(0.0, controller, str(self._initial[name]))
            for t, changed, value in changes:
                if changed == name:
                    rec.state(t, controller, str(value))
        for e in report["events"]:
            rec.event(e["t"], e["level"], e["kind"], e["detail"])
        parts = sorted((p for p in cell.plant.ledger.parts if p.completed_s is not None),
                       key=lambda p: (p.completed_s, p.id))
        for part, ct in zip(parts, cycle_times(cell.plant.ledger)):
            rec.cycle_complete(part.completed_s, part.id, ct)
        rec.log_static(RUN_ENTITY, [run_summary(self.scenario, report, rec)])
        return rec.save(target)


def run_summary(scenario: Scenario, report: dict[str, Any], rec: Recorder) -> rr.TextDocument:
    """The run's summary as a markdown document: scenario, seed, counts, cycle time, contacts."""
    ct = report.get("cycle_time_s") or {}
    keys = ("parts_released", "parts_completed", "parts_in_process", "parts_waiting",
            "parts_scrapped", "sim_time_s", "first_part_s", "analytic_cycle_time_s")
    lines = [f"# {scenario.name}", "", scenario.description, "",
             f"- seed: {scenario.run.seed}", f"- source: {Path(scenario.source).name or '-'}",
             f"- recording id: {rec.recording_id}", f"- frames: {rec.frame_count} at "
             f"{rec.rate_hz:g} Hz"]
    lines += [f"- {k}: {_fmt(report.get(k))}" for k in keys]
    lines += [f"- cycle_time_s {k}: {_fmt(v)}" for k, v in ct.items()]
    contacts = report.get("contacts") or []
    lines += [f"- contacts: {len(contacts)}"]
    lines += ["", "## interlock waits (s)", ""]
    lines += [f"- {k}: {_fmt(v)}" for k, v in sorted((report.get("interlock_waits_s") or {}).items())]
    lines += ["", "## utilization", "", "```json",
              json.dumps(report.get("utilization") or {}, indent=1, sort_keys=True), "```"]
    return rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN)


def _fmt(value: Any) -> str:
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def _index(ids: np.ndarray) -> slice | np.ndarray:
    """A slice when the ids are contiguous (a view, no gather), else the id array."""
    ids = np.asarray(ids, dtype=np.intp).ravel()
    if len(ids) and np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids))):
        return slice(int(ids[0]), int(ids[0]) + len(ids))
    return ids


# ---- the runner's hooks --------------------------------------------------------------------------
def make_recorder(scenario: Scenario, path: str | Path | None = None,
                  rate_hz: float = DEFAULT_RATE_HZ) -> CellRecorder:
    """A recorder for a run of `scenario`, before its model is built; checks `path`'s folder."""
    return CellRecorder(scenario, path, rate_hz)


def attach_recorder(cell: Any, recorder: CellRecorder) -> None:
    """Bind the recorder to the built cell (model, signals, controllers) before the run."""
    recorder.attach(cell)


def finish_recording(cell: Any, recorder: CellRecorder, report: dict[str, Any],
                     path: str | Path | None = None) -> Path:
    """Log the run's discrete series and summary, then write the .rrd; returns its path."""
    return recorder.finish(cell, report, path)

"""The Rerun recorder of a workcell run: columns in memory, chunks with `send_columns`.

The simulation loop calls `due(t)` every step and, when it is true, `frame(t, data)` and
`robot(...)`; those only copy numbers into preallocated numpy blocks (no Rerun call, no
allocation). A full block is sent as one chunk per entity with `rr.send_columns`; the rest is sent
by `save`. Change-driven series (signals, states, events, cycles) live in `DiscreteLog`.

Entity tree (see `cell.recording.paths`): `/world/<body>/<geom>` (3D, geoms static, bodies'
world poses on the timeline), `/robot/<r>/joint/{q,qd,tau}/<i>`, `/robot/<r>/tcp/{path,speed,
speed_limit}`, `/signals/<device>/<name>`, `/state/<controller>`, `/events`, `/cycles`.
One timeline, `sim_time` (a duration, the simulation clock); no wall-clock timeline.

Deterministic: the recording id is a UUID5 of `recording_id_seed`, store properties (which hold a
wall-clock start time) are not sent, log time and log tick are off, and chunks are built only with
`send_columns` (the batcher, which cuts chunks on wall-clock timers, is never used for the
recording), so two runs with the same inputs give files that `rerun rrd compare` reports equal.

A body whose pose has not changed since its previous frame (a part asleep on the pallet, the door
at rest) gets no row for that frame: the viewer's latest-at query shows the last pose anyway.
`frame_count` counts frames; a body that moves every frame has one row per frame.
"""

from __future__ import annotations

import math
import uuid
from collections.abc import Iterable, Sequence
from pathlib import Path

import mujoco
import numpy as np
import rerun as rr

from cell.errors import RecordingError
from cell.recording import geometry, paths
from cell.recording.blueprint import default_blueprint
from cell.recording.buffers import DEFAULT_BLOCK_ROWS, ColumnBlock
from cell.recording.discrete import DiscreteLog, SignalValue
from cell.recording.paths import TIMELINE

DEFAULT_RATE_HZ = 30.0                   # default frame rate of the 3D cell (recording specification), Hz
# A frame k is due once t * rate >= k - FRAME_EPS: absorbs the rounding of t accumulated by
# `d.time += timestep` (~1e-12 s after an hour at 2 ms) without letting a frame come early.
FRAME_EPS = 1e-6
# Namespace of recording ids: uuid5(NAMESPACE_DNS, "workcell.recording"), fixed forever.
RECORDING_NAMESPACE = uuid.uuid5(uuid.NAMESPACE_DNS, "workcell.recording")
TCP_POINT_RADIUS_M = 0.012               # drawn size of the TCP marker, m
TCP_POINT_RGBA = (0.95, 0.55, 0.1, 1.0)  # orange, visible against grey machines
GEOMETRY_START_S = 0.0                   # time of the initial colour of geoms that can change


def _writable(path: str | Path) -> Path:
    """The path as a Path, or RecordingError when its folder does not exist."""
    target = Path(path)
    if not target.parent.is_dir():
        raise RecordingError(f"cannot write recording {target}: folder {target.parent} "
                             "does not exist")
    return target


def recording_id(seed: str) -> str:
    """The recording id for a seed string (scenario and seed): a UUID5, stable across runs."""
    return str(uuid.uuid5(RECORDING_NAMESPACE, seed))


class _RobotBlock:
    """Preallocated per-frame columns of one robot."""

    def __init__(self, n_joints: int, rows: int) -> None:
        self.n_joints = n_joints
        self.block = ColumnBlock({"q": (n_joints,), "qd": (n_joints,), "tau": (n_joints,),
                                  "tcp": (3,), "speed": (), "limit": ()}, rows)
        c = self.block.columns
        self.q, self.qd, self.tau, self.tcp = c["q"], c["qd"], c["tau"], c["tcp"]
        self.speed, self.limit = c["speed"], c["limit"]
        self.limit_was_finite = False   # before the first frame there is no line to break


class Recorder:
    """Collects a run for Rerun and writes it as one .rrd with a default blueprint."""

    def __init__(self, model: mujoco.MjModel, *, recording_id_seed: str,
                 rate_hz: float = DEFAULT_RATE_HZ, application_id: str = "workcell",
                 block_rows: int = DEFAULT_BLOCK_ROWS, skip_unchanged_poses: bool = True,
                 path: str | Path | None = None) -> None:
        """`path`: stream to this .rrd while running (memory bounded by one block per series)
        and finish it with `save()`; without it everything is kept until `save(path)`."""
        if not (rate_hz > 0.0 and math.isfinite(rate_hz)):
            raise RecordingError(f"recording rate_hz must be a positive number, got {rate_hz!r}")
        self.model = model
        self.rate_hz = float(rate_hz)
        self.recording_id = recording_id(recording_id_seed)
        self.application_id = application_id
        self._block_rows = int(block_rows)
        self._skip_unchanged = skip_unchanged_poses
        self._stream = rr.RecordingStream(application_id, recording_id=self.recording_id,
                                          send_properties=False)
        self._stream.set_log_time_enabled(False)
        self._stream.set_log_tick_enabled(False)

        moving = geometry.moving_bodies(model)
        self._moving_ids = np.flatnonzero(moving).astype(np.intp)
        self._moving_entities = [paths.body_entity(model, int(b)) for b in self._moving_ids]
        self._is_moving = moving
        # Frames copy xpos/xquat of every body (one contiguous copy, ~1 us, where a gather of
        # the moving ones costs ~4 us); the moving bodies are picked out when a block is sent.
        nb = len(self._moving_ids)
        self._frames = ColumnBlock({"pos": (model.nbody, 3), "quat": (model.nbody, 4)},
                                   self._block_rows)
        self._fpos = self._frames.columns["pos"]
        self._fquat = self._frames.columns["quat"]
        self._last_pose = np.full((nb, 7), np.nan)
        self._data: mujoco.MjData | None = None   # views of the last MjData seen by `frame`
        self._xpos = self._xquat = np.zeros(0)
        self._frame_count = 0
        self._next_frame = 0

        self._robots: dict[str, _RobotBlock] = {}
        self._log = DiscreteLog()
        self._shapes: dict[int, geometry.GeomShape] = {}
        self._colours: dict[int, tuple[list[float], list[np.ndarray]]] = {}
        self._documents: list[str] = []
        self._working_area: np.ndarray | None = None
        self._saved = False
        self._path: Path | None = None
        if path is not None:
            target = _writable(path)
            try:
                self._stream.save(str(target))
            except RuntimeError as exc:
                raise RecordingError(f"cannot write recording {target}: {exc}") from exc
            self._path = target

    # ---- the hot loop -------------------------------------------------------------------------
    def due(self, t: float) -> bool:
        """True when the next frame at `rate_hz` is due at sim time `t` (s)."""
        return t * self.rate_hz >= self._next_frame - FRAME_EPS

    def frame(self, t: float, data: mujoco.MjData) -> None:
        """Copy the world pose (xpos, xquat) of every moving body at sim time `t`.

        `data`'s kinematics must describe time `t`; right after `mj_step` they lag one step
        (MuJoCo computes them before integrating), which is far below one frame period.
        """
        self._check_open()
        blk = self._frames
        i = blk.n
        blk.t[i] = t
        if data is not self._data:
            self._data, self._xpos, self._xquat = data, data.xpos, data.xquat
        self._fpos[i] = self._xpos
        self._fquat[i] = self._xquat
        blk.n = i + 1
        self._frame_count += 1
        self._next_frame = math.floor(t * self.rate_hz + FRAME_EPS) + 1
        if blk.n == blk.rows:
            self._flush_frames()

    def robot(self, t: float, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
              tcp_pos: np.ndarray, tcp_speed_mps: float, speed_limit_mps: float,
              *, robot: str = "r1") -> None:
        """Copy one frame of a robot: joints (rad, rad/s, N m), TCP position (m), speeds (m/s).

        A speed limit of inf (none active) is not a point: the limit series gets a Clear where a
        limit ends, which Rerun's plots draw as a hole in the line.
        """
        self._check_open()
        r = self._robots.get(robot)
        if r is None:
            r = self._robots[robot] = _RobotBlock(len(q), self._block_rows)
        blk = r.block
        i = blk.n
        blk.t[i] = t
        r.q[i] = q
        r.qd[i] = qd
        r.tau[i] = tau
        r.tcp[i] = tcp_pos
        r.speed[i] = tcp_speed_mps
        r.limit[i] = speed_limit_mps
        blk.n = i + 1
        if blk.n == blk.rows:
            self._flush_robot(robot, r)

    # ---- change-driven series -----------------------------------------------------------------
    def signals(self, changes: Iterable[tuple[float, str, SignalValue]]) -> None:
        """Every change (t, name, value) of every signal; each is one row of a step series."""
        self._check_open()
        self._log.signals(changes)

    def frame_working_area(self, points: np.ndarray) -> None:
        """Optional: open the 3D view on the bounding box of `points` (n x 3, world frame, m)."""
        xyz = np.asarray(points, dtype=float).reshape(-1, 3)
        if len(xyz) == 0 or not np.all(np.isfinite(xyz)):
            raise RecordingError("the working area needs at least one finite point (x, y, z)")
        self._working_area = xyz

    def declare_states(self, controller: str, states: Sequence[str]) -> None:
        """Optional: fix the scalar index of each state of `controller` to the table order."""
        self._log.declare_states(controller, states)

    def state(self, t: float, controller: str, state: str) -> None:
        """A state change of a controller (text + a scalar index)."""
        self._check_open()
        self._log.state(t, controller, state)

    def event(self, t: float, level: str, kind: str, detail: str) -> None:
        """An event in the text log: level TRACE, DEBUG, INFO, WARN, ERROR or CRITICAL."""
        self._check_open()
        self._log.event(t, level, kind, detail)

    def cycle_complete(self, t: float, part_id: int, cycle_time_s: float) -> None:
        """A marker per completed cycle (part id, cycle time in s)."""
        self._check_open()
        self._log.cycle_complete(t, part_id, cycle_time_s)

    def part_appearance(self, t: float, geom_ids: Sequence[int], rgba: np.ndarray) -> None:
        """Change the colour (0..1 RGBA, one for all or one per geom) of geoms at time t (s).

        Geoms of moving bodies, and those named in `log_static_geometry(changing_colour=...)`.
        """
        self._check_open()
        if not self._shapes:
            raise RecordingError("part_appearance before log_static_geometry: log the cell first")
        ids = [int(g) for g in geom_ids]
        colours = np.broadcast_to(np.asarray(rgba, dtype=float), (len(ids), 4))
        for g, colour in zip(ids, colours):
            shape = self._shapes.get(g)
            if shape is None:
                raise RecordingError(f"geom {g} is not a drawable geom of the model "
                                     f"(0..{self.model.ngeom - 1}, excluding SDF without mesh)")
            if g not in self._colours:
                raise RecordingError(f"geom {g} ({shape.entity}) is on a static body: list it in "
                                     "log_static_geometry(changing_colour=...) to change colour")
            times, rows = self._colours[g]
            times.append(float(t))
            rows.append(np.array(colour))

    def log_static(self, entity: str, archetypes: Sequence[rr.AsComponents]) -> None:
        """Static archetypes on `entity` (e.g. the run's summary as a TextDocument)."""
        self._check_open()
        self._send(entity, None, list(archetypes))
        if any(isinstance(a, rr.TextDocument) for a in archetypes):
            self._documents.append(entity)

    # ---- geometry -----------------------------------------------------------------------------
    def log_static_geometry(self, changing_colour: Iterable[int] = ()) -> None:
        """Every geom once, in its own shape and colour, under its body; static bodies' poses.

        Shapes are static. Colours are static too, except for geoms of moving bodies (parts) and
        the geoms listed in `changing_colour` (e.g. a status lamp): theirs start on the timeline
        at t = 0, so `part_appearance` can change them (Rerun lets static data shadow any
        temporal value of the same component).
        """
        self._check_open()
        if self._shapes:
            raise RecordingError("log_static_geometry was already called for this recording")
        changing = {int(g) for g in changing_colour}
        m = self.model
        data = mujoco.MjData(m)
        mujoco.mj_kinematics(m, data)
        self._send("/", None, [rr.ViewCoordinates(xyz=rr.ViewCoordinates.RIGHT_HAND_Z_UP)])
        for b in range(1, m.nbody):
            if not self._is_moving[b]:
                self._send(paths.body_entity(m, b), None, [rr.Transform3D(
                    translation=data.xpos[b], quaternion=geometry.wxyz_to_xyzw(data.xquat[b]))])
        for shape in geometry.geom_shapes(m):
            self._shapes[shape.geom_id] = shape
            # one-element lists: AnyValues parses a bare scalar five times slower
            info = rr.AnyValues(mujoco_geom_id=[shape.geom_id], mujoco_geom_type=[shape.kind],
                                mujoco_group=[shape.group])
            pose = rr.Transform3D(translation=shape.pos, quaternion=shape.quat_xyzw)
            if self._is_moving[shape.body_id] or shape.geom_id in changing:
                self._send(shape.entity, None, [shape.shape, pose, info])
                self._colours[shape.geom_id] = ([GEOMETRY_START_S], [shape.rgba])
            else:
                colour = geometry.colour_archetype(shape.kind, shape.rgba)
                self._send(shape.entity, None, [shape.shape, colour, pose, info])

    # ---- output -------------------------------------------------------------------------------
    @property
    def frame_count(self) -> int:
        """Frames recorded so far."""
        return self._frame_count

    def geom_entity(self, geom_id: int) -> str:
        """The entity path of a geom (`/world/<body>/<geom>`)."""
        return paths.geom_entity(self.model, geom_id)

    def body_entity(self, body_id: int) -> str:
        """The entity path of a body (`/world/<body>`)."""
        return paths.body_entity(self.model, body_id)

    def save(self, path: str | Path | None = None) -> Path:
        """Send everything still in memory and write the .rrd with the default blueprint.

        `path` is required unless the Recorder was created with one (then it must match).
        """
        self._check_open()
        if self._path is not None:
            if path is not None and Path(path) != self._path:
                raise RecordingError(f"this recording streams to {self._path}; call save() "
                                     f"without a path (got {path})")
            target = self._path
        elif path is None:
            raise RecordingError("save() needs a path: where to write the .rrd")
        else:
            target = _writable(path)
        self._flush_frames()
        for name, r in self._robots.items():
            self._flush_robot(name, r)
            self._send_robot_styles(name, r.n_joints)
        for g in sorted(self._colours):
            times, rows = self._colours[g]
            self._send(self._shapes[g].entity, times,
                       list(geometry.colour_columns(self._shapes[g].kind, np.array(rows))))
        self._log.send(self._send)
        hidden = [s.entity for s in self._shapes.values() if s.hidden_by_default]
        blueprint = default_blueprint(robots=sorted(self._robots), devices=self._log.devices,
                                      hidden_entities=hidden, documents=self._documents,
                                      working_area=self._working_area)
        try:
            if self._path is None:
                self._stream.save(str(target), default_blueprint=blueprint)
            else:
                self._stream.send_blueprint(blueprint, make_active=False, make_default=True)
            self._stream.flush()
        except RuntimeError as exc:
            raise RecordingError(f"cannot write recording {target}: {exc}") from exc
        finally:
            self._stream.disconnect()
            self._saved = True
        return target

    # ---- internals ----------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._saved:
            raise RecordingError("this recording was already saved; start a new Recorder")

    def _send(self, entity: str, times: Sequence[float] | np.ndarray | None, items: list) -> None:
        """Static (times None: items are archetypes, one row) or temporal (items are columns)."""
        if times is None:
            columns = [batch.partition([len(batch.as_arrow_array())])
                       for item in items for batch in item.as_component_batches()]
            self._stream.send_columns(entity, indexes=[], columns=columns, strict=True)
        else:
            self._stream.send_columns(entity, indexes=[rr.TimeColumn(TIMELINE, duration=times)],
                                      columns=items, strict=True)

    def _send_robot_styles(self, name: str, n_joints: int) -> None:
        """Static names and styles of a robot's series (joints numbered J1..Jn as on the arm)."""
        for quantity in paths.JOINT_QUANTITIES:
            for i in range(n_joints):
                self._send(paths.joint_entity(name, quantity, i), None,
                           [rr.SeriesLines(names=[f"J{i + 1} {quantity}"])])
        self._send(paths.tcp_entity(name, "path"), None, [rr.Points3D.from_fields(
            radii=[TCP_POINT_RADIUS_M], colors=[geometry.rgba_u8(TCP_POINT_RGBA)])])
        self._send(paths.tcp_entity(name, "speed"), None, [rr.SeriesLines(names=["TCP speed"])])
        self._send(paths.tcp_entity(name, "speed_limit"), None, [rr.SeriesLines(
            names=["speed limit"], interpolation_mode=rr.components.InterpolationMode.StepAfter)])

    def _flush_frames(self) -> None:
        """Send the frame block: one chunk per moving body, rows where its pose changed."""
        blk = self._frames
        if blk.n == 0:
            return
        t, cols = blk.filled()
        ids = self._moving_ids
        pose = np.concatenate([cols["pos"][:, ids], cols["quat"][:, ids]], axis=2)  # (n, nb, 7)
        previous = np.concatenate([self._last_pose[None], pose[:-1]], axis=0)
        if self._skip_unchanged:
            changed = np.any(pose != previous, axis=2)                   # NaN start: always True
        else:
            changed = np.ones(pose.shape[:2], dtype=bool)
        for j, entity in enumerate(self._moving_entities):
            rows = changed[:, j]
            if not rows.any():
                continue
            self._send(entity, t[rows], list(rr.Transform3D.columns(
                translation=pose[rows, j, :3],
                quaternion=geometry.wxyz_to_xyzw(pose[rows, j, 3:]))))
        self._last_pose = pose[-1].copy()
        blk.clear()

    def _flush_robot(self, name: str, r: _RobotBlock) -> None:
        """Send a robot block: a Scalars chunk per joint quantity, TCP point, speed and limit."""
        blk = r.block
        if blk.n == 0:
            return
        t, cols = blk.filled()
        for quantity in paths.JOINT_QUANTITIES:
            for i in range(r.n_joints):
                self._send(paths.joint_entity(name, quantity, i), t,
                           list(rr.Scalars.columns(scalars=cols[quantity][:, i])))
        self._send(paths.tcp_entity(name, "path"), t,
                   list(rr.Points3D.columns(positions=cols["tcp"])))
        self._send(paths.tcp_entity(name, "speed"), t,
                   list(rr.Scalars.columns(scalars=cols["speed"])))
        limit = cols["limit"]
        finite = np.isfinite(limit)
        if finite.any():
            self._send(paths.tcp_entity(name, "speed_limit"), t[finite],
                       list(rr.Scalars.columns(scalars=limit[finite])))
        was_finite = np.concatenate([[r.limit_was_finite], finite[:-1]])
        ends = ~finite & was_finite
        if ends.any():
            self._send(paths.tcp_entity(name, "speed_limit"), t[ends],
                       list(rr.Clear.columns(is_recursive=np.zeros(int(ends.sum()), dtype=bool))))
        r.limit_was_finite = bool(finite[-1])
        blk.clear()

"""Read a workcell .rrd back with Rerun's own reader (`rerun.chunk.RrdReader`) as numpy arrays.

For tests and reports: which entities exist, the rows of a component on the `sim_time` timeline,
static components, and latest-at queries (the value the viewer shows at a time cursor).
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow as pa
from rerun.chunk import Chunk, RrdReader

from cell.errors import RecordingError
from cell.recording.paths import TIMELINE

NS_PER_S = 1_000_000_000


def _flatten(column: pa.Array) -> list:
    """One Python value per row: the single instance of each row (or the row's list)."""
    rows = column.to_pylist()
    return [row[0] if isinstance(row, list) and len(row) == 1 else row for row in rows]


@dataclass
class Recording:
    """The chunks of one recording store of an .rrd, grouped by entity."""

    path: Path
    application_id: str
    recording_id: str
    chunks: dict[str, list[Chunk]] = field(default_factory=dict)
    blueprint_chunks: list[Chunk] = field(default_factory=list)

    @property
    def entities(self) -> set[str]:
        """Every entity path holding data."""
        return set(self.chunks)

    def components(self, entity: str) -> set[str]:
        """Component column names (e.g. `Boxes3D:half_sizes`) logged on an entity."""
        names: set[str] = set()
        for chunk in self.chunks.get(entity, []):
            names.update(n for n in chunk.to_record_batch().schema.names
                         if n != TIMELINE and not n.startswith("rerun."))
        return names

    def static(self, entity: str, component: str) -> list | None:
        """The static value (list of instances) of a component, or None if not static."""
        value = None
        for chunk in self.chunks.get(entity, []):
            batch = chunk.to_record_batch()
            if chunk.is_static and component in batch.schema.names:
                value = batch.column(component).to_pylist()[-1]
        return value

    def series(self, entity: str, component: str) -> tuple[np.ndarray, list]:
        """(t in s, one value per row) of a temporal component, sorted by time (stable)."""
        times: list[np.ndarray] = []
        values: list = []
        for chunk in self.chunks.get(entity, []):
            batch = chunk.to_record_batch()
            if chunk.is_static or component not in batch.schema.names:
                continue
            times.append(batch.column(TIMELINE).cast(pa.int64()).to_numpy())
            values.extend(_flatten(batch.column(component)))
        if not times:
            return np.zeros(0), []
        t_ns = np.concatenate(times)
        order = np.argsort(t_ns, kind="stable")
        return t_ns[order] / NS_PER_S, [values[i] for i in order]

    def latest_at(self, entity: str, component: str, t: float):
        """The value the viewer shows at time `t` (s): the last row at or before t."""
        static = self.static(entity, component)
        if static is not None:
            return static[0] if len(static) == 1 else static
        times, values = self.series(entity, component)
        i = int(np.searchsorted(times, t + 0.5 / NS_PER_S, side="right")) - 1
        if i < 0:
            raise RecordingError(f"{entity} has no {component} at or before t = {t} s")
        return values[i]

    def view_classes(self) -> list[str]:
        """Class identifiers of the views in the default blueprint (`3D`, `TimeSeries`, ...)."""
        classes: list[str] = []
        for chunk in self.blueprint_chunks:
            batch = chunk.to_record_batch()
            if "ViewBlueprint:class_identifier" in batch.schema.names:
                classes.extend(_flatten(batch.column("ViewBlueprint:class_identifier")))
        return classes

    def eye_controls(self) -> dict[str, list[float]]:
        """The 3D view's eye in the default blueprint: `position`, `look_target`, `eye_up` (m)."""
        eye: dict[str, list[float]] = {}
        for chunk in self.blueprint_chunks:
            batch = chunk.to_record_batch()
            for field_name in ("position", "look_target", "eye_up"):
                column = f"EyeControls3D:{field_name}"
                if column in batch.schema.names:
                    rows = _flatten(batch.column(column))
                    eye[field_name] = [float(v) for v in rows[-1]]
        return eye


def read_recording(path: str | Path) -> Recording:
    """Load the (first) recording store and the blueprint of an .rrd file."""
    target = Path(path)
    if not target.is_file():
        raise RecordingError(f"recording not found: {target}")
    reader = RrdReader(str(target))
    stores = reader.recordings()
    if not stores:
        raise RecordingError(f"{target} holds no recording")
    store = stores[0]
    grouped: dict[str, list[Chunk]] = defaultdict(list)
    for chunk in reader.stream(store=store).to_chunks():
        grouped[chunk.entity_path].append(chunk)
    blueprint: list[Chunk] = []
    for entry in reader.blueprints():
        blueprint.extend(reader.stream(store=entry).to_chunks())
    return Recording(target, store.application_id, store.recording_id, dict(grouped), blueprint)

"""Rerun recording of workcell runs and their replay.

`Recorder` collects a run in numpy columns and writes one deterministic .rrd with a default
blueprint; `replay` opens a recording in the Rerun viewer (native or web). The entity tree is
documented in `cell.recording.paths`.
"""

from cell.recording.recorder import DEFAULT_RATE_HZ, TIMELINE, Recorder, recording_id
from cell.recording.replay import replay

__all__ = ["DEFAULT_RATE_HZ", "TIMELINE", "Recorder", "recording_id", "replay"]

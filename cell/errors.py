"""The one exception base of workcell and its specific kinds.

The CLI turns any `CellError` into one line on stderr and exit code 2; a traceback never reaches a
user for bad input. Messages name the file, the key and what was expected where they apply.
"""

from __future__ import annotations


class CellError(Exception):
    """Base of every error workcell raises on purpose."""


class ScenarioError(CellError):
    """A scenario file is missing, malformed, or has a key of the wrong name, type or range."""


class ModelError(CellError):
    """An MJCF model is missing, does not compile, or lacks a named element the cell needs."""


class UnreachableError(CellError):
    """A pose lies outside the robot's workspace or joint limits."""


class SingularityError(CellError):
    """A motion would pass through (or too close to) a kinematic singularity."""


class TrajectoryError(CellError):
    """A trajectory cannot be planned with the given limits or inputs."""


class SequenceError(CellError):
    """A state machine received an event that is forbidden in its current state."""


class RecordingError(CellError):
    """A Rerun recording cannot be written, read or shown."""

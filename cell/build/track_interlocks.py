"""The rail interlocks of a robot on a floor track: WAITs in its program before the station work.

A station job of the mobile cell travels to its station (the carriage with the arm, in one
seven-axis joint move, or the track alone first when `rail.coordinated = false`) and then works
there (the straight lines into a machine, down to the pick or to a pallet slot). Before the first
move after that travel the program waits for the rail's inputs (cell.sim.blocks.rail):
`<rail>.in_position` (the carriage still and within 1 mm of its setpoint) and
`<rail>.zone.<station>` (the carriage inside the track segment of the station the job works at),
as a robot program's WAIT on an input before the approach. A job with no travel (a retract) or
whose travel is its last move (home, the wait at a machine's door) has no WAIT: the carriage has
not moved since the job that waited, or the arm does no work there.
"""

from __future__ import annotations

import dataclasses

from controllers.robot_jobs import Job
from controllers.sequences import MACHINE_JOBS

# The moves that may carry the carriage: the track alone, and a joint move (slew or joint) of a
# coordinated robot (track and arm in one seven-axis move).
TRACK_ALONE = ("track",)
COORDINATED = ("track", "joint", "slew")


def job_station(job: str, conveyor: str, pallet: str) -> str | None:
    """The station a job works at: its machine (`load.mc2`), the conveyor for the pick, the
    pallet for its slots; None for a job at no station (home)."""
    base, _, rest = job.partition(".")
    if base in MACHINE_JOBS and rest:
        return rest
    if base in ("pick", "pick_retract"):
        return conveyor
    if base in ("place", "place_retract"):
        return pallet
    return None


def rail_interlocks(rail: str, station: str) -> tuple[str, str]:
    """The two inputs a station's work waits for: the carriage in position, in its zone."""
    return f"{rail}.in_position", f"{rail}.zone.{station}"


def with_station_waits(jobs: dict[str, Job], rail: str, coordinated: bool, conveyor: str,
                       pallet: str) -> dict[str, Job]:
    """`jobs` with the rail's WAITs (see the module docstring) on the first move after the last
    travel move of every station job."""
    travel = COORDINATED if coordinated else TRACK_ALONE
    out = {}
    for name, job in jobs.items():
        station = job_station(name, conveyor, pallet)
        last = max((i for i, mv in enumerate(job.moves) if mv.kind in travel), default=None)
        if station is None or last is None or last + 1 >= len(job.moves):
            out[name] = job
            continue
        moves = list(job.moves)
        moves[last + 1] = dataclasses.replace(moves[last + 1],
                                              wait_for=rail_interlocks(rail, station))
        out[name] = Job(job.name, tuple(moves), job.tool)
    return out
